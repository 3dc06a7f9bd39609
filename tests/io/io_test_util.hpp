#pragma once
// Byte-level helpers so tests can write mesh files independently of the writers.
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace curvy::test {

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Appends `v` in little- or big-endian byte order.
template <class T>
void put(std::string& s, T v, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const bool native_big = std::endian::native == std::endian::big;
  if (big != native_big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  s.append(b, sizeof(T));
}

/// Writes a 3MF (with lib3mf) holding three 10 mm cubes: two build items of one
/// mesh translated by (100, 0, 0) and (0, 50, 0), and a components object
/// translating it by (0, 0, 20) placed by a build item at (200, 0, 0).
void write_test_3mf(const std::filesystem::path& path);

}  // namespace curvy::test
