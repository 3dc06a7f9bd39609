// Wavefront OBJ reader: `v` and `f` only. Polygons are split into triangle
// fans; `f a/b/c` forms and negative (relative) indices are accepted; texture
// coordinates, normals, groups and materials are ignored.
#include <algorithm>
#include <cstdlib>

#include "curvy/io/detail/reader_util.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"

namespace curvy {

namespace {

using io_detail::fail;

const char* kObjHint = "the file is damaged or not a valid OBJ file; re-export it from the modelling program";

/// A face corner's vertex index as written (1-based, or negative = relative).
bool parse_corner(std::string_view tok, int64_t& out) {
  const size_t slash = tok.find('/');
  const std::string_view num = tok.substr(0, slash);
  if (num.empty()) return false;
  const char* b = num.data();
  const char* e = num.data() + num.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

struct ForwardRef {
  size_t face, line;
  int64_t index;
};

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& path, const MeshReadOptions& opt) {
  const std::string data = io_detail::read_whole_file(path);
  TriangleMesh m;
  // Rough upper bounds from the size, so big files do not reallocate often.
  m.vertices.reserve(data.size() / 40);
  m.faces.reserve(opt.max_triangles ? std::min(data.size() / 20, opt.max_triangles) : data.size() / 20);
  io_detail::LineReader lines(data);
  io_detail::LineScanner s{};
  std::vector<uint32_t> poly;
  std::vector<ForwardRef> forward;  // indices past the vertices read so far
  while (lines.next(s)) {
    s.skip_space();
    if (s.p >= s.end || *s.p == '#') continue;
    const std::string_view kw = s.token();
    if (kw == "v") {
      Vec3d v;
      if (!s.number(v.x) || !s.number(v.y) || !s.number(v.z)) {
        fail(path, io_detail::at_line(lines.line),
             "vertex " + std::to_string(m.vertices.size()) + ": expected three numbers after 'v'", kObjHint);
      }
      m.vertices.push_back(v);  // extra values (w, colours) are ignored
    } else if (kw == "f") {
      poly.clear();
      const int64_t nv = int64_t(m.vertices.size());
      for (std::string_view tok = s.token(); !tok.empty(); tok = s.token()) {
        int64_t idx = 0;
        if (!parse_corner(tok, idx) || idx == 0) {
          fail(path, io_detail::at_line(lines.line),
               "face " + std::to_string(m.faces.size()) + ": '" + std::string(tok.substr(0, 40)) +
                   "' is not a vertex index (OBJ indices start at 1)",
               kObjHint);
        }
        if (idx < 0) {
          if (-idx > nv) {
            fail(path, io_detail::at_line(lines.line),
                 "face " + std::to_string(m.faces.size()) + " refers to relative vertex " +
                     std::to_string(idx) + " but only " + std::to_string(nv) + " vertices precede it",
                 kObjHint);
          }
          idx = nv + idx + 1;
        }
        if (idx > int64_t(UINT32_MAX)) idx = int64_t(UINT32_MAX);
        if (idx > nv) forward.push_back({m.faces.size(), lines.line, idx});
        poly.push_back(uint32_t(idx - 1));
      }
      if (poly.size() < 3) {
        fail(path, io_detail::at_line(lines.line),
             "face " + std::to_string(m.faces.size()) + " has " + std::to_string(poly.size()) +
                 " vertices; a face needs at least 3",
             kObjHint);
      }
      io_detail::check_triangle_limit(path, io_detail::at_line(lines.line), m.faces.size() + poly.size() - 2,
                                      opt.max_triangles);
      for (size_t k = 1; k + 1 < poly.size(); ++k) m.faces.push_back({poly[0], poly[k], poly[k + 1]});
    }
    // vt, vn, vp, g, o, s, usemtl, mtllib, l and other statements are ignored.
  }
  for (const auto& fr : forward) {
    if (fr.index > int64_t(m.vertices.size())) {
      fail(path, io_detail::at_line(fr.line),
           "face " + std::to_string(fr.face) + " refers to vertex " + std::to_string(fr.index) +
               " but the file has " + std::to_string(m.vertices.size()) + " vertices",
           kObjHint);
    }
  }
  if (m.faces.empty()) {
    fail(path, "", "the OBJ file contains no faces ('f' lines)",
         "export the model as a surface mesh, not as points or lines");
  }
  weld_vertices(m);
  return m;
}

}  // namespace curvy
