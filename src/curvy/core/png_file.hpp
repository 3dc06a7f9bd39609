#pragma once
// PNG output shared by every picture the tools write (layer previews, mesh
// renders, curvy debug pictures): encoded in memory, then written atomically.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace curvy {

/// Writes an 8-bit RGB image (row-major, 3 bytes per pixel) as PNG, atomically
/// (write_file_atomically). Throws Error(Internal) for an empty or short
/// buffer or a failed encoding, Error(Io) when the file cannot be written.
void write_png_rgb(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace curvy
