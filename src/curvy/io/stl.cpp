// STL reader (ASCII and binary). Binary vs ASCII is decided by the size
// check first (84 + 50 * n == file size), because many binary files start
// their 80-byte header with "solid"; only when the size does not fit and the
// file starts with "solid" is it read as text.
#include <bit>
#include <cstring>

#include "curvy/io/detail/reader_util.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"

namespace curvy {

namespace {

using io_detail::fail;

const char* kStlHint = "the file is truncated or not a valid STL file; re-export it from the modelling program";

float read_f32_le(const char* p) {
  uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return std::bit_cast<float>(u);
}

uint32_t read_u32_le(const char* p) {
  uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return u;
}

bool looks_like_ascii_stl(std::string_view data) {
  size_t i = 0;
  while (i < data.size() && (io_detail::is_space(data[i]) || data[i] == '\n')) ++i;
  if (!io_detail::starts_with_nocase(data.substr(i), "solid")) return false;
  // A binary header may start with "solid" too; real ASCII files have
  // "facet" soon after (or "endsolid" for an empty solid).
  const std::string_view head = data.substr(0, 1024);
  return head.find("facet") != std::string_view::npos || head.find("endsolid") != std::string_view::npos;
}

TriangleMesh read_binary_stl(const std::filesystem::path& path, std::string_view data, size_t limit) {
  if (data.empty()) fail(path, "", "the file is empty", "export the model again");
  if (data.size() < 84) {
    fail(path, io_detail::at_byte(data.size()),
         "binary STL ends after " + std::to_string(data.size()) +
             " bytes, before the 84-byte header and triangle count",
         kStlHint);
  }
  const uint32_t n = read_u32_le(data.data() + 80);
  const uint64_t need = 84 + 50 * uint64_t(n);
  if (need > data.size()) {
    const uint64_t complete = (data.size() - 84) / 50;
    fail(path, io_detail::at_byte(84 + 50 * complete),
         "binary STL header says " + std::to_string(n) + " triangles (" + std::to_string(need) +
             " bytes) but the file has " + std::to_string(data.size()) + " bytes; triangle " +
             std::to_string(complete) + " is cut off",
         kStlHint);
  }
  io_detail::check_triangle_limit(path, "header", n, limit);
  TriangleMesh m;
  m.vertices.resize(size_t(n) * 3);
  m.faces.resize(n);
  const char* p = data.data() + 84;
  for (uint32_t t = 0; t < n; ++t, p += 50) {
    for (uint32_t k = 0; k < 3; ++k) {
      const char* q = p + 12 + 12 * k;
      m.vertices[3 * t + k] = {read_f32_le(q), read_f32_le(q + 4), read_f32_le(q + 8)};
    }
    m.faces[t] = {3 * t, 3 * t + 1, 3 * t + 2};
  }
  return m;
}

TriangleMesh read_ascii_stl(const std::filesystem::path& path, std::string_view data, size_t limit) {
  TriangleMesh m;
  io_detail::LineReader lines(data);
  io_detail::LineScanner s{};
  Vec3d corner[3];
  int corners = -1;  // -1: outside a facet
  size_t facet_line = 0;
  auto where = [&] { return io_detail::at_line(lines.line); };
  while (lines.next(s)) {
    const std::string_view kw = s.token();
    if (kw.empty()) continue;
    if (kw == "vertex") {
      if (corners < 0) fail(path, where(), "'vertex' outside a facet", kStlHint);
      if (corners >= 3) {
        fail(path, where(), "facet " + std::to_string(m.faces.size()) + " has more than 3 vertices",
             kStlHint);
      }
      Vec3d v;
      if (!s.number(v.x) || !s.number(v.y) || !s.number(v.z)) {
        fail(path, where(), "facet " + std::to_string(m.faces.size()) +
                                ": expected three numbers after 'vertex'", kStlHint);
      }
      corner[corners++] = v;
    } else if (kw == "facet") {
      if (corners >= 0) fail(path, where(), "'facet' inside another facet (missing 'endfacet')", kStlHint);
      corners = 0;
      facet_line = lines.line;
    } else if (kw == "endloop" || kw == "outer") {
      continue;
    } else if (kw == "endfacet") {
      if (corners != 3) {
        fail(path, where(), "facet " + std::to_string(m.faces.size()) + " has " +
                                std::to_string(std::max(corners, 0)) + " vertices instead of 3",
             kStlHint);
      }
      io_detail::check_triangle_limit(path, where(), m.faces.size() + 1, limit);
      const uint32_t b = uint32_t(m.vertices.size());
      for (const auto& c : corner) m.vertices.push_back(c);
      m.faces.push_back({b, b + 1, b + 2});
      corners = -1;
    } else if (kw == "solid" || kw == "endsolid") {
      if (corners >= 0) fail(path, where(), "'" + std::string(kw) + "' inside a facet", kStlHint);
    } else {
      fail(path, where(), "unexpected '" + std::string(kw.substr(0, 40)) + "' in ASCII STL", kStlHint);
    }
  }
  if (corners >= 0) {
    fail(path, io_detail::at_line(facet_line),
         "facet " + std::to_string(m.faces.size()) + " is not finished (file truncated?)", kStlHint);
  }
  return m;
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path, const MeshReadOptions& opt) {
  const std::string data = io_detail::read_whole_file(path);
  bool binary = true;
  if (data.size() >= 84) {
    const uint64_t n = read_u32_le(data.data() + 80);
    const bool size_fits = 84 + 50 * n == data.size();
    const bool ascii_start = looks_like_ascii_stl(data);
    // A size match is decisive unless the body itself reads as ASCII STL
    // (a text file whose bytes 80..83 happen to encode a fitting count).
    const std::string_view body(data.data() + 84, data.size() - 84);
    binary = size_fits ? !(ascii_start && body.find("endfacet") != std::string_view::npos) : !ascii_start;
  } else {
    binary = !looks_like_ascii_stl(data);
  }
  TriangleMesh m = binary ? read_binary_stl(path, data, opt.max_triangles) : read_ascii_stl(path, data, opt.max_triangles);
  if (m.faces.empty()) {
    fail(path, "", "the STL file contains no triangles", "export the model again with its geometry");
  }
  weld_vertices(m);
  return m;
}

}  // namespace curvy
