// PLY reader: ascii, binary_little_endian and binary_big_endian. Vertex
// positions are found by name (x, y, z) with any scalar type; a per-vertex
// `quality` is kept: it must lie in [0, 1] (refused otherwise, naming the vertex),
// except that a uchar quality is read as 0..255 scaled to 0..1; faces come from the `vertex_indices`
// (or `vertex_index`) list and polygons are split into triangle fans. Other
// elements and properties are read past and ignored. Every count from the
// header is checked against the bytes that follow before anything is reserved.
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "curvy/io/detail/reader_util.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"

namespace curvy {

namespace {

using io_detail::fail;

const char* kPlyHint = "the file is truncated or not a valid PLY file; re-export it";

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

size_t type_size(Type t) {
  switch (t) {
    case Type::I8: case Type::U8: return 1;
    case Type::I16: case Type::U16: return 2;
    case Type::I32: case Type::U32: case Type::F32: return 4;
    case Type::F64: return 8;
  }
  return 1;
}

std::optional<Type> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::I8;
  if (s == "uchar" || s == "uint8") return Type::U8;
  if (s == "short" || s == "int16") return Type::I16;
  if (s == "ushort" || s == "uint16") return Type::U16;
  if (s == "int" || s == "int32") return Type::I32;
  if (s == "uint" || s == "uint32") return Type::U32;
  if (s == "float" || s == "float32") return Type::F32;
  if (s == "double" || s == "float64") return Type::F64;
  return std::nullopt;
}

struct Property {
  std::string name;
  Type type = Type::F32;
  bool is_list = false;
  Type count_type = Type::U8;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
  size_t header_line = 0;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  size_t body_offset = 0;  ///< first byte after end_header's newline
  size_t body_line = 0;    ///< line number of the first body line (ascii)
};

Header parse_header(const std::filesystem::path& path, std::string_view data) {
  Header h;
  io_detail::LineReader lines(data);
  io_detail::LineScanner s{};
  auto where = [&] { return io_detail::at_line(lines.line); };
  if (!lines.next(s) || s.token() != "ply") fail(path, "line 1", "does not start with 'ply'", kPlyHint);
  bool have_format = false, done = false;
  while (!done && lines.next(s)) {
    const std::string_view kw = s.token();
    if (kw.empty() || kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      const std::string_view f = s.token();
      if (f == "ascii") h.format = Format::Ascii;
      else if (f == "binary_little_endian") h.format = Format::BinaryLE;
      else if (f == "binary_big_endian") h.format = Format::BinaryBE;
      else fail(path, where(), "unknown PLY format '" + std::string(f.substr(0, 40)) + "'", kPlyHint);
      have_format = true;
    } else if (kw == "element") {
      Element e;
      e.name = std::string(s.token());
      const std::string_view c = s.token();
      const auto r = std::from_chars(c.data(), c.data() + c.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != c.data() + c.size()) {
        fail(path, where(), "'element' needs a name and a non-negative count", kPlyHint);
      }
      e.header_line = lines.line;
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) fail(path, where(), "'property' before any 'element'", kPlyHint);
      Property p;
      std::string_view t = s.token();
      if (t == "list") {
        p.is_list = true;
        const std::string_view ct = s.token();
        const auto c = parse_type(ct);
        if (!c) fail(path, where(), "unknown list count type '" + std::string(ct.substr(0, 40)) + "'", kPlyHint);
        p.count_type = *c;
        t = s.token();
      }
      const auto ty = parse_type(t);
      if (!ty) fail(path, where(), "unknown property type '" + std::string(t.substr(0, 40)) + "'", kPlyHint);
      p.type = *ty;
      p.name = std::string(s.token());
      if (p.name.empty()) fail(path, where(), "property without a name", kPlyHint);
      h.elements.back().props.push_back(std::move(p));
    } else if (kw == "end_header") {
      done = true;
    } else {
      fail(path, where(), "unexpected '" + std::string(kw.substr(0, 40)) + "' in the PLY header", kPlyHint);
    }
  }
  if (!done) fail(path, where(), "the header has no 'end_header' line", kPlyHint);
  if (!have_format) fail(path, where(), "the header has no 'format' line", kPlyHint);
  h.body_offset = size_t(lines.p - data.data());
  h.body_line = lines.line + 1;
  return h;
}

/// Binary values, with the byte offset for messages.
struct BinarySource {
  const char* base;
  const char* p;
  const char* end;
  bool big;

