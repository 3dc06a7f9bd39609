// The 3MF reader (libzip + expat): compared with lib3mf's reader on packages
// lib3mf writes from every shared model, then the parts of the format real
// files use (units, _rels/.rels, components, p:path parts) and hostile input
// (cycles, deep or exponential components, lying sizes, DTDs, bad numbers).
#include <gtest/gtest.h>
#include <zip.h>

#include <Model/COM/NMR_DLLInterfaces.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "curvy/core/error.hpp"
#include "curvy/io/detail/threemf.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "io_test_util.hpp"
#include "lib3mf_reference.hpp"
#include "test_support.hpp"

namespace curvy {
namespace {

using namespace NMR;
namespace fs = std::filesystem;

constexpr const char* kHead =
    R"(<?xml version="1.0" encoding="UTF-8"?>)"
    "\n"
    R"(<model unit="UNIT" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02" )"
    R"(xmlns:p="http://schemas.microsoft.com/3dmanufacturing/production/2015/06">)";

/// A model part: `body` inside <model unit=...>.
std::string model_xml(const std::string& body, const std::string& unit = "millimeter") {
  std::string h = kHead;
  h.replace(h.find("UNIT"), 4, unit);
  return h + body + "</model>";
}

/// A tetrahedron mesh object (4 vertices, 4 triangles) with the given id.
std::string tetra_object(int id, double s = 1) {
  auto n = [s](double v) { return std::to_string(v * s); };
  return "<object id=\"" + std::to_string(id) + "\" type=\"model\"><mesh><vertices>" + "<vertex x=\"0\" y=\"0\" z=\"0\"/>" +
         "<vertex x=\"" + n(1) + "\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"" + n(1) + "\" z=\"0\"/>" +
         "<vertex x=\"0\" y=\"0\" z=\"" + n(1) + "\"/></vertices><triangles>" +
         R"(<triangle v1="0" v2="2" v3="1"/><triangle v1="0" v2="1" v3="3"/>)" +
         R"(<triangle v1="0" v2="3" v3="2"/><triangle v1="1" v2="2" v3="3"/>)" + "</triangles></mesh></object>";
}

TriangleMesh read_xml(const std::string& xml, const MeshReadOptions& opt = {}) {
  return io_detail::read_3mf_model_xml(xml, "test.model", opt);
}

/// The message of the Error(BadInput) that `f` throws ("" when none).
template <class F>
std::string bad_input(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput)) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Writes a zip (deflated entries) with libzip.
void write_zip(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(z, nullptr);
  for (const auto& [name, data] : entries) {
    zip_source_t* s = zip_source_buffer(z, data.data(), data.size(), 0);
    ASSERT_NE(s, nullptr);
    ASSERT_GE(zip_file_add(z, name.c_str(), s, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(z), 0);
}

const std::string kRels =
    R"(<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">)"
    R"(<Relationship Target="/3D/TARGET" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>)";

std::string rels_to(const std::string& target) {
  std::string r = kRels;
  r.replace(r.find("TARGET"), 6, target);
  return r;
}

// --- Compared with lib3mf ------------------------------------------------------

MODELTRANSFORM rotation_z(double deg, float tx, float ty, float tz) {
  const double a = deg * M_PI / 180;
  MODELTRANSFORM t{};
  t.m_fFields[0][0] = float(std::cos(a)), t.m_fFields[0][1] = float(-std::sin(a));
  t.m_fFields[1][0] = float(std::sin(a)), t.m_fFields[1][1] = float(std::cos(a));
  t.m_fFields[2][2] = 1.f;
  t.m_fFields[0][3] = tx, t.m_fFields[1][3] = ty, t.m_fFields[2][3] = tz;
  return t;
}

/// Writes `m` with lib3mf: one mesh object placed by a rotated build item, and
/// a components object holding it (scaled and rotated) placed by a second item.
void write_with_lib3mf(const TriangleMesh& m, const fs::path& path, DWORD unit) {
  PLib3MFModel* model = nullptr;
  ASSERT_EQ(lib3mf_createmodel(&model), LIB3MF_OK);
  ASSERT_EQ(lib3mf_model_setunit(model, unit), LIB3MF_OK);
  PLib3MFModelMeshObject* mesh = nullptr;
  ASSERT_EQ(lib3mf_model_addmeshobject(model, &mesh), LIB3MF_OK);
  std::vector<MODELMESHVERTEX> v;
  for (const auto& p : m.vertices) v.push_back({{float(p.x), float(p.y), float(p.z)}});
  std::vector<MODELMESHTRIANGLE> t;
  for (const auto& f : m.faces) t.push_back({{f[0], f[1], f[2]}});
  ASSERT_EQ(lib3mf_meshobject_setgeometry(mesh, v.data(), DWORD(v.size()), t.data(), DWORD(t.size())), LIB3MF_OK);
  MODELTRANSFORM t1 = rotation_z(30, 10, 20, 5);
  PLib3MFModelBuildItem* item1 = nullptr;
  ASSERT_EQ(lib3mf_model_addbuilditem(model, mesh, &t1, &item1), LIB3MF_OK);
  PLib3MFModelComponentsObject* comp = nullptr;
  PLib3MFModelComponent* c = nullptr;
  MODELTRANSFORM tc = rotation_z(-75, 0, 3, 1);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) tc.m_fFields[r][k] *= 0.5f;
  ASSERT_EQ(lib3mf_model_addcomponentsobject(model, &comp), LIB3MF_OK);
  ASSERT_EQ(lib3mf_componentsobject_addcomponent(comp, mesh, &tc, &c), LIB3MF_OK);
  MODELTRANSFORM t2 = rotation_z(200, 150, 0, 0);
  PLib3MFModelBuildItem* item2 = nullptr;
  ASSERT_EQ(lib3mf_model_addbuilditem(model, comp, &t2, &item2), LIB3MF_OK);
  PLib3MFModelWriter* writer = nullptr;
  ASSERT_EQ(lib3mf_model_querywriter(model, "3mf", &writer), LIB3MF_OK);
  ASSERT_EQ(lib3mf_writer_writetofileutf8(writer, path.c_str()), LIB3MF_OK);
  for (PLib3MFBase* h : {writer, item2, c, comp, item1, mesh, model}) lib3mf_release(h);
}

