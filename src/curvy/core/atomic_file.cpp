#include "curvy/core/atomic_file.hpp"

#include <system_error>
#include <unistd.h>

#include "curvy/core/error.hpp"

namespace curvy {

void check_output_folder(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(ErrorKind::Io, "cannot write '" + path.string() + "': folder '" + dir.string() +
                                   "' does not exist; create it or choose another output path");
  }
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  namespace fs = std::filesystem;
  check_output_folder(path);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  const fs::path tmp = dir / ("." + path.filename().string() + "." + std::to_string(::getpid()) + ".tmp");
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
      if (!out) {
        throw Error(ErrorKind::Io, "cannot create '" + tmp.string() +
                                       "': check that the folder is writable");
      }
      write(out);
      out.flush();
      if (!out) {
        throw Error(ErrorKind::Io, "writing '" + path.string() + "' failed (disk full?)");
      }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
      throw Error(ErrorKind::Io, "cannot rename '" + tmp.string() + "' to '" + path.string() +
                                     "': " + ec.message());
    }
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace curvy
