// An 8-bit RGB image and its PNG writer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace naowalk::render {

// Row-major 8-bit RGB, top row first, no padding: pixel (col, row) is at
// rgb[3 * (row * width + col)]; rgb.size() == 3 * width * height.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

// Writes `image` as an 8-bit RGB PNG. Atomic: writes `path + ".tmp"`, then renames it to
// `path`, so `path` is never half-written.
// Throws std::invalid_argument if rgb.size() != 3 * width * height or a size is not
// positive; std::runtime_error naming the path if it cannot be written (e.g. the
// directory does not exist or is not writable).
void WritePng(const std::string& path, const Image& image);

}  // namespace naowalk::render
