// 3MF: files written with lib3mf's own writer, read back through load_mesh;
// build item and component transforms must be applied and objects merged.
#include <gtest/gtest.h>

#include <Model/COM/NMR_DLLInterfaces.h>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace curvy {

using namespace NMR;
namespace fs = std::filesystem;

namespace test {

static MODELTRANSFORM translation(float x, float y, float z) {
  MODELTRANSFORM t{};
  for (int r = 0; r < 3; ++r) t.m_fFields[r][r] = 1.f;
  t.m_fFields[0][3] = x;
  t.m_fFields[1][3] = y;
  t.m_fFields[2][3] = z;
  return t;
}

/// Writes a 3MF with one 10 mm cube used by two build items (translated) and
/// by a components object (translated again), so three cubes in total.
void write_test_3mf(const fs::path& path) {
  PLib3MFModel* model = nullptr;
  ASSERT_EQ(lib3mf_createmodel(&model), LIB3MF_OK);
  PLib3MFModelMeshObject* mesh = nullptr;
  ASSERT_EQ(lib3mf_model_addmeshobject(model, &mesh), LIB3MF_OK);
  const TriangleMesh box = test::make_box(10, 10, 10);
  std::vector<MODELMESHVERTEX> v;
  for (const auto& p : box.vertices) v.push_back({{float(p.x), float(p.y), float(p.z)}});
  std::vector<MODELMESHTRIANGLE> t;
  for (const auto& f : box.faces) t.push_back({{f[0], f[1], f[2]}});
  ASSERT_EQ(lib3mf_meshobject_setgeometry(mesh, v.data(), DWORD(v.size()), t.data(), DWORD(t.size())), LIB3MF_OK);
  PLib3MFModelBuildItem* item1 = nullptr;
  PLib3MFModelBuildItem* item2 = nullptr;
  MODELTRANSFORM t1 = translation(100, 0, 0), t2 = translation(0, 50, 0);
  ASSERT_EQ(lib3mf_model_addbuilditem(model, mesh, &t1, &item1), LIB3MF_OK);
  ASSERT_EQ(lib3mf_model_addbuilditem(model, mesh, &t2, &item2), LIB3MF_OK);
  PLib3MFModelComponentsObject* comp = nullptr;
  PLib3MFModelComponent* c = nullptr;
  PLib3MFModelBuildItem* item3 = nullptr;
  MODELTRANSFORM tc = translation(0, 0, 20), t3 = translation(200, 0, 0);
  ASSERT_EQ(lib3mf_model_addcomponentsobject(model, &comp), LIB3MF_OK);
  ASSERT_EQ(lib3mf_componentsobject_addcomponent(comp, mesh, &tc, &c), LIB3MF_OK);
  ASSERT_EQ(lib3mf_model_addbuilditem(model, comp, &t3, &item3), LIB3MF_OK);
  PLib3MFModelWriter* writer = nullptr;
  ASSERT_EQ(lib3mf_model_querywriter(model, "3mf", &writer), LIB3MF_OK);
  ASSERT_EQ(lib3mf_writer_writetofileutf8(writer, path.c_str()), LIB3MF_OK);
  for (PLib3MFBase* h : {writer, item3, c, comp, item2, item1, mesh, model}) lib3mf_release(h);
}

}  // namespace test

