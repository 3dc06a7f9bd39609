// The steps before slicing keep Q vertex for vertex with the mesh that is sliced:
// a quality file in the model's own coordinates is matched by position on the
// loaded, repaired model, then placement and orientation move the vertices only.
#include <gtest/gtest.h>

#include <algorithm>

#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace curvy;

namespace {

/// Q as a function of the model-file position, distinct per vertex of the T shape: high
/// (about 0.9) at z = 20, where the bar's overhanging bottom is, low elsewhere.
float q_at(const Vec3d& v) {
  const double id = v.x / 40 + v.y / 20 + v.z / 100;  // different for every corner of the T
  return float((std::abs(v.z - 20) < 1e-9 ? 0.9 : 0.0) + 0.05 * id);
}

/// The model as `curvy saliency` sees it: loaded (welded) and repaired, file coordinates.
TriangleMesh loaded(const fs::path& file) {
  TriangleMesh m = load_mesh(file);
  validate_and_repair(m, file.string());
  return m;
}

/// Writes `m` with Q = q_at, its vertices listed in reverse order (a file need not keep the model's order).
void write_quality_file(const TriangleMesh& m, const fs::path& file) {
  TriangleMesh out;
  const uint32_t n = uint32_t(m.vertices.size());
  for (uint32_t k = 0; k < n; ++k) {
    out.vertices.push_back(m.vertices[n - 1 - k]);
    out.quality.push_back(q_at(m.vertices[n - 1 - k]));
  }
  for (const Face& f : m.faces) out.faces.push_back({n - 1 - f[0], n - 1 - f[1], n - 1 - f[2]});
  write_ply(out, file);
}

/// The T shape as a triangle soup STL with one duplicate and one degenerate triangle:
/// the reader welds it and repair removes two faces, so the model is not the file's soup.
fs::path write_t_soup(const fs::path& dir) {
  TriangleMesh t = test::make_t_shape();
  const Face duplicate = t.faces[3];
  t.faces.push_back(duplicate);
  t.faces.push_back({t.faces[0][0], t.faces[0][0], t.faces[0][1]});  // repeated vertex
  write_stl(t, dir / "t.stl");
  return dir / "t.stl";
}

Settings oriented_settings() {
  Settings s;
  s.model.scale = 2;
  s.model.rotate_deg = {0, 0, 30};
  s.orient.mode = OrientMode::Auto;
  s.orient.omega = 1;  // cost from Q only: the orientation has to read it
  return s;
}

}  // namespace

TEST(PrepareModel, QualityFollowsTheVerticesThroughRepairPlacementAndOrientation) {
  const auto dir = test::temp_dir("prepare-q");
  const fs::path model = write_t_soup(dir);
  const TriangleMesh ref = loaded(model);
  write_quality_file(ref, dir / "q.ply");

  SliceJobResult job;
  const PreparedModel p = prepare_model({model, dir / "q.ply"}, oriented_settings(), job);
  EXPECT_EQ(job.validation.duplicate_faces + job.validation.degenerate_faces, 2u);  // repair did remove faces
  ASSERT_EQ(p.mesh.vertices.size(), ref.vertices.size());
  ASSERT_EQ(p.quality.size(), p.mesh.vertices.size());
  EXPECT_EQ(p.quality_source, "file " + (dir / "q.ply").string());
  // Vertex i of the sliced mesh is the image of the model's vertex i under one similarity
  // (scale 2, rotations, translation): every pairwise distance is twice the model's...
  for (size_t i = 0; i < ref.vertices.size(); ++i)
    for (size_t j = i + 1; j < ref.vertices.size(); ++j)
      EXPECT_NEAR(norm(p.mesh.vertices[i] - p.mesh.vertices[j]), 2 * norm(ref.vertices[i] - ref.vertices[j]), 1e-6)
          << i << ", " << j;
  // ...and carries the Q painted at the model's vertex i.
  for (size_t i = 0; i < ref.vertices.size(); ++i) EXPECT_FLOAT_EQ(p.quality[i], q_at(ref.vertices[i])) << i;
  EXPECT_EQ(p.mesh.faces, ref.faces);  // same faces, same indices
}

TEST(PrepareModel, OrientationUsesTheFileQuality) {
  const auto dir = test::temp_dir("prepare-orient");
  const fs::path model = write_t_soup(dir);
  write_quality_file(loaded(model), dir / "q.ply");
  Settings upright_settings = oriented_settings();
  upright_settings.orient.mode = OrientMode::None;
  SliceJobResult a, b;
  const PreparedModel upright = prepare_model({model, dir / "q.ply"}, upright_settings, a);
  const PreparedModel oriented = prepare_model({model, dir / "q.ply"}, oriented_settings(), b);
  ASSERT_EQ(upright.quality.size(), upright.mesh.vertices.size());  // a file's Q is kept even without orienting
  // Eq. 1 with omega = 1 on each final mesh with its own Q, as placed (alpha = beta = 0).
  const double cost_upright = OrientObjective(upright.mesh, upright.quality, 1, 1, 45)(0, 0);
  const double cost_oriented = OrientObjective(oriented.mesh, oriented.quality, 1, 1, 45)(0, 0);
  EXPECT_GT(cost_upright, 0.05);  // the painted bar bottom hangs over the bed
  EXPECT_LT(cost_oriented, 0.5 * cost_upright);
  // The orientation message reports that cost and the file as the source.
  const auto msg = std::find_if(b.messages.begin(), b.messages.end(),
                                [](const std::string& m) { return m.rfind("orient:", 0) == 0; });
  ASSERT_NE(msg, b.messages.end());
  EXPECT_NE(msg->find("quality from file"), std::string::npos) << *msg;
}

TEST(PrepareModel, QualityFileOfAnotherMeshIsRefusedBeforePlacement) {
  const auto dir = test::temp_dir("prepare-bad");
  const fs::path model = write_t_soup(dir);
  // The placed mesh (build coordinates) has the model's vertices but not at the model's positions.
  Settings s = oriented_settings();
  s.orient.mode = OrientMode::None;
  SliceJobResult job;
  TriangleMesh placed = load_placed_mesh(model, s, job);
  placed.quality.assign(placed.vertices.size(), 0.5f);
  write_ply(placed, dir / "placed.ply");
  try {
    prepare_model({model, dir / "placed.ply"}, s, job);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("placed.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same position"), std::string::npos) << e.what();
  }
  // With quality.source=saliency the file is not read, and the job says so.
  s.quality.source = QualitySourceKind::Saliency;
  SliceJobResult ok;
  const PreparedModel p = prepare_model({model, dir / "placed.ply"}, s, ok);
  EXPECT_TRUE(p.quality.empty());  // nothing uses Q here and saliency is not computed for nothing
  EXPECT_TRUE(std::any_of(ok.messages.begin(), ok.messages.end(),
                          [](const std::string& m) { return m.find("not used") != std::string::npos; }));
}