/// Same triangles, same positions: lib3mf keeps vertices and transforms in floats
/// (relative precision 6e-8 of the coordinates before the transforms), our reader
/// doubles, so positions agree to 1e-6 of the model's size (its bounding-box diagonal).
void expect_same_as_lib3mf(const fs::path& p) {
  const TriangleMesh ours = load_mesh(p);
  const TriangleMesh ref = test::read_3mf_with_lib3mf(p);
  const BBox3d box = ref.bbox();
  const double size = std::max(1.0, std::sqrt(dot(box.max - box.min, box.max - box.min)));
  ASSERT_EQ(ours.faces.size(), ref.faces.size()) << p;
  ASSERT_EQ(ours.vertices.size(), ref.vertices.size()) << p;
  size_t bad = 0;
  for (size_t i = 0; i < ours.vertices.size(); ++i) {
    const Vec3d a = ours.vertices[i], b = ref.vertices[i];
    for (const auto& [x, y] : {std::pair{a.x, b.x}, std::pair{a.y, b.y}, std::pair{a.z, b.z}})
      if (std::abs(x - y) > 1e-6 * size) {
        if (++bad < 4) ADD_FAILURE() << "vertex " << i << ": " << x << " vs lib3mf " << y << " (diff " << x - y << ")";
      }
  }
  EXPECT_EQ(bad, 0u) << p;
  size_t diff = 0;
  for (size_t f = 0; f < ours.faces.size(); ++f) diff += ours.faces[f] != ref.faces[f];
  EXPECT_EQ(diff, 0u) << p;
}