  std::string where() const { return io_detail::at_byte(size_t(p - base)); }
  size_t remaining() const { return size_t(end - p); }
  template <class T>
  T raw() {
    using U = std::conditional_t<sizeof(T) == 1, uint8_t,
              std::conditional_t<sizeof(T) == 2, uint16_t, std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
    U u;
    std::memcpy(&u, p, sizeof(T));
    p += sizeof(T);
    if (big != (std::endian::native == std::endian::big)) {
      if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
      if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    }
    return std::bit_cast<T>(u);
  }
  /// False when the file ends before the value.
  bool value(Type t, double& out) {
    if (remaining() < type_size(t)) return false;
    switch (t) {
      case Type::I8: out = raw<int8_t>(); break;
      case Type::U8: out = raw<uint8_t>(); break;
      case Type::I16: out = raw<int16_t>(); break;
      case Type::U16: out = raw<uint16_t>(); break;
      case Type::I32: out = raw<int32_t>(); break;
      case Type::U32: out = raw<uint32_t>(); break;
      case Type::F32: out = raw<float>(); break;
      case Type::F64: out = raw<double>(); break;
    }
    return true;
  }
  size_t min_size(Type t) const { return type_size(t); }
};

/// ASCII values separated by any whitespace, with the line for messages.
struct AsciiSource {
  const char* p;
  const char* end;
  size_t line;

  std::string where() const { return io_detail::at_line(line); }
  size_t remaining() const { return size_t(end - p); }
  bool value(Type, double& out) {
    while (p < end && (io_detail::is_space(*p) || *p == '\n')) {
      if (*p == '\n') ++line;
      ++p;
    }
    if (p >= end) return false;
    const char* b = p;
    while (p < end && !io_detail::is_space(*p) && *p != '\n') ++p;
    const char* nb = (*b == '+') ? b + 1 : b;
    const auto r = std::from_chars(nb, p, out);
    if (r.ptr != p || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) {
      throw std::invalid_argument(std::string(b, size_t(std::min<ptrdiff_t>(p - b, 40))));
    }
    return true;
  }
  size_t min_size(Type) const { return 2; }  // a digit and a separator (the last may lack it)
};

/// An index for messages: integral values without decimals.
std::string index_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(int64_t(v));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

struct Layout {
  size_t vertex_element = SIZE_MAX;
  int x = -1, y = -1, z = -1, quality = -1;
  Type quality_type = Type::F32;
  int face_list = -1;
  size_t max_triangles = 0;  ///< 0: no limit
};

/// Q of vertex `i` as stored: a byte is 0..255 for 0..1 (as colour channels are);
/// any other type must already be in [0, 1]. Clamping would hide a file written on
/// another scale (0..100, or -1..1), so such a file is refused, naming the vertex.
float checked_quality(const std::filesystem::path& path, const std::string& where, uint64_t i, double q,
                      const Layout& L) {
  if (L.quality_type == Type::U8) return float(q / 255.0);
  if (std::isfinite(q) && q >= 0 && q <= 1) return float(q);
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", q);
  fail(path, where, "vertex " + std::to_string(i) + " has quality " + text + ", outside [0, 1]",
       "Q runs from 0 to 1: rescale the values into [0, 1] (or store them as uchar 0..255), or write the file "
       "with 'curvy saliency MODEL -o Q.ply' or the editor");
}

template <class Src>
void read_body(const std::filesystem::path& path, const Header& h, const Layout& L, Src& src,
               TriangleMesh& m) {
  const uint64_t nverts = h.elements[L.vertex_element].count;
  std::vector<double> vals;
  std::vector<uint32_t> poly;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = ei == L.vertex_element;
    const bool is_face = e.name == "face" && L.face_list >= 0;
    size_t min_bytes = 0;
    for (const auto& p : e.props) min_bytes += src.min_size(p.is_list ? p.count_type : p.type);
    if (min_bytes > 0 && e.count > (src.remaining() + 1) / min_bytes) {
      fail(path, src.where(),
           "the header (line " + std::to_string(e.header_line) + ") says " + std::to_string(e.count) +
               " " + e.name + " elements of at least " + std::to_string(min_bytes) +
               " bytes each, but only " + std::to_string(src.remaining()) + " bytes follow",
           kPlyHint);
    }
    if (is_vertex) {
      m.vertices.reserve(size_t(e.count));
      if (L.quality >= 0) m.quality.reserve(size_t(e.count));
    }
    if (is_face) {
      // Each face is at least one triangle: a header over the limit is refused unread.
      io_detail::check_triangle_limit(path, "header (line " + std::to_string(e.header_line) + ")", e.count,
                                      L.max_triangles);
      m.faces.reserve(size_t(e.count));
    }
    // An element without properties takes no bytes: no loop over its count, which a
    // 300-byte header can make 10^13 (found by fuzz_quality).
    if (e.props.empty()) continue;
    vals.assign(e.props.size(), 0.0);
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t pi = 0; pi < e.props.size(); ++pi) {
        const Property& p = e.props[pi];
        auto truncated = [&] {
          fail(path, src.where(), "the file ends in " + e.name + " " + std::to_string(i) + " (property '" +
                                      p.name + "')", kPlyHint);
        };
        double v = 0;
        if (!src.value(p.is_list ? p.count_type : p.type, v)) truncated();
        if (!p.is_list) {
          vals[pi] = v;
          continue;
        }
        if (!(v >= 0) || v > double(src.remaining())) {
          fail(path, src.where(), e.name + " " + std::to_string(i) + ": list '" + p.name + "' has " +
                                      index_text(v) + " entries, more than the file can hold", kPlyHint);
        }
        const size_t n = size_t(v);
        const bool keep = is_face && int(pi) == L.face_list;
        if (keep) poly.clear();
        for (size_t k = 0; k < n; ++k) {
          double idx = 0;
          if (!src.value(p.type, idx)) truncated();
          if (!keep) continue;
          if (!(idx >= 0) || idx >= double(nverts) || idx != std::floor(idx)) {
            fail(path, src.where(), "face " + std::to_string(i) + " refers to vertex " + index_text(idx) +
                                        " but the file has " + std::to_string(nverts) + " vertices", kPlyHint);
          }
          poly.push_back(uint32_t(idx));
        }
        if (keep) {
          if (poly.size() < 3) {
            fail(path, src.where(), "face " + std::to_string(i) + " has " + std::to_string(poly.size()) +
                                        " vertices; a face needs at least 3", kPlyHint);
          }
          io_detail::check_triangle_limit(path, src.where(), m.faces.size() + poly.size() - 2, L.max_triangles);
          for (size_t k = 1; k + 1 < poly.size(); ++k) m.faces.push_back({poly[0], poly[k], poly[k + 1]});
        }
      }
      if (is_vertex) {
        m.vertices.push_back({vals[size_t(L.x)], vals[size_t(L.y)], vals[size_t(L.z)]});
        if (L.quality >= 0) m.quality.push_back(checked_quality(path, src.where(), i, vals[size_t(L.quality)], L));
      }
    }
  }
}

