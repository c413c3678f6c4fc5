#include "render/osmesa_context.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdlib>

#include "engine/core/errors.h"


namespace quadsim {
namespace {

constexpr int kMinMajor = 3;
constexpr int kMinMinor = 3;

}  // namespace

OsMesaContext::OsMesaContext(int width, int height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw RuntimeFailure("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " out of range 1..8192");
  // A core 3.3 request gives Mesa's highest core version (4.5 on Mesa 22); above what the
  // driver has it returns NULL, which we report.
  const int attribs[] = {OSMESA_FORMAT,         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,     24,
                         OSMESA_STENCIL_BITS,   8,
                         OSMESA_PROFILE,        OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, kMinMajor,
                         OSMESA_CONTEXT_MINOR_VERSION, kMinMinor,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context_ == nullptr)
    throw RuntimeFailure("OSMesa could not create an OpenGL " + std::to_string(kMinMajor) + "." +
                         std::to_string(kMinMinor) +
                         " core context (is libosmesa6 llvmpipe installed? GALLIUM_DRIVER set to "
                         "a driver without core GL?)");
  width_ = width;
  height_ = height;
  try {
    makeCurrent();
  } catch (...) {
    OSMesaDestroyContext(static_cast<OSMesaContext>(context_));  // no destructor runs
    context_ = nullptr;
    throw;
  }
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description_ = std::string(version ? version : "?") + ", " + (renderer ? renderer : "?");
  if (major < kMinMajor || (major == kMinMajor && minor < kMinMinor)) {
    OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
    context_ = nullptr;
    throw RuntimeFailure("OSMesa gave OpenGL " + description_ + "; rendering needs " +
                         std::to_string(kMinMajor) + "." + std::to_string(kMinMinor) + " or newer");
  }
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsMesaContext::makeCurrent() {
  buffer_.resize(static_cast<size_t>(width_) * static_cast<size_t>(height_) * 4);
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_))
    throw RuntimeFailure("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                         std::to_string(height_) + " buffer");
  // Rows in the buffer bottom-up, as glReadPixels would give them.
  OSMesaPixelStore(OSMESA_Y_UP, 1);
}

void OsMesaContext::bind(int width, int height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw RuntimeFailure("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " out of range 1..8192");
  width_ = width;
  height_ = height;
  makeCurrent();
}

}  // namespace quadsim
