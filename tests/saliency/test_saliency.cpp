// Saliency (paper Sec. 3.2, Lee et al. 2005) on shapes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "curvy/core/rank_correlation.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/mesh/refine.hpp"
#include "curvy/mesh/topology.hpp"
#include "curvy/saliency/saliency.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

/// UV sphere of radius r (outward faces), optionally with a Gaussian bump of
/// height h and width w around direction `bump`.
TriangleMesh make_sphere(double r, int rings, int sectors, Vec3d bump = {}, double h = 0, double w = 1) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, r});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * j / sectors;
      m.vertices.push_back({r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    }
  m.vertices.push_back({0, 0, -r});
  const uint32_t s = uint32_t(sectors), last = uint32_t(m.vertices.size() - 1);
  auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * sectors + (j % sectors)); };
  for (int j = 0; j < sectors; ++j) m.faces.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < sectors; ++j) m.faces.push_back({last, at(rings - 1, j + 1), at(rings - 1, j)});
  (void)s;
  if (h != 0) {
    const Vec3d b = normalized(bump) * r;
    for (Vec3d& v : m.vertices) {
      const Vec3d d = v - b;
      v = normalized(v) * (r + h * std::exp(-dot(d, d) / (2 * w * w)));
    }
  }
  return m;
}

}  // namespace

TEST(MeanCurvature, SphereIsOneOverRadiusAndPositive) {
  const TriangleMesh m = make_sphere(5.0, 40, 80);
  const auto h = mean_curvature(m);
  std::vector<double> sorted(h.begin(), h.end());
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  EXPECT_NEAR(median, 1.0 / 5.0, 0.01);
  // Every vertex of the convex sphere bends outwards.
  EXPECT_GT(sorted.front(), 0.0);
}

TEST(MeanCurvature, InsideOutFlipsTheSign) {
  TriangleMesh m = make_sphere(5.0, 20, 40);
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  const auto h = mean_curvature(m);
  for (double x : h) EXPECT_LT(x, 0.0);
}

TEST(Saliency, TheBumpOnASphereIsTheMostSalient) {
  const Vec3d bump{1, 1, 0.3};
  const double r = 10;
  const TriangleMesh m = make_sphere(r, 90, 180, bump, 1.2, 0.8);
  const auto s = mesh_saliency(m);
  ASSERT_EQ(s.size(), m.vertices.size());
  const auto top = size_t(std::max_element(s.begin(), s.end()) - s.begin());
  EXPECT_FLOAT_EQ(s[top], 1.0f);
  const Vec3d b = normalized(bump) * r;
  EXPECT_LT(norm(m.vertices[top] - b), 3.0) << "most salient vertex is far from the bump";
  // The bump region is far more salient than the rest of the sphere.
  double in = 0, out = 0;
  size_t nin = 0, nout = 0;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    if (norm(m.vertices[v] - b) < 3.0) in += s[v], ++nin;
    else if (norm(m.vertices[v] - b) > 6.0) out += s[v], ++nout;
  }
  ASSERT_GT(nin, 0u);
  EXPECT_GT(in / double(nin), 5 * out / double(nout));
}

TEST(Saliency, RangeAndDeterminism) {
  const TriangleMesh box = test::make_box(10, 20, 30);
  for (float x : mesh_saliency(box)) {
    EXPECT_GE(x, 0.0f);
    EXPECT_LE(x, 1.0f);
  }
  const TriangleMesh m = make_sphere(3.0, 30, 60, {0, 1, 0}, 0.5, 0.4);
  EXPECT_EQ(mesh_saliency(m), mesh_saliency(m));
  // Saliency is a property of the shape: scaling the model changes nothing much.
  TriangleMesh big = m;
  for (Vec3d& v : big.vertices) v = v * 7.0;
  const auto a = mesh_saliency(m), b = mesh_saliency(big);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-3);
}

TEST(Saliency, EmptyMeshGivesNothing) { EXPECT_TRUE(mesh_saliency(TriangleMesh{}).empty()); }

TEST(Saliency, BunnyPeaksAreConcentrated) {
  const TriangleMesh m = load_mesh(test::shared_models_dir() / "bunny.obj");
  const auto s = mesh_saliency(m);  // timed in bench/orient_saliency, not here
  ASSERT_EQ(s.size(), m.vertices.size());
  // Saliency is concentrated: most of the surface is far below the peaks.
  std::vector<float> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_FLOAT_EQ(sorted.back(), 1.0f);
  EXPECT_LT(sorted[sorted.size() / 2], 0.5f);
}

namespace {

class SaliencyApproximations : public ::testing::TestWithParam<test::ModelCase> {};

}  // namespace