Layout find_layout(const std::filesystem::path& path, const Header& h) {
  Layout L;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    if (e.name == "vertex" && L.vertex_element == SIZE_MAX) {
      L.vertex_element = ei;
      for (size_t pi = 0; pi < e.props.size(); ++pi) {
        const auto& p = e.props[pi];
        if (p.is_list) continue;
        if (p.name == "x") L.x = int(pi);
        if (p.name == "y") L.y = int(pi);
        if (p.name == "z") L.z = int(pi);
        if (p.name == "quality") {
          L.quality = int(pi);
          L.quality_type = p.type;
        }
      }
      if (L.x < 0 || L.y < 0 || L.z < 0) {
        fail(path, io_detail::at_line(e.header_line),
             "the vertex element has no scalar x, y and z properties", kPlyHint);
      }
    }
    if (e.name == "face") {
      for (size_t pi = 0; pi < e.props.size(); ++pi) {
        const auto& p = e.props[pi];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) L.face_list = int(pi);
      }
      if (L.face_list < 0) {
        fail(path, io_detail::at_line(e.header_line),
             "the face element has no 'vertex_indices' list", kPlyHint);
      }
    }
  }
  if (L.vertex_element == SIZE_MAX) fail(path, "header", "there is no 'vertex' element", kPlyHint);
  return L;
}

std::string q_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// What the user should know about the file's Q: how bytes were scaled, and how
// vertices at one position that disagree were merged.
void note_quality(const std::filesystem::path& path, const Layout& L, const WeldReport& w,
                  std::vector<std::string>& notes) {
  if (L.quality >= 0 && L.quality_type == Type::U8)
    notes.push_back(path.string() + ": the per-vertex quality is stored as bytes (uchar); read 0..255 as 0..1 "
                    "(value / 255)");
  if (w.quality_conflicts == 0) return;
  const Vec3d& p = w.first_position;
  notes.push_back(path.string() + ": warning: " + std::to_string(w.quality_conflicts) +
                  " vertices lie at the position of an earlier vertex but have another quality (the first at (" +
                  q_text(p.x) + ", " + q_text(p.y) + ", " + q_text(p.z) + "): " + q_text(w.first_kept) +
                  " and " + q_text(w.first_dropped) + "; the largest difference " + q_text(w.largest_difference) +
                  "); each was merged into the earlier vertex, keeping the earlier vertex's quality");
}

}  // namespace

TriangleMesh read_ply(const std::filesystem::path& path, const MeshReadOptions& opt) {
  const std::string data = io_detail::read_whole_file(path);
  const Header h = parse_header(path, data);
  Layout L = find_layout(path, h);
  L.max_triangles = opt.max_triangles;
  TriangleMesh m;
  if (h.format == Format::Ascii) {
    AsciiSource src{data.data() + h.body_offset, data.data() + data.size(), h.body_line};
    try {
      read_body(path, h, L, src, m);
    } catch (const std::invalid_argument& e) {
      fail(path, src.where(), "'" + std::string(e.what()) + "' is not a number", kPlyHint);
    }
  } else {
    BinarySource src{data.data(), data.data() + h.body_offset, data.data() + data.size(),
                     h.format == Format::BinaryBE};
    read_body(path, h, L, src, m);
  }
  if (m.faces.empty()) {
    fail(path, "", "the PLY file contains no faces", "export the model as a surface mesh, not a point cloud");
  }
  const WeldReport w = weld_vertices(m);
  if (opt.notes) note_quality(path, L, w, *opt.notes);
  return m;
}

}  // namespace curvy