TEST(ThreeMfVsLib3mf, EverySharedModelReadsTheSame) {
  const fs::path dir = test::temp_dir("3mf_vs_lib3mf");
  DWORD unit = 0;
  for (const auto& e : fs::directory_iterator(test::shared_models_dir())) {
    const std::string ext = e.path().extension().string();
    if (ext != ".stl" && ext != ".obj") continue;
    const TriangleMesh m = load_mesh(e.path());
    if (m.faces.size() > 150000) continue;  // keeps the test fast; the others cover every feature
    const fs::path p = dir / (e.path().stem().string() + ".3mf");
    write_with_lib3mf(m, p, unit++ % 6);  // every unit, micron to meter
    SCOPED_TRACE(e.path().filename().string());
    expect_same_as_lib3mf(p);
  }
}

TEST(ThreeMfVsLib3mf, TestPackagesReadTheSame) {
  const fs::path dir = test::temp_dir("3mf_vs_lib3mf");
  test::write_test_3mf(dir / "cubes.3mf");
  expect_same_as_lib3mf(dir / "cubes.3mf");
  expect_same_as_lib3mf(fs::path(CURVY_DATA_DIR) / "../fuzz/corpus/3mf/tetra_components.3mf");
}

// --- What real files use ----------------------------------------------------------

TEST(ThreeMfReader, UnitsScaleToMillimetres) {
  const std::pair<const char*, double> units[] = {{"micron", 0.001}, {"millimeter", 1}, {"centimeter", 10},
                                                  {"inch", 25.4},    {"foot", 304.8},   {"meter", 1000}};
  for (const auto& [unit, mm] : units) {
    const TriangleMesh m = read_xml(model_xml("<resources>" + tetra_object(1, 2) +
                                                  R"(</resources><build><item objectid="1" transform="1 0 0 0 1 0 0 0 1 3 0 0"/></build>)",
                                              unit));
    ASSERT_EQ(m.faces.size(), 4u) << unit;
    const BBox3d b = m.bbox();
    EXPECT_NEAR(b.min.x, 3 * mm, 1e-9 * mm) << unit;  // the translation is in the unit too
    EXPECT_NEAR(b.max.x, 5 * mm, 1e-9 * mm) << unit;
    EXPECT_NEAR(b.max.z, 2 * mm, 1e-9 * mm) << unit;
  }
  EXPECT_TRUE(has(bad_input([] { read_xml(model_xml("", "furlong")); }), "is not a 3MF unit"));
}

TEST(ThreeMfReader, NestedComponentsComposeTransformsAndItemsMerge) {
  // object 2 = tetra 1 moved +10 x; object 3 = object 2 scaled 2x and moved +100 y; items: 1 and 3.
  const std::string xml = model_xml(
      "<resources>" + tetra_object(1) +
      R"(<object id="2"><components><component objectid="1" transform="1 0 0 0 1 0 0 0 1 10 0 0"/></components></object>)"
      R"(<object id="3"><components><component objectid="2" transform="2 0 0 0 2 0 0 0 2 0 100 0"/>)"
      R"(<component objectid="1"/></components></object>)"
      R"(<metadata name="Title">ignored</metadata></resources><build><item objectid="1" transform="1 0 0 0 1 0 0 0 1 -50 0 0"/><item objectid="3"/></build>)");
  TriangleMesh m = read_xml(xml);
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_NEAR(m.bbox().min.x, -50, 1e-12);
  const BBox3d b = m.bbox();
  EXPECT_NEAR(b.max.x, 22, 1e-12);  // (1 + 10) * 2
  EXPECT_NEAR(b.max.y, 102, 1e-12);
  const ValidationReport r = validate_and_repair(m, "xml");
  EXPECT_EQ(r.shells, 3u);
  EXPECT_NEAR(m.volume(), (1 + 8 + 1) / 6.0, 1e-12);
}