// The proxy (cell clusters per sigma, for dense meshes) and the bounded method (clustered
// sums, evaluated once per cell of vertices and carried to each by the gradient) rank the
// vertices about as the unbounded exact sums do, on every shared model, each forced on even
// where Auto would keep the exact sums (CAD meshes of a few long triangles, where ranks of
// nearly flat saliency move most, are the least close). The exact sums are computed once.
TEST_P(SaliencyApproximations, RankVerticesAsTheExactSumsDo) {
  TriangleMesh m = load_mesh(GetParam().path());
  validate_and_repair(m, GetParam().file);
  SaliencyOptions exact;
  exact.method = SaliencyMethod::Exact;
  const auto a = mesh_saliency(m, exact);
  const std::pair<SaliencyMethod, const char*> methods[] = {{SaliencyMethod::Proxy, "proxy"},
                                                             {SaliencyMethod::Bounded, "bounded"}};
  for (const auto& [method, name] : methods) {
    SaliencyOptions o;
    o.method = method;
    const auto b = mesh_saliency(m, o);
    ASSERT_EQ(a.size(), b.size()) << name;
    for (float x : b) {
      ASSERT_GE(x, 0.0f) << name;
      ASSERT_LE(x, 1.0f) << name;
    }
    const double rho = spearman_rho(a, b);
    RecordProperty(std::string(name) + "_spearman_rho", std::to_string(rho));
    EXPECT_GE(rho, 0.95) << GetParam().file << " " << name;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedModels, SaliencyApproximations, ::testing::ValuesIn(test::shared_model_suite()),
                         test::model_case_name);

namespace {
/// The bunny with its last `share` of the x extent refined by longest-edge
/// bisection until the mesh has `faces` faces: dense detail in one part, the
/// rest as scanned.
TriangleMesh locally_dense_bunny(size_t faces, double share) {
  TriangleMesh m = load_mesh(test::shared_models_dir() / "bunny.obj");
  const BBox3d box = m.bbox();
  const double x_from = box.max.x - share * (box.max.x - box.min.x);
  std::vector<uint32_t> opposite = opposite_sides(MeshTopology(m));
  for (double edge = 0.01 * box.diagonal(); m.faces.size() < faces; edge *= 0.8) {
    RefineOptions o;
    o.max_edge = edge;
    o.max_new_faces = faces - m.faces.size();
    refine_faces(m, opposite, [&](uint32_t f) {
      const Face& t = m.faces[f];
      return (m.vertices[t[0]].x + m.vertices[t[1]].x + m.vertices[t[2]].x) / 3 >= x_from;
    }, o);
  }
  return m;
}
}  // namespace

// Where a mesh is dense in one part, the exact sums cost that part's density
// (each of its vertices visits thousands) while the mesh's average density
// looks harmless: Auto counts what they would visit and takes the bounded
// method, whose result ranks the vertices as the exact sums do.
TEST(Saliency, AutoBoundsALocallyDenseMeshAndKeepsTheRanks) {
  const TriangleMesh m = locally_dense_bunny(120000, 0.1);
  const TriangleMesh bunny = load_mesh(test::shared_models_dir() / "bunny.obj");
  EXPECT_GT(saliency_exact_neighbours(m), 2 * saliency_exact_neighbours(bunny));
  EXPECT_TRUE(saliency_uses_proxy(m));
  SaliencyOptions exact;
  exact.method = SaliencyMethod::Exact;
  const auto a = mesh_saliency(m, exact), b = mesh_saliency(m);
  const double rho = spearman_rho(a, b);
  RecordProperty("spearman_rho", std::to_string(rho));
  EXPECT_GE(rho, 0.99);
}

// Auto keeps the exact sums on the bunny and takes the bounded method on a
// dense sphere; the window's share of the vertices follows the density, not the scale.
TEST(Saliency, AutoTakesTheProxyOnDenseMeshesOnly) {
  const TriangleMesh bunny = load_mesh(test::shared_models_dir() / "bunny.obj");
  EXPECT_FALSE(saliency_uses_proxy(bunny));
  const TriangleMesh coarse = make_sphere(10, 60, 120), dense = make_sphere(10, 400, 800);
  EXPECT_FALSE(saliency_uses_proxy(coarse));
  EXPECT_TRUE(saliency_uses_proxy(dense));
  // The count around a sample of the vertices is the mean over all of them:
  // every vertex within R = 2 * 12 * 0.003 * diagonal of every vertex, counted.
  const double radius = 2 * 12 * 0.003 * coarse.bbox().diagonal();
  double pairs = 0;
  for (const Vec3d& a : coarse.vertices)
    for (const Vec3d& b : coarse.vertices) pairs += norm(a - b) <= radius ? 1 : 0;
  const double mean = pairs / double(coarse.vertices.size());
  EXPECT_NEAR(saliency_exact_neighbours(coarse), mean, 0.1 * mean);
  SaliencyOptions o;
  o.method = SaliencyMethod::Exact;
  EXPECT_FALSE(saliency_uses_proxy(dense, o));
  o.method = SaliencyMethod::Proxy;
  EXPECT_TRUE(saliency_uses_proxy(coarse, o));
  o.method = SaliencyMethod::Bounded;
  EXPECT_TRUE(saliency_uses_proxy(coarse, o));
}

// On a dense sphere the proxy still finds the bump.
TEST(Saliency, ProxyFindsTheBumpOnADenseSphere) {
  const Vec3d bump{1, 1, 0.3};
  const TriangleMesh m = make_sphere(10, 200, 400, bump, 1.2, 0.8);
  SaliencyOptions proxy;
  proxy.method = SaliencyMethod::Proxy;
  const auto a = mesh_saliency(m, proxy);
  const auto top = size_t(std::max_element(a.begin(), a.end()) - a.begin());
  EXPECT_FLOAT_EQ(a[top], 1.0f);
  EXPECT_LT(norm(m.vertices[top] - normalized(bump) * 10.0), 3.0);
}
