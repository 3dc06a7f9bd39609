// Build orientation (paper Sec. 3.3, eq. 1-2): the objective against an
// explicit reference, known optima, the omega trade-off, and the optimiser
// against a 2-degree brute-force grid on the small shared models.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/mesh/validate.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/saliency/saliency.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {

/// Eq. 1-2 the slow way: rotate the mesh, ask the shared overhang rule which
/// faces need support, sum their weights.
double reference_cost(const TriangleMesh& mesh, const std::vector<float>& q, double alpha, double beta,
                      double omega, double p, double phi_deg) {
  TriangleMesh r = mesh;
  orient_rotate_mesh(r, alpha, beta);
  const auto need = faces_needing_support(r, phi_deg);
  double total = 0, cost = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) total += mesh.face_area(f);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!need[f]) continue;
    const auto& t = mesh.faces[f];
    const double qj = q.empty() ? 0.0 : (double(q[t[0]]) + q[t[1]] + q[t[2]]) / 3.0;
    const double a = mesh.face_area(f) / total;
    cost += (1 - omega) * a + omega * a * std::pow(qj, 1.0 / p);
  }
  return cost;
}

std::vector<float> random_quality(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<float> q(n);
  for (float& x : q) x = u(rng);
  return q;
}

/// A solid of revolution of the profile (r, z), from the axis at the bottom to the axis at the top.
TriangleMesh revolve(const std::vector<std::pair<double, double>>& prof, int n) {
  TriangleMesh m;
  const size_t rings = prof.size() - 2;  // first and last points are on the axis
  m.vertices.push_back({0, 0, prof.front().second});
  for (size_t i = 1; i <= rings; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = 2 * kPi * j / n;
      m.vertices.push_back({prof[i].first * std::cos(a), prof[i].first * std::sin(a), prof[i].second});
    }
  m.vertices.push_back({0, 0, prof.back().second});
  const uint32_t top = uint32_t(m.vertices.size() - 1);
  auto at = [&](size_t i, int j) { return uint32_t(1 + (i - 1) * size_t(n) + size_t(j % n)); };
  for (int j = 0; j < n; ++j) m.faces.push_back({0, at(1, j + 1), at(1, j)});
  for (size_t i = 1; i < rings; ++i)
    for (int j = 0; j < n; ++j) {
      m.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  for (int j = 0; j < n; ++j) m.faces.push_back({top, at(rings, j), at(rings, j + 1)});
  return m;
}

/// Mushroom: a stem of radius 4 and height 20 under a cap that is a sphere of
/// radius 10 cut at 150 degrees from its top, so its flat underside is a ring
/// from r = 4 to r = 5 at z = 20 (flagged in `underside_vertex`). Upright only
/// that ring hangs; tipped over the cap's round top hangs instead.
TriangleMesh make_mushroom(std::vector<char>& underside_vertex) {
  const double rs = 4, rc = 10, h = 20, cut = deg_to_rad(150);
  const double c = h - rc * std::cos(cut);  // sphere centre height
  std::vector<std::pair<double, double>> prof = {{0, 0}, {rs, 0}, {rs, h}};
  constexpr int kBands = 30;
  for (int k = 0; k < kBands; ++k) {
    const double t = cut * (kBands - k) / kBands;
    prof.push_back({rc * std::sin(t), c + rc * std::cos(t)});
  }
  prof.push_back({0, c + rc});
  TriangleMesh m = revolve(prof, 48);
  underside_vertex.assign(m.vertices.size(), 0);
  for (size_t v = 0; v < m.vertices.size(); ++v)
    underside_vertex[v] = std::abs(m.vertices[v].z - h) < 1e-9 ? 1 : 0;
  return m;
}

double grid_min(const OrientObjective& obj, double step_deg) {
  double best = obj(0, 0);
  for (double b = 0; b <= 180 + 1e-9; b += step_deg)
    for (double a = -180; a <= 180 + 1e-9; a += step_deg) best = std::min(best, obj(deg_to_rad(a), deg_to_rad(b)));
  return best;
}

TriangleMesh placed(const test::ModelCase& c) {
  TriangleMesh m = load_mesh(c.path());
  validate_and_repair(m, c.file);
  PlacementOptions o;
  o.scale = c.scale;
  o.up = c.up;
  o.max_z_mm = 1e6;
  o.bed_x_mm = o.bed_y_mm = 1e6;
  place_on_bed(m, o);
  return m;
}

}  // namespace

