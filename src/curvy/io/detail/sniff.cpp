#include "curvy/io/detail/sniff.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string_view>

#include "curvy/io/detail/reader_util.hpp"

namespace curvy::io_detail {

namespace {

/// Enough for an STL header and the first lines of a text format.
constexpr size_t kHeadBytes = 4096;

bool binary_stl_size_fits(std::string_view head, uint64_t size) {
  if (head.size() < 84 || size < 84 + 50) return false;
  uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | uint8_t(head[size_t(80 + i)]);
  return n > 0 && 84 + 50 * uint64_t(n) == size;
}

bool is_obj_keyword(std::string_view t) {
  static constexpr std::array<std::string_view, 14> kKeywords = {
      "v", "vt", "vn", "vp", "f", "l", "p", "o", "g", "s", "usemtl", "mtllib", "mg", "cstype"};
  if (!t.empty() && t[0] == '#') return true;
  for (std::string_view k : kKeywords)
    if (t == k) return true;
  return false;
}

// Every whole line of the head starts with an OBJ keyword and one is a vertex:
// a comment alone is not enough, nor is one matching word in a text of another kind.
bool looks_like_obj(std::string_view head, bool whole_file) {
  if (head.find('\0') != std::string_view::npos) return false;
  if (!whole_file) {
    const size_t last_nl = head.rfind('\n');
    if (last_nl == std::string_view::npos) return false;
    head = head.substr(0, last_nl + 1);  // the last line may be cut off
  }
  LineReader lines(head);
  LineScanner s{};
  size_t vertices = 0;
  while (lines.next(s)) {
    const std::string_view t = s.token();
    if (t.empty()) continue;
    if (!is_obj_keyword(t)) return false;
    if (t == "v") ++vertices;
  }
  return vertices > 0;
}

}  // namespace

Looks sniff_mesh_file(const std::filesystem::path& path) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Looks::Unknown;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Looks::Unknown;
  std::string head(kHeadBytes, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  const std::string_view h(head);
  if (binary_stl_size_fits(h, size)) return Looks::BinaryStl;
  if (h.starts_with("\x1f\x8b")) return Looks::Gzip;
  if (h.starts_with(std::string_view("PK\x03\x04", 4))) return Looks::Zip;
  size_t i = 0;
  while (i < h.size() && (is_space(h[i]) || h[i] == '\n')) ++i;
  const std::string_view text = h.substr(i);
  if (starts_with_nocase(text, "solid") && (text.size() == 5 || is_space(text[5]) || text[5] == '\n'))
    return Looks::AsciiStl;
  if (h.starts_with("ply\n") || h.starts_with("ply\r\n")) return Looks::Ply;
  if (looks_like_obj(h, head.size() == size)) return Looks::Obj;
  return Looks::Unknown;
}

std::string describe(Looks looks) {
  switch (looks) {
    case Looks::BinaryStl: return "a binary STL file";
    case Looks::AsciiStl: return "an ASCII STL file";
    case Looks::Obj: return "an OBJ file";
    case Looks::Ply: return "a PLY file";
    case Looks::Zip: return "a 3MF (zip) file";
    case Looks::Gzip: return "a gzip-compressed file";
    case Looks::Unknown: break;
  }
  return "a file of unknown kind";
}

}  // namespace curvy::io_detail