namespace {


TEST(ThreeMfReader, AppliesBuildItemAndComponentTransformsAndMerges) {
  const fs::path p = test::temp_dir("3mf") / "cubes.3mf";
  test::write_test_3mf(p);
  ASSERT_TRUE(fs::exists(p));
  TriangleMesh m = load_mesh(p);
  EXPECT_EQ(m.faces.size(), 36u);
  EXPECT_EQ(m.vertices.size(), 24u);
  const BBox3d b = m.bbox();
  EXPECT_NEAR(b.min.x, 0, 1e-9);
  EXPECT_NEAR(b.max.x, 210, 1e-9);
  EXPECT_NEAR(b.max.y, 60, 1e-9);
  EXPECT_NEAR(b.max.z, 30, 1e-9);
  // The component cube sits at x 200..210, z 20..30.
  size_t high = 0;
  for (const auto& v : m.vertices) high += (v.x >= 200 && v.z >= 20) ? 1 : 0;
  EXPECT_EQ(high, 8u);
  const ValidationReport r = validate_and_repair(m, p.string());
  EXPECT_EQ(r.shells, 3u);
  EXPECT_TRUE(r.closed());
  EXPECT_NEAR(m.volume(), 3000, 1e-6);
}

// lib3mf writes m_fFields[0][1] = -1, m_fFields[1][0] = 1 as the 3MF
// attribute "0 1 0 -1 0 0 0 0 1 0 0 0" (checked by unpacking the file), which
// by the 3MF specification maps +X to +Y: a rotation of 90 degrees about Z.
TEST(ThreeMfReader, RotationFollowsTheSpecification) {
  PLib3MFModel* model = nullptr;
  ASSERT_EQ(lib3mf_createmodel(&model), LIB3MF_OK);
  PLib3MFModelMeshObject* mesh = nullptr;
  ASSERT_EQ(lib3mf_model_addmeshobject(model, &mesh), LIB3MF_OK);
  MODELMESHVERTEX v[3] = {{{1, 0, 0}}, {{0, 2, 0}}, {{0, 0, 3}}};
  MODELMESHTRIANGLE t[1] = {{{0, 1, 2}}};
  ASSERT_EQ(lib3mf_meshobject_setgeometry(mesh, v, 3, t, 1), LIB3MF_OK);
  MODELTRANSFORM m{};
  m.m_fFields[0][1] = -1;
  m.m_fFields[1][0] = 1;
  m.m_fFields[2][2] = 1;
  PLib3MFModelBuildItem* item = nullptr;
  ASSERT_EQ(lib3mf_model_addbuilditem(model, mesh, &m, &item), LIB3MF_OK);
  PLib3MFModelWriter* writer = nullptr;
  ASSERT_EQ(lib3mf_model_querywriter(model, "3mf", &writer), LIB3MF_OK);
  const fs::path p = test::temp_dir("3mf") / "rot.3mf";
  ASSERT_EQ(lib3mf_writer_writetofileutf8(writer, p.c_str()), LIB3MF_OK);
  for (PLib3MFBase* h : {writer, item, mesh, model}) lib3mf_release(h);
  const TriangleMesh r = load_mesh(p);
  ASSERT_EQ(r.vertices.size(), 3u);
  EXPECT_EQ(r.vertices[0], (Vec3d{0, 1, 0}));
  EXPECT_EQ(r.vertices[1], (Vec3d{-2, 0, 0}));
  EXPECT_EQ(r.vertices[2], (Vec3d{0, 0, 3}));
}

TEST(ThreeMfReader, NotAZipIsBadInputNamingTheFile) {
  const fs::path p = test::temp_dir("3mf") / "junk.3mf";
  test::write_bytes(p, "this is not a zip file at all");
  try {
    load_mesh(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput));
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
}

/// A 3MF whose one components object instantiates a 12-triangle cube `copies`
/// times: a file of a few kB that expands to 12 * copies triangles.
void write_instancing_3mf(const fs::path& path, int copies) {
  PLib3MFModel* model = nullptr;
  ASSERT_EQ(lib3mf_createmodel(&model), LIB3MF_OK);
  PLib3MFModelMeshObject* mesh = nullptr;
  ASSERT_EQ(lib3mf_model_addmeshobject(model, &mesh), LIB3MF_OK);
  const TriangleMesh box = test::make_box(1, 1, 1);
  std::vector<MODELMESHVERTEX> v;
  for (const auto& p : box.vertices) v.push_back({{float(p.x), float(p.y), float(p.z)}});
  std::vector<MODELMESHTRIANGLE> t;
  for (const auto& f : box.faces) t.push_back({{f[0], f[1], f[2]}});
  ASSERT_EQ(lib3mf_meshobject_setgeometry(mesh, v.data(), DWORD(v.size()), t.data(), DWORD(t.size())), LIB3MF_OK);
  PLib3MFModelComponentsObject* comp = nullptr;
  ASSERT_EQ(lib3mf_model_addcomponentsobject(model, &comp), LIB3MF_OK);
  std::vector<PLib3MFBase*> handles;
  for (int i = 0; i < copies; ++i) {
    PLib3MFModelComponent* c = nullptr;
    MODELTRANSFORM tc = test::translation(float(2 * (i % 100)), float(2 * (i / 100)), 0);
    ASSERT_EQ(lib3mf_componentsobject_addcomponent(comp, mesh, &tc, &c), LIB3MF_OK);
    handles.push_back(c);
  }
  PLib3MFModelBuildItem* item = nullptr;
  ASSERT_EQ(lib3mf_model_addbuilditem(model, comp, nullptr, &item), LIB3MF_OK);
  PLib3MFModelWriter* writer = nullptr;
  ASSERT_EQ(lib3mf_model_querywriter(model, "3mf", &writer), LIB3MF_OK);
  ASSERT_EQ(lib3mf_writer_writetofileutf8(writer, path.c_str()), LIB3MF_OK);
  for (PLib3MFBase* h : handles) lib3mf_release(h);
  for (PLib3MFBase* h : {writer, item, comp, mesh, model}) lib3mf_release(h);
}

// Components can expand a small file into a huge model: the limit is checked on
// the expanded count, before the triangles are copied.
TEST(ThreeMfReader, RefusesMoreTrianglesThanTheLimitAfterExpansion) {
  const fs::path p = test::temp_dir("3mf") / "instances.3mf";
  write_instancing_3mf(p, 500);  // 6000 triangles
  EXPECT_LT(fs::file_size(p), 200000u);
  MeshReadOptions opt;
  EXPECT_EQ(load_mesh(p, opt).faces.size(), 6000u);  // the default limit is generous
  opt.max_triangles = 5000;
  try {
    load_mesh(p, opt);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput));
    EXPECT_NE(m.find(p.string()), std::string::npos) << m;
    EXPECT_NE(m.find("limit of 5000 triangles"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-triangles"), std::string::npos) << m;
  }
  opt.max_triangles = 6000;
  EXPECT_EQ(load_mesh(p, opt).faces.size(), 6000u);
}

// A package that declares more model data than the limit allows is refused
// from its central directory, before anything is inflated.
TEST(ThreeMfReader, RefusesADeclaredModelSizeAboveTheLimitUnread) {
  const fs::path p = test::temp_dir("3mf") / "bomb.3mf";
  test::write_declared_size_zip(p, 4000000000u);  // 4 GB declared, ~200 bytes on disk
  EXPECT_LT(fs::file_size(p), 1000u);
  MeshReadOptions opt;
  opt.max_triangles = 1000000;  // room for 400 MB of XML
  try {
    load_mesh(p, opt);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("declares 4000 MB"), std::string::npos) << m;
    EXPECT_NE(m.find("not unpacked"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-triangles"), std::string::npos) << m;
  }
  // Under the limit the size check passes and the reader finds the data lies.
  test::write_declared_size_zip(p, 100);
  try {
    load_mesh(p, opt);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("not unpacked"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace curvy
