// 3MF reader through lib3mf 1.8's C interface. Every build item is
// instantiated with its transform (components are expanded recursively with
// their own transforms) and all resulting meshes are merged into one.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Model/COM/NMR_DLLInterfaces.h>

#include "curvy/io/detail/reader_util.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"

namespace curvy {

namespace {

using namespace NMR;
using io_detail::fail;

const char* k3mfHint = "the file is damaged or not a 3MF file; re-export it";

/// Owns one lib3mf handle.
struct Handle {
  PLib3MFBase* h = nullptr;
  Handle() = default;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (h) lib3mf_release(h);
  }
  PLib3MFBase** out() { return &h; }
};

/// Row-major affine 3x4 transform (lib3mf's layout: m[row][col], column 3 = translation).
struct Affine {
  double m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  static Affine from(const MODELTRANSFORM& t) {
    Affine a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) a.m[r][c] = t.m_fFields[r][c];
    return a;
  }
  Vec3d apply(const Vec3d& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  /// this * inner (inner applied first).
  Affine then_outer(const Affine& outer) const {
    Affine r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = (j == 3) ? outer.m[i][3] : 0.0;
        for (int k = 0; k < 3; ++k) s += outer.m[i][k] * m[k][j];
        r.m[i][j] = s;
      }
    return r;
  }
};

std::string too_many(size_t n, size_t limit) {
  return "the model holds at least " + std::to_string(n) + " triangles (components expanded), more than the limit of " +
         std::to_string(limit) + " triangles";
}
const char* kLimitHint = "raise the limit with --max-triangles N (or --set model.max_triangles=N) if the file is trusted";

uint64_t le(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

/// The uncompressed sizes the zip's central directory declares for its entries
/// ending in ".model" (the 3MF mesh parts), summed; nullopt when there is no
/// readable central directory (lib3mf then reports the damage). Reads only the
/// directory, never the compressed data. ZIP64 sizes are read from their extra field.
std::optional<uint64_t> declared_model_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  f.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(f.tellg());
  if (size < 22) return std::nullopt;
  // The end-of-central-directory record: in the last 22 + 65535 bytes.
  const uint64_t tail = std::min<uint64_t>(size, 22 + 65535);
  std::vector<unsigned char> t(tail);
  f.seekg(static_cast<std::streamoff>(size - tail));
  f.read(reinterpret_cast<char*>(t.data()), static_cast<std::streamsize>(tail));
  if (!f) return std::nullopt;
  size_t eocd = std::string::npos;
  for (size_t i = tail - 22 + 1; i-- > 0;)
    if (le(&t[i], 4) == 0x06054b50) {
      eocd = i;
      break;
    }
  if (eocd == std::string::npos) return std::nullopt;
  uint64_t entries = le(&t[eocd + 10], 2), cd_size = le(&t[eocd + 12], 4), cd_off = le(&t[eocd + 16], 4);
  if ((entries == 0xFFFF || cd_size == 0xFFFFFFFF || cd_off == 0xFFFFFFFF) && eocd >= 20 &&
      le(&t[eocd - 20], 4) == 0x07064b50) {
    // ZIP64: the locator points at the ZIP64 end record.
    const uint64_t z = le(&t[eocd - 20 + 8], 8);
    unsigned char r[56];
    f.seekg(static_cast<std::streamoff>(z));
    if (!f.read(reinterpret_cast<char*>(r), sizeof r) || le(r, 4) != 0x06064b50) return std::nullopt;
    entries = le(r + 32, 8), cd_size = le(r + 40, 8), cd_off = le(r + 48, 8);
  }
  if (cd_off > size || cd_size > size - cd_off || cd_size > (uint64_t(1) << 30)) return std::nullopt;
  std::vector<unsigned char> cd(cd_size);
  f.seekg(static_cast<std::streamoff>(cd_off));
  if (!f.read(reinterpret_cast<char*>(cd.data()), static_cast<std::streamsize>(cd_size))) return std::nullopt;
  uint64_t total = 0;
  size_t p = 0;
  for (uint64_t e = 0; e < entries && p + 46 <= cd.size(); ++e) {
    if (le(&cd[p], 4) != 0x02014b50) return std::nullopt;
    uint64_t usize = le(&cd[p + 24], 4);
    const size_t name_len = le(&cd[p + 28], 2), extra_len = le(&cd[p + 30], 2), comment_len = le(&cd[p + 32], 2);
    if (p + 46 + name_len + extra_len > cd.size()) return std::nullopt;
    const std::string name(reinterpret_cast<const char*>(&cd[p + 46]), name_len);
    if (usize == 0xFFFFFFFF) {  // the ZIP64 extra field (id 1) holds the size first
      for (size_t x = p + 46 + name_len; x + 4 <= p + 46 + name_len + extra_len;) {
        const uint64_t id = le(&cd[x], 2), len = le(&cd[x + 2], 2);
        if (id == 1 && len >= 8 && x + 12 <= cd.size()) usize = le(&cd[x + 4], 8);
        x += 4 + len;
      }
    }
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.size() >= 6 && lower.compare(lower.size() - 6, 6, ".model") == 0) total += usize;
    p += 46 + name_len + extra_len + comment_len;
  }
  return total;
}

struct Reader3mf {
  const std::filesystem::path& path;
  TriangleMesh mesh;
  size_t max_triangles = 0;  ///< 0: no limit

  void check(LIB3MFRESULT r, PLib3MFBase* obj, const char* what) const {
    if (r == LIB3MF_OK) return;
    std::string detail;
    DWORD code = 0;
    LPCSTR msg = nullptr;
    if (obj && lib3mf_getlasterror(obj, &code, &msg) == LIB3MF_OK && msg) detail = std::string(": ") + msg;
    fail(path, "", std::string(what) + " failed (lib3mf error " + std::to_string(r) + detail + ")", k3mfHint);
  }