TEST(OrientObjective, MatchesTheExplicitReference) {
  TriangleMesh tilted = test::make_box(10, 20, 5);
  orient_rotate_mesh(tilted, 0.3, 0.7);
  const TriangleMesh lowpoly = placed({"bunny_lowpoly.stl", 0.6, UpAxis::Z});
  for (const TriangleMesh* m : std::vector<const TriangleMesh*>{&tilted, &lowpoly}) {
    const auto q = random_quality(m->vertices.size(), 7);
    for (double omega : {0.0, 0.5, 1.0})
      for (double p : {1.0, 2.5}) {
        const OrientObjective obj(*m, q, omega, p, 45);
        for (double b = 0; b <= 180; b += 15)
          for (double a = -180; a <= 180; a += 20) {
            const double ar = deg_to_rad(a), br = deg_to_rad(b);
            EXPECT_NEAR(obj(ar, br), reference_cost(*m, q, ar, br, omega, p, 45), 1e-9)
                << "alpha " << a << " beta " << b << " omega " << omega;
          }
      }
  }
}

TEST(OrientObjective, UpDirectionAndAnglesAgree) {
  for (double a : {-3.0, -1.0, 0.2, 2.9})
    for (double b : {0.1, 1.0, 2.0, 3.1}) {
      const Vec3d d = orient_up_direction(a, b);
      EXPECT_NEAR(orient_rotate(a, b, d).z, 1.0, 1e-12);  // d ends up pointing +Z
      double a2, b2;
      orient_angles_from_up(d, a2, b2);
      EXPECT_NEAR(a2, a, 1e-9);
      EXPECT_NEAR(b2, b, 1e-9);
    }
}

TEST(Orient, BoxAnyFaceDownCostsNothing) {
  TriangleMesh box = test::make_box(10, 20, 30);
  orient_rotate_mesh(box, 0.4, 1.1);  // start from an awkward orientation
  for (OrientMethod m : {OrientMethod::Anneal, OrientMethod::Global, OrientMethod::Both}) {
    OrientOptions o;
    o.objective = OrientObjectiveKind::Paper;  // eq. 1-2 alone
    o.method = m;
    o.omega = 0;
    const OrientResult r = optimize_orientation(box, {}, o);
    EXPECT_GT(r.cost_initial, 0.0);
    EXPECT_EQ(r.cost, 0.0) << r.method;
    // The up direction is one of the box's (rotated) axes.
    const Vec3d d = orient_up_direction(r.alpha, r.beta);
    double best = 0;
    for (Vec3d axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}})
      best = std::max(best, std::abs(dot(d, normalized(orient_rotate(0.4, 1.1, axis)))));
    EXPECT_NEAR(best, 1.0, 1e-9);
  }
}

TEST(Orient, TShapeLiesOnItsSide) {
  // Upright the bar's underside hangs (400 mm^2), upside down the post's top
  // (100 mm^2); lying on its 10 mm side nothing hangs.
  const TriangleMesh t = test::make_t_shape();
  OrientOptions o;
  o.objective = OrientObjectiveKind::Paper;  // eq. 1-2 alone
  o.omega = 0;
  const OrientResult r = optimize_orientation(t, {}, o);
  EXPECT_GT(r.cost_initial, 0.0);
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_NEAR(std::abs(orient_up_direction(r.alpha, r.beta).y), 1.0, 1e-9);
}

