#pragma once
// The one picture type of the tools: an 8-bit RGB image, rows from the top (mesh renders,
// layer previews, Studio thumbnails), and its PNG file.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace curvy {

/// An 8-bit colour: red, green, blue.
using Rgb = std::array<uint8_t, 3>;

/// An RGB picture, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< row-major, 3 bytes per pixel
  Rgb at(int x, int y) const {
    const size_t i = 3 * (size_t(y) * size_t(width) + size_t(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Writes `img` as PNG, atomically (write_png_rgb).
void write_png(const Image& img, const std::filesystem::path& path);

}  // namespace curvy
