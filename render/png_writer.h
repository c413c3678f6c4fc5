// PNG encoding with libpng, tuned for speed: zlib level 1 and the SUB filter only, about
// 4 ms for a 640x480 frame instead of 13.5 ms at libpng's defaults, for files ~30% larger
// (shared/reference/rendering.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadsim {

/// An 8-bit RGBA image, top row first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4

  uint8_t* at(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  const uint8_t* at(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

/// The PNG file's bytes (RGB, the alpha channel dropped: frames are opaque).
std::vector<uint8_t> encodePng(const Image& image);
/// Writes the PNG under a temporary name and renames it into place; throws RuntimeFailure.
void writePng(const Image& image, const std::string& path);
/// Reads an 8-bit RGB or RGBA PNG (for tests and tools); throws RuntimeFailure.
Image readPng(const std::string& path);

}  // namespace quadsim
