#include "sim/render/image.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace naowalk::render {
namespace {

// Encodes `image` to `file`. Returns false on a libpng error; libpng reports errors by
// longjmp, so this function holds no objects with destructors.
bool EncodePng(FILE* file, const Image& image) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(image.width) * 3;
  for (int row = 0; row < image.height; ++row) {
    png_write_row(png, image.rgb.data() + row * stride);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("render: " + path + ": image: expected 3 * width * height = " +
                                std::to_string(3L * image.width * image.height) + " bytes of RGB for " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) + ", got " +
                                std::to_string(image.rgb.size()));
  }
  const std::string tmp = path + ".tmp";
  FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("render: " + path + ": cannot open \"" + tmp + "\" for writing: " + std::strerror(errno));
  }
  const bool encoded = EncodePng(file, image);
  const bool flushed = std::fflush(file) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!encoded || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw std::runtime_error(
        "render: " + path + ": cannot write PNG data to \"" + tmp + "\"" +
        (encoded ? std::string(": ") + std::strerror(saved_errno) : std::string(" (libpng error)")));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("render: " + path + ": cannot rename \"" + tmp +
                             "\" to it: " + std::strerror(rename_errno));
  }
}

}  // namespace naowalk::render
