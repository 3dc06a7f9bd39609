#include "curvy/core/png_file.hpp"

#include "curvy/core/image.hpp"

#include <stb/stb_image_write.h>

#include <string>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"

namespace curvy {

void write_png_rgb(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() < size_t(width) * size_t(height) * 3)
    throw Error(ErrorKind::Internal, "write_png_rgb: empty or short image for " + path.string());
  std::string png;
  auto append = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
  };
  if (!stbi_write_png_to_func(append, &png, width, height, 3, rgb.data(), width * 3))
    throw Error(ErrorKind::Internal, "'" + path.string() + "': PNG encoding failed");
  write_file_atomically(path, [&](std::ostream& out) { out.write(png.data(), std::streamsize(png.size())); }, true);
}

void write_png(const Image& img, const std::filesystem::path& path) { write_png_rgb(path, img.width, img.height, img.rgb); }

}  // namespace curvy