  void add_mesh(PLib3MFModelMeshObject* obj, const Affine& t) {
    DWORD nv = 0, nt = 0;
    check(lib3mf_meshobject_getvertexcount(obj, &nv), obj, "reading the vertex count");
    check(lib3mf_meshobject_gettrianglecount(obj, &nt), obj, "reading the triangle count");
    // Before allocating: components may instantiate one mesh many times.
    if (max_triangles && mesh.faces.size() + nt > max_triangles) fail(path, "", too_many(mesh.faces.size() + nt, max_triangles), kLimitHint);
    std::vector<MODELMESHVERTEX> verts(nv);
    std::vector<MODELMESHTRIANGLE> tris(nt);
    DWORD got = 0;
    if (nv) check(lib3mf_meshobject_getvertices(obj, verts.data(), nv, &got), obj, "reading vertices");
    if (nt) check(lib3mf_meshobject_gettriangleindices(obj, tris.data(), nt, &got), obj, "reading triangles");
    const uint32_t base = uint32_t(mesh.vertices.size());
    for (const auto& v : verts) mesh.vertices.push_back(t.apply({v.m_fPosition[0], v.m_fPosition[1], v.m_fPosition[2]}));
    for (DWORD i = 0; i < nt; ++i) {
      Face f;
      for (int k = 0; k < 3; ++k) {
        const DWORD idx = tris[i].m_nIndices[k];
        if (idx >= nv) {
          fail(path, "", "triangle " + std::to_string(i) + " of a mesh object refers to vertex " +
                             std::to_string(idx) + " but the object has " + std::to_string(nv) + " vertices",
               k3mfHint);
        }
        f[size_t(k)] = base + idx;
      }
      mesh.faces.push_back(f);
    }
  }

  void add_object(PLib3MFModelObjectResource* obj, const Affine& t, int depth) {
    if (depth > 32) fail(path, "", "components nest more than 32 levels deep (a cycle?)", k3mfHint);
    BOOL is_mesh = false, is_comp = false;
    check(lib3mf_object_ismeshobject(obj, &is_mesh), obj, "querying an object");
    if (is_mesh) return add_mesh(obj, t);
    check(lib3mf_object_iscomponentsobject(obj, &is_comp), obj, "querying an object");
    if (!is_comp) return;
    DWORD n = 0;
    check(lib3mf_componentsobject_getcomponentcount(obj, &n), obj, "reading components");
    for (DWORD i = 0; i < n; ++i) {
      Handle comp, child;
      check(lib3mf_componentsobject_getcomponent(obj, i, comp.out()), obj, "reading a component");
      check(lib3mf_component_getobjectresource(comp.h, child.out()), comp.h, "reading a component's object");
      BOOL has = false;
      Affine ct;
      check(lib3mf_component_hastransform(comp.h, &has), comp.h, "reading a component transform");
      if (has) {
        MODELTRANSFORM mt;
        check(lib3mf_component_gettransform(comp.h, &mt), comp.h, "reading a component transform");
        ct = Affine::from(mt);
      }
      add_object(child.h, ct.then_outer(t), depth + 1);
    }
  }

  void read() {
    Handle model, reader, items;
    check(lib3mf_createmodel(model.out()), nullptr, "creating a lib3mf model");
    check(lib3mf_model_queryreader(model.h, "3mf", reader.out()), model.h, "creating a 3MF reader");
    check(lib3mf_reader_readfromfileutf8(reader.h, path.c_str()), reader.h, "reading the 3MF package");
    check(lib3mf_model_getbuilditems(model.h, items.out()), model.h, "listing build items");
    for (;;) {
      BOOL more = false;
      check(lib3mf_builditemiterator_movenext(items.h, &more), items.h, "listing build items");
      if (!more) break;
      Handle item, obj;
      check(lib3mf_builditemiterator_getcurrent(items.h, item.out()), items.h, "reading a build item");
      check(lib3mf_builditem_getobjectresource(item.h, obj.out()), item.h, "reading a build item's object");
      BOOL has = false;
      Affine t;
      check(lib3mf_builditem_hasobjecttransform(item.h, &has), item.h, "reading a build item transform");
      if (has) {
        MODELTRANSFORM mt;
        check(lib3mf_builditem_getobjecttransform(item.h, &mt), item.h, "reading a build item transform");
        t = Affine::from(mt);
      }
      add_object(obj.h, t, 0);
    }
  }
};

}  // namespace

TriangleMesh read_3mf(const std::filesystem::path& path, const MeshReadOptions& opt) {
  {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': it does not exist or is not a file");
    }
  }
  if (opt.max_triangles) {
    const auto bytes = declared_model_bytes(path);
    const double allowed = kMaxModelBytesPerTriangle * double(opt.max_triangles);
    if (bytes && double(*bytes) > allowed) {
      fail(path, "",
           "the package declares " + std::to_string(*bytes / 1000000) + " MB of model data, room for more than the " +
               "limit of " + std::to_string(opt.max_triangles) + " triangles; not unpacked",
           kLimitHint);
    }
  }
  Reader3mf r{path, {}, opt.max_triangles};
  try {
    r.read();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "", std::string("lib3mf failed: ") + e.what(), k3mfHint);
  }
  if (r.mesh.faces.empty()) {
    fail(path, "", "the 3MF file has no mesh triangles in its build items", "check that the model was exported with its geometry");
  }
  weld_vertices(r.mesh);
  return std::move(r.mesh);
}

}  // namespace curvy