TEST(ThreeMfReader, RelsNameTheModelPartAndItsAbsenceFallsBack) {
  const fs::path dir = test::temp_dir("3mf_rels");
  const std::string one = model_xml("<resources>" + tetra_object(1) + R"(</resources><build><item objectid="1"/></build>)");
  const std::string two = model_xml("<resources>" + tetra_object(1) + tetra_object(2, 3) +
                                    R"(</resources><build><item objectid="1"/><item objectid="2"/></build>)");
  // _rels/.rels names 3D/other.model; the default part holds a different model.
  write_zip(dir / "rels.3mf", {{"_rels/.rels", rels_to("other.model")}, {"3D/3dmodel.model", one}, {"3D/other.model", two}});
  EXPECT_EQ(load_mesh(dir / "rels.3mf").faces.size(), 8u);
  write_zip(dir / "norels.3mf", {{"3D/3dmodel.model", two}});
  EXPECT_EQ(load_mesh(dir / "norels.3mf").faces.size(), 8u);
  write_zip(dir / "missing.3mf", {{"_rels/.rels", rels_to("gone.model")}, {"3D/3dmodel.model", one}});
  EXPECT_TRUE(has(bad_input([&] { load_mesh(dir / "missing.3mf"); }), "is not in the package"));
  write_zip(dir / "none.3mf", {{"readme.txt", "hello"}});
  EXPECT_TRUE(has(bad_input([&] { load_mesh(dir / "none.3mf"); }), "no 3D model part"));
}

// The production extension: Bambu Studio and OrcaSlicer keep meshes in
// 3D/Objects/*.model and reference them by p:path.
TEST(ThreeMfReader, ComponentsInOtherPartsByPath) {
  const fs::path dir = test::temp_dir("3mf_path");
  const std::string obj = model_xml("<resources>" + tetra_object(7, 2) + "</resources><build/>");
  const std::string root = model_xml(
      R"(<resources><object id="1"><components><component p:path="/3D/Objects/object_1.model" objectid="7" )"
      R"(transform="1 0 0 0 1 0 0 0 1 0 0 5"/></components></object></resources><build><item objectid="1"/></build>)");
  write_zip(dir / "bambu.3mf", {{"_rels/.rels", rels_to("3dmodel.model")}, {"3D/3dmodel.model", root},
                                {"3D/Objects/object_1.model", obj}});
  const TriangleMesh m = load_mesh(dir / "bambu.3mf");
  EXPECT_EQ(m.faces.size(), 4u);
  EXPECT_NEAR(m.bbox().min.z, 5, 1e-12);
  EXPECT_NEAR(m.bbox().max.z, 7, 1e-12);
  write_zip(dir / "broken.3mf", {{"3D/3dmodel.model", root}});
  EXPECT_TRUE(has(bad_input([&] { load_mesh(dir / "broken.3mf"); }), "3d/objects/object_1.model"));
}

TEST(ThreeMfReader, SupportAndOtherObjectsAreSkipped) {
  std::string support = tetra_object(2, 5);
  support.replace(support.find("type=\"model\""), 12, "type=\"support\"");
  const TriangleMesh m = read_xml(model_xml("<resources>" + tetra_object(1) + support +
                                            R"(</resources><build><item objectid="1"/><item objectid="2"/></build>)"));
  EXPECT_EQ(m.faces.size(), 4u);
  EXPECT_NEAR(m.bbox().max.x, 1, 1e-12);
}

// --- Hostile input ----------------------------------------------------------------

