#include "lib3mf_reference.hpp"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "curvy/mesh/validate.hpp"

namespace curvy::test {

namespace {

using namespace NMR;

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

void check(LIB3MFRESULT r, const char* what) {
  if (r != LIB3MF_OK) throw std::runtime_error(std::string("lib3mf: ") + what + " failed (" + std::to_string(r) + ")");
}

/// m[row][col], column 3 = translation (lib3mf's MODELTRANSFORM layout).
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

void add_object(PLib3MFModelObjectResource* obj, const Affine& t, int depth, TriangleMesh& mesh) {
  if (depth > 32) throw std::runtime_error("lib3mf reference: components nest too deep");
  BOOL is_mesh = false, is_comp = false;
  check(lib3mf_object_ismeshobject(obj, &is_mesh), "ismeshobject");
  if (is_mesh) {
    DWORD nv = 0, nt = 0, got = 0;
    check(lib3mf_meshobject_getvertexcount(obj, &nv), "getvertexcount");
    check(lib3mf_meshobject_gettrianglecount(obj, &nt), "gettrianglecount");
    std::vector<MODELMESHVERTEX> verts(nv);
    std::vector<MODELMESHTRIANGLE> tris(nt);
    if (nv) check(lib3mf_meshobject_getvertices(obj, verts.data(), nv, &got), "getvertices");
    if (nt) check(lib3mf_meshobject_gettriangleindices(obj, tris.data(), nt, &got), "gettriangleindices");
    const uint32_t base = uint32_t(mesh.vertices.size());
    for (const auto& v : verts) mesh.vertices.push_back(t.apply({v.m_fPosition[0], v.m_fPosition[1], v.m_fPosition[2]}));
    for (const auto& tri : tris) mesh.faces.push_back({base + tri.m_nIndices[0], base + tri.m_nIndices[1], base + tri.m_nIndices[2]});
    return;
  }
  check(lib3mf_object_iscomponentsobject(obj, &is_comp), "iscomponentsobject");
  if (!is_comp) return;
  DWORD n = 0;
  check(lib3mf_componentsobject_getcomponentcount(obj, &n), "getcomponentcount");
  for (DWORD i = 0; i < n; ++i) {
    Handle comp, child;
    check(lib3mf_componentsobject_getcomponent(obj, i, comp.out()), "getcomponent");
    check(lib3mf_component_getobjectresource(comp.h, child.out()), "getobjectresource");
    BOOL has = false;
    Affine ct;
    check(lib3mf_component_hastransform(comp.h, &has), "hastransform");
    if (has) {
      MODELTRANSFORM mt;
      check(lib3mf_component_gettransform(comp.h, &mt), "gettransform");
      ct = Affine::from(mt);
    }
    add_object(child.h, ct.then_outer(t), depth + 1, mesh);
  }
}

}  // namespace

TriangleMesh read_3mf_with_lib3mf(const std::filesystem::path& path) {
  Handle model, reader, items;
  check(lib3mf_createmodel(model.out()), "createmodel");
  check(lib3mf_model_queryreader(model.h, "3mf", reader.out()), "queryreader");
  check(lib3mf_reader_readfromfileutf8(reader.h, path.c_str()), "readfromfile");
  DWORD unit = 1;
  check(lib3mf_model_getunit(model.h, &unit), "getunit");
  const double unit_mm[] = {0.001, 1, 10, 25.4, 304.8, 1000};
  if (unit > 5) throw std::runtime_error("lib3mf reference: unknown unit");
  check(lib3mf_model_getbuilditems(model.h, items.out()), "getbuilditems");
  TriangleMesh mesh;
  for (;;) {
    BOOL more = false;
    check(lib3mf_builditemiterator_movenext(items.h, &more), "movenext");
    if (!more) break;
    Handle item, obj;
    check(lib3mf_builditemiterator_getcurrent(items.h, item.out()), "getcurrent");
    check(lib3mf_builditem_getobjectresource(item.h, obj.out()), "getobjectresource");
    BOOL has = false;
    Affine t;
    check(lib3mf_builditem_hasobjecttransform(item.h, &has), "hasobjecttransform");
    if (has) {
      MODELTRANSFORM mt;
      check(lib3mf_builditem_getobjecttransform(item.h, &mt), "getobjecttransform");
      t = Affine::from(mt);
    }
    add_object(obj.h, t, 0, mesh);
  }
  for (Vec3d& v : mesh.vertices) v = v * unit_mm[unit];
  weld_vertices(mesh);
  return mesh;
}

}  // namespace curvy::test
