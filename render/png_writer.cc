#include "render/png_writer.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include "engine/core/errors.h"
#include "engine/core/output_file.h"

namespace quadsim {
namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void noFlush(png_structp) {}

void pngWarning(png_structp, png_const_charp) {}

}  // namespace

std::vector<uint8_t> encodePng(const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw RuntimeFailure("encodePng: image buffer does not match its size");
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(image.width) * image.height);
  std::vector<uint8_t> rgb(static_cast<size_t>(image.width) * 3);
  // libpng reports errors by longjmp to here (its default); nothing below owns C++ state
  // that a jump would skip except `out` and `rgb`, declared before the jump point.
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, pngWarning);
  if (png == nullptr) throw RuntimeFailure("libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw RuntimeFailure("libpng failed to encode a " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " image");
  }
  png_set_write_fn(png, &out, appendBytes, noFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Speed over size (reference/rendering.md): zlib level 1, one cheap filter for every row.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* row = image.at(0, y);
    for (int x = 0; x < image.width; ++x) std::memcpy(&rgb[static_cast<size_t>(x) * 3], row + 4 * x, 3);
    png_write_row(png, rgb.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void writePng(const Image& image, const std::string& path) {
  const std::vector<uint8_t> bytes = encodePng(image);
  OutputFile file(path);
  file.write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  file.commit();
}

Image readPng(const std::string& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw RuntimeFailure("cannot read PNG " + path + ": " + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    png_image_free(&img);
    throw RuntimeFailure("cannot decode PNG " + path + ": " + img.message);
  }
  return out;
}

}  // namespace quadsim
