#include "curvy/io/detail/reader_util.hpp"

#include <cctype>
#include <cstdio>
#include <memory>

namespace curvy::io_detail {

std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() +
                                   "': it does not exist; check the path");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() +
                                   "': it is a directory, not a file");
  }
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() +
                                   "': permission denied or unreadable");
  }
  std::string data;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) data.resize(size_t(size));
  size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), f.get());
  data.resize(got);
  // The size may have changed (or be unknown, e.g. a pipe): read what is left.
  char buf[65536];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f.get())) > 0;) data.append(buf, n);
  if (std::ferror(f.get())) {
    throw Error(ErrorKind::Io, "reading mesh file '" + path.string() + "' failed");
  }
  return data;
}

void fail(const std::filesystem::path& path, const std::string& where, const std::string& what,
          const std::string& hint) {
  std::string msg = "mesh file '" + path.string() + "'";
  if (!where.empty()) msg += ", " + where;
  msg += ": " + what;
  if (!hint.empty()) msg += "; " + hint;
  throw Error(ErrorKind::BadInput, msg);
}

bool starts_with_nocase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) != std::tolower(static_cast<unsigned char>(prefix[i])))
      return false;
  return true;
}

void check_triangle_limit(const std::filesystem::path& path, const std::string& where, uint64_t triangles,
                          size_t limit) {
  if (limit == 0 || triangles <= limit) return;
  fail(path, where,
       "the file holds more than the limit of " + std::to_string(limit) + " triangles (" + std::to_string(triangles) +
           " so far); not read further",
       "raise the limit with --max-triangles N (or --set model.max_triangles=N) if the file is trusted");
}

}  // namespace curvy::io_detail
