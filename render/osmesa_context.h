// An off-screen OpenGL context (OSMesa, Mesa's llvmpipe software rasterizer): no display,
// no GPU. Created only when something asks for an image (DESIGN.md §7).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadsim {

/// RAII owner of an OSMesa core-profile context and its RGBA8 colour buffer. Row 0 of the
/// buffer is the bottom row of the image (OpenGL's convention). One per thread at a time.
class OsMesaContext {
 public:
  /// Creates a GL 3.3+ core context and makes it current on a width x height buffer;
  /// throws RuntimeFailure naming what failed (no context, GL version too old).
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes the context current on this thread, on a buffer of width x height (reallocated
  /// only when the size changes). Call before drawing: another context may be current.
  void bind(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  /// The colour buffer after glFinish(): width*height*4 bytes, bottom row first.
  const std::vector<uint8_t>& pixels() const { return buffer_; }
  /// "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)".
  const std::string& description() const { return description_; }

 private:
  void makeCurrent();

  void* context_ = nullptr;  // OSMesaContext
  int width_ = 0;
  int height_ = 0;
  std::vector<uint8_t> buffer_;
  std::string description_;
};

}  // namespace quadsim