TEST(Orient, MushroomTurnsOverAsOmegaGoesToOne) {
  // Paper Fig. 6: omega = 0 minimises support area (here: upright, only the
  // cap's underside hangs); omega = 1 keeps supports off the painted underside.
  std::vector<char> under;
  const TriangleMesh m = make_mushroom(under);
  std::vector<float> q(m.vertices.size(), 0.0f);
  for (size_t v = 0; v < q.size(); ++v) q[v] = under[v] ? 1.0f : 0.0f;
  auto painted_supported = [&](const OrientResult& r) {
    TriangleMesh rot = m;
    orient_rotate_mesh(rot, r.alpha, r.beta);
    const auto need = faces_needing_support(rot, 45);
    double a = 0, total = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const auto& t = m.faces[f];
      if (!(under[t[0]] && under[t[1]] && under[t[2]])) continue;
      total += m.face_area(f);
      if (need[f]) a += m.face_area(f);
    }
    return a / total;
  };
  OrientOptions o;
  o.objective = OrientObjectiveKind::Paper;  // eq. 1-2 alone
  o.method = OrientMethod::Both;
  o.omega = 0;
  const OrientResult r0 = optimize_orientation(m, q, o);
  o.omega = 1;
  const OrientResult r1 = optimize_orientation(m, q, o);
  EXPECT_DOUBLE_EQ(painted_supported(r0), 1.0);
  EXPECT_DOUBLE_EQ(painted_supported(r1), 0.0);
  EXPECT_GT(orient_up_direction(r0.alpha, r0.beta).z, std::cos(deg_to_rad(45)));  // roughly upright
  EXPECT_LT(orient_up_direction(r1.alpha, r1.beta).z, 0.0);                      // turned over
  EXPECT_LT(r1.cost, 0.01);
}

TEST(Orient, ReproducibleAndNeverWorseThanTheStart) {
  const TriangleMesh m = placed({"bunny_lowpoly.stl", 0.6, UpAxis::Z});
  const auto q = random_quality(m.vertices.size(), 3);
  OrientOptions o;
  o.objective = OrientObjectiveKind::Paper;  // eq. 1-2 alone
  o.omega = 0.5;
  o.iterations = 1500;
  const OrientResult a = optimize_orientation(m, q, o), b = optimize_orientation(m, q, o);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_LE(a.cost, a.cost_initial);
}

TEST(Orient, PlacedMeshSupportAreaIsTheCostAtOmegaZero) {
  TriangleMesh m = placed({"u_overhang.obj", 1, UpAxis::Z});
  double total = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) total += m.face_area(f);
  Settings s;
  s.orient.objective = OrientGoal::Paper;
  s.orient.omega = 0;
  const OrientResult r = orient_placed_mesh(m, {}, s);
  EXPECT_NEAR(overhang_area_mm2(m, 45) / total, r.cost, 1e-9);
  EXPECT_NEAR(m.bbox().min.z, 0.0, 1e-9);  // dropped back onto the bed
}

class OrientVsGrid : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(OrientVsGrid, NeverWorseThanATwoDegreeGrid) {
  const TriangleMesh m = placed(GetParam());
  const auto sal = mesh_saliency(m);
  for (double omega : {0.0, 1.0}) {
    OrientOptions o;  // defaults: the paper's annealing
    o.objective = OrientObjectiveKind::Paper;  // eq. 1-2 alone
    o.omega = omega;
    const OrientResult r = optimize_orientation(m, sal, o);
    const OrientObjective obj(m, sal, omega, o.p, o.overhang_angle_deg);
    EXPECT_EQ(r.cost, obj(r.alpha, r.beta));
    EXPECT_LE(r.cost, grid_min(obj, 2.0) + 1e-12) << "omega " << omega;
  }
}

INSTANTIATE_TEST_SUITE_P(SmallModels, OrientVsGrid, ::testing::ValuesIn(test::small_model_suite()),
                         test::model_case_name);
