// Writes 8-bit RGBA pixels (top row first) to a PNG file with libpng. The
// file is written to a temporary name and renamed, so a failure leaves no
// partial output behind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::render {

common::Status write_png_rgba8(const std::string& path, int width_px, int height_px,
                               const std::vector<std::uint8_t>& rgba);

// Reads a PNG back as 8-bit RGBA (for tests and tools).
struct PngImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgba;
};
common::Result<PngImage> read_png_rgba8(const std::string& path);

}  // namespace heritage::render