TEST(ThreeMfHostile, ErrorsSayWhatAndWhere) {
  const std::string build = R"(</resources><build><item objectid="1"/></build>)";
  std::string m = bad_input([&] {
    read_xml(model_xml(R"(<resources><object id="1"><mesh><vertices><vertex x="0" y="0" z="0"/></vertices>)"
                       "\n" R"(<triangles><triangle v1="0" v2="0" v3="5"/></triangles></mesh></object>)" + build));
  });
  EXPECT_TRUE(has(m, "test.model")) << m;
  EXPECT_TRUE(has(m, "line 3")) << m;
  EXPECT_TRUE(has(m, "refers to vertex 5 but the object has 1 vertices")) << m;
  for (const char* bad : {"nan", "inf", "1e999", "", "1,5", "0x10"}) {
    m = bad_input([&] {
      read_xml(model_xml(std::string(R"(<resources><object id="1"><mesh><vertices><vertex x=")") + bad +
                         R"(" y="0" z="0"/></vertices></mesh></object>)" + build));
    });
    EXPECT_TRUE(has(m, "not a finite number")) << bad << ": " << m;
  }
  m = bad_input([&] { read_xml(model_xml("<resources>" + tetra_object(1) + tetra_object(1) + build)); });
  EXPECT_TRUE(has(m, "object id 1 is defined twice")) << m;
  m = bad_input([&] { read_xml(model_xml("<resources>" + tetra_object(1) + R"(</resources><build><item objectid="9"/></build>)")); });
  EXPECT_TRUE(has(m, "refers to object 9")) << m;
  m = bad_input([&] { read_xml("<model><resources>"); });
  EXPECT_TRUE(has(m, "not well-formed")) << m;
  m = bad_input([&] { read_xml("<html/>"); });
  EXPECT_TRUE(has(m, "not <model>")) << m;
  m = bad_input([&] {
    read_xml(model_xml("<resources>" + tetra_object(1) + R"(</resources><build><item objectid="1" transform="1 0 0"/></build>)"));
  });
  EXPECT_TRUE(has(m, "not 12 finite numbers")) << m;
  m = bad_input([&] { read_xml(model_xml("<resources>" + tetra_object(1) + "</resources><build/>")); });
  EXPECT_TRUE(has(m, "no mesh triangles in its build items")) << m;
}

TEST(ThreeMfHostile, ComponentCyclesAndDeepNestingAreErrors) {
  std::string m = bad_input([] {
    read_xml(model_xml(R"(<resources><object id="1"><components><component objectid="2"/></components></object>)"
                       R"(<object id="2"><components><component objectid="1"/></components></object>)"
                       R"(</resources><build><item objectid="1"/></build>)"));
  });
  EXPECT_TRUE(has(m, "a cycle")) << m;
  std::string chain = "<resources>" + tetra_object(1);
  for (int i = 2; i <= 40; ++i)
    chain += "<object id=\"" + std::to_string(i) + "\"><components><component objectid=\"" + std::to_string(i - 1) +
             "\"/></components></object>";
  m = bad_input([&] { read_xml(model_xml(chain + R"(</resources><build><item objectid="40"/></build>)")); });
  EXPECT_TRUE(has(m, "nest more than 32 levels")) << m;
}

// 30 levels of two components each: 2^30 tetrahedra from a 3 kB part. Refused
// from the expanded counts, at once, before anything is copied.
TEST(ThreeMfHostile, ExponentialComponentsAreRefusedFromTheirCounts) {
  std::string xml = "<resources>" + tetra_object(1);
  for (int i = 2; i <= 31; ++i) {
    const std::string c = "<component objectid=\"" + std::to_string(i - 1) + "\"/>";
    xml += "<object id=\"" + std::to_string(i) + "\"><components>" + c + c + "</components></object>";
  }
  xml += R"(</resources><build><item objectid="31"/></build>)";
  const std::string m = bad_input([&] { read_xml(model_xml(xml)); });
  EXPECT_TRUE(has(m, "at least " + std::to_string(4ull << 30) + " triangles")) << m;
  EXPECT_TRUE(has(m, "--max-triangles")) << m;
  // Empty meshes instead: no triangles, but 2^30 instances to visit.
  std::string empty = R"(<resources><object id="1"><mesh><vertices/><triangles/></mesh></object>)";
  empty += xml.substr(xml.find("</object>") + 9);
  const std::string e = bad_input([&] { read_xml(model_xml(empty)); });
  EXPECT_TRUE(has(e, "object instances")) << e;
}

TEST(ThreeMfHostile, StoredTrianglesAndVerticesAreCountedWhileStreaming) {
  std::string tris = R"(<resources><object id="1"><mesh><vertices><vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/>)"
                     R"(<vertex x="0" y="1" z="0"/></vertices><triangles>)";
  for (int i = 0; i < 101; ++i) tris += R"(<triangle v1="0" v2="1" v3="2"/>)";
  tris += R"(</triangles></mesh></object></resources><build><item objectid="1"/></build>)";
  MeshReadOptions opt;
  opt.max_triangles = 100;
  std::string m = bad_input([&] { read_xml(model_xml(tris), opt); });
  EXPECT_TRUE(has(m, "more than the limit of 100 triangles")) << m;
  opt.max_triangles = 101;
  EXPECT_EQ(read_xml(model_xml(tris), opt).faces.size(), 101u);
  std::string verts = R"(<resources><object id="1"><mesh><vertices>)";
  for (int i = 0; i < 400; ++i) verts += "<vertex x=\"" + std::to_string(i) + R"(" y="0" z="0"/>)";
  verts += R"(</vertices></mesh></object></resources>)";
  m = bad_input([&] { read_xml(model_xml(verts), opt); });
  EXPECT_TRUE(has(m, "vertices")) << m;
  EXPECT_TRUE(has(m, "--max-triangles")) << m;
}

