// A minimal PNG reader for the render test: 8-bit RGB or RGBA, non-interlaced (what Chromium
// writes for a screenshot), decoded with zlib and the five PNG row filters.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace maglev::testing {

struct PngImage {
  uint32_t width = 0, height = 0;
  int channels = 0;              // 3 (RGB) or 4 (RGBA)
  std::vector<uint8_t> pixels;   // row-major, `channels` bytes per pixel
};

// Throws std::runtime_error saying what is unsupported or corrupt.
PngImage ReadPng(const std::string& path);

}  // namespace maglev::testing
