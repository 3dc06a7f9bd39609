// QualitySlabs, the density field D^i (density.hpp), on faces whose answer is known: Q
// interpolated linearly across a downward face, nearest-sample values beyond it, upward
// faces ignored, the highest Q where projections overlap, empty slabs zero.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "curvy/core/error.hpp"
#include "curvy/toolpath/density.hpp"

namespace curvy {
namespace {

// A 10 x 10 mm square at height z facing down (two triangles), at x offset x0.
void add_down_square(TriangleMesh& m, double x0, double z) {
  const uint32_t b = uint32_t(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{x0, 0, z}, {x0 + 10, 0, z}, {x0 + 10, 10, z}, {x0, 10, z}});
  m.faces.push_back({b, b + 2, b + 1});  // normal -z
  m.faces.push_back({b, b + 3, b + 2});
}

geo::RasterGrid grid() {
  geo::RasterGrid g;
  g.x0 = -5;
  g.y0 = -5;
  g.cell = 0.5;
  g.nx = 50;  // x in [-5, 20)
  g.ny = 30;  // y in [-5, 10)
  return g;
}

float at(const geo::RasterGrid& g, const std::vector<float>& d, double x, double y) {
  int ix = 0, iy = 0;
  EXPECT_TRUE(g.locate({x, y}, ix, iy));
  return d[g.index(ix, iy)];
}

TEST(QualitySlabs, LinearAcrossADownwardFaceNearestBeyondIt) {
  TriangleMesh m;
  add_down_square(m, 0, 10);
  // Q = x / 10 on the square's vertices: 0 on its left edge, 1 on its right.
  const std::vector<float> q = {0, 1, 1, 0};
  const QualitySlabs slabs(m, q, {{5, 6}, {9.8, 10.2}});
  EXPECT_FALSE(slabs.uniform());
  EXPECT_EQ(slabs.faces_in(0), 0u);
  EXPECT_EQ(slabs.faces_in(1), 2u);
  const geo::RasterGrid g = grid();
  std::vector<uint8_t> sampled;
  const std::vector<float> d = slabs.density(1, g, &sampled);
  ASSERT_EQ(d.size(), g.size());
  for (double x : {1.25, 3.75, 6.25, 8.75})
    for (double y : {1.25, 5.25, 8.75}) EXPECT_NEAR(at(g, d, x, y), x / 10, 0.03) << x << ", " << y;
  // Beyond the sampled surface: the nearest sample's value.
  EXPECT_NEAR(at(g, d, 14.25, 5.25), 1.0, 0.03);
  EXPECT_NEAR(at(g, d, -3.75, 5.25), 0.0, 0.03);
  int ix = 0, iy = 0;
  ASSERT_TRUE(g.locate({5.25, 5.25}, ix, iy));
  EXPECT_EQ(sampled[g.index(ix, iy)], 1);
  ASSERT_TRUE(g.locate({14.25, 5.25}, ix, iy));
  EXPECT_EQ(sampled[g.index(ix, iy)], 0);
  // A slab with no face: D is zero everywhere.
  for (float v : slabs.density(0, g)) ASSERT_EQ(v, 0.f);
  // The slabs must come bottom up: out of order is a bug the class names.
  try {
    const QualitySlabs unsorted(m, q, {{9.8, 10.2}, {5, 6}});
    ADD_FAILURE() << "no error for unsorted slabs";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal) << e.what();
  }
}

// It keeps what it samples: the mesh and Q it was made from may go (a Studio stroke replaces
// Q while the pattern still reads the slabs), and the faces a change marks are the mesh's.
TEST(QualitySlabs, OutlivesItsInputs) {
  std::optional<QualitySlabs> slabs;
  {
    TriangleMesh m;
    add_down_square(m, 0, 10);
    add_down_square(m, 0, 5);
    std::vector<float> q = {0, 1, 1, 0, 1, 1, 1, 1};
    slabs.emplace(m, q, std::vector<std::pair<double, double>>{{4.8, 5.2}, {9.8, 10.2}});
    q.assign(q.size(), 0.5f);
    m.vertices.clear();
  }
  const geo::RasterGrid g = grid();
  const std::vector<float> d = slabs->density(1, g);
  EXPECT_NEAR(at(g, d, 1.25, 5.25), 0.125, 0.03);
  EXPECT_NEAR(at(g, d, 8.75, 5.25), 0.875, 0.03);
  for (double x : {1.25, 8.75}) EXPECT_NEAR(at(g, slabs->density(0, g), x, 5.25), 1.0, 1e-6);
  // Faces 2 and 3 (the lower square) lie in slab 0 only.
  EXPECT_EQ(slabs->slabs_with_faces({0, 0, 1, 0}), (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(slabs->slabs_with_faces({1, 0, 0, 0}), (std::vector<uint8_t>{0, 1}));
}

TEST(QualitySlabs, UpwardFacesDoNotCountAndOverlapsTakeTheHighestQ) {
  TriangleMesh m;
  add_down_square(m, 0, 10);     // Q 0.2
  add_down_square(m, 5, 10.1);   // Q 0.9, overlapping x in [5, 10]
  const uint32_t b = uint32_t(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{0, 0, 10.05}, {10, 0, 10.05}, {10, 10, 10.05}});
  m.faces.push_back({b, b + 1, b + 2});  // normal +z: the top of something below, never supported here
  std::vector<float> q(m.vertices.size(), 0.2f);
  for (size_t v = 4; v < 8; ++v) q[v] = 0.9f;
  for (size_t v = 8; v < 11; ++v) q[v] = 1.0f;
  const QualitySlabs slabs(m, q, {{9.8, 10.2}});
  EXPECT_EQ(slabs.faces_in(0), 4u);  // the two down squares, not the up face
  const geo::RasterGrid g = grid();
  const std::vector<float> d = slabs.density(0, g);
  EXPECT_NEAR(at(g, d, 2.25, 5.25), 0.2, 1e-4);  // only the first square (the up face's Q 1 is not read)
  EXPECT_NEAR(at(g, d, 7.25, 5.25), 0.9, 1e-4);  // both: the higher wins
  EXPECT_NEAR(at(g, d, 12.25, 5.25), 0.9, 1e-4); // only the second
  // The slabs a change of Q on a face reaches.
  std::vector<uint8_t> marked(m.faces.size(), 0);
  EXPECT_EQ(slabs.slabs_with_faces(marked), std::vector<uint8_t>{0});
  marked[2] = 1;
  EXPECT_EQ(slabs.slabs_with_faces(marked), std::vector<uint8_t>{1});
}

TEST(QualitySlabs, UniformQIsThatValueEverywhere) {
  TriangleMesh m;
  add_down_square(m, 0, 10);
  const std::vector<float> q(m.vertices.size(), 0.7f);
  const QualitySlabs slabs(m, q, {{5, 6}, {9.8, 10.2}});
  EXPECT_TRUE(slabs.uniform());
  const geo::RasterGrid g = grid();
  for (size_t k : {size_t(0), size_t(1)})
    for (float v : slabs.density(k, g)) ASSERT_FLOAT_EQ(v, 0.7f) << "slab " << k;
}

}  // namespace
}  // namespace curvy