// Entity expansion ("billion laughs") needs a DTD; 3MF (OPC) forbids DTDs.
TEST(ThreeMfHostile, DtdsAreRefused) {
  const std::string xml = R"(<?xml version="1.0"?><!DOCTYPE model [<!ENTITY a "aaaaaaaaaa">)"
                          R"(<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]><model>&b;</model>)";
  const std::string m = bad_input([&] { read_xml(xml); });
  EXPECT_TRUE(has(m, "DTD")) << m;
}

// A zip whose directory declares a small model but which inflates to more: the
// bytes really inflated are counted, and the package is refused.
TEST(ThreeMfHostile, InflatingBeyondTheDeclaredSizeIsAnError) {
  const fs::path dir = test::temp_dir("3mf_lie");
  const std::string big = model_xml("<resources>" + tetra_object(1) + std::string(100000, ' ') +
                                    R"(</resources><build><item objectid="1"/></build>)");
  write_zip(dir / "ok.3mf", {{"3D/3dmodel.model", big}});
  EXPECT_EQ(load_mesh(dir / "ok.3mf").faces.size(), 4u);
  // Patch the declared uncompressed size (central directory and local header) to 1000 bytes.
  std::string z = test::read_bytes(dir / "ok.3mf");
  const uint32_t real = uint32_t(big.size());
  const std::string le(reinterpret_cast<const char*>(&real), 4);
  size_t patched = 0;
  for (size_t at = z.find(le); at != std::string::npos; at = z.find(le, at + 4), ++patched) {
    const uint32_t fake = 1000;
    std::memcpy(&z[at], &fake, 4);
  }
  ASSERT_EQ(patched, 2u);
  test::write_bytes(dir / "lie.3mf", z);
  const std::string m = bad_input([&] { load_mesh(dir / "lie.3mf"); });
  EXPECT_TRUE(has(m, "lie.3mf")) << m;
  EXPECT_FALSE(has(m, "not unpacked")) << m;
}

TEST(ThreeMfHostile, PackageFromMemoryMatchesTheFile) {
  const fs::path dir = test::temp_dir("3mf_mem");
  test::write_test_3mf(dir / "cubes.3mf");
  const std::string bytes = test::read_bytes(dir / "cubes.3mf");
  const TriangleMesh a = io_detail::read_3mf_package(bytes, "cubes.3mf");
  const TriangleMesh b = load_mesh(dir / "cubes.3mf");
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);
  // Every truncation of the package is an error, never a crash.
  for (size_t n = 0; n < bytes.size(); n += std::max<size_t>(1, bytes.size() / 97)) {
    try {
      io_detail::read_3mf_package(std::string_view(bytes).substr(0, n), "cut.3mf");
    } catch (const Error& e) {
      EXPECT_EQ(int(e.kind()), int(ErrorKind::BadInput)) << e.what();
    }
  }
}

}  // namespace
}  // namespace curvy
