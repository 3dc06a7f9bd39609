// Minimising eq. 2 (paper Sec. 3.3) over alpha in [-pi, pi], beta in [0, pi].
//  - anneal: simulated annealing (Kirkpatrick 1983) as in the paper, moving on
//    the sphere of up directions with a shrinking step and a cooling temperature.
//  - global: deterministic; a Fibonacci sphere of up directions, then compass
//    (pattern) search from the best few.
// Both also try the directions that put the largest flat faces down: the
// on-bed rule makes a face cost nothing only when it lies exactly flat, a
// measure-zero set that no random or grid search hits.
#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "curvy/core/error.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/orient/orient.hpp"

namespace curvy {

namespace {

struct Angles {
  double alpha = 0, beta = 0;
};

/// Counts evaluations; every cost the optimiser compares comes from angles,
/// so the reported cost is exactly the objective at the reported angles.
struct Counted {
  const OrientObjective& obj;
  size_t evals = 0;
  double operator()(const Angles& a) {
    ++evals;
    return obj(a.alpha, a.beta);
  }
};

Angles angles_of(const Vec3d& up) {
  Angles a;
  orient_angles_from_up(up, a.alpha, a.beta);
  return a;
}

/// Unit vectors orthogonal to d (and each other).
void tangent_frame(const Vec3d& d, Vec3d& e1, Vec3d& e2) {
  const Vec3d h = std::abs(d.z) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0};
  e1 = normalized(cross(h, d));
  e2 = cross(d, e1);
}

/// d moved by `angle` radians along the tangent direction t.
Vec3d move(const Vec3d& d, const Vec3d& t, double angle) { return normalized(d * std::cos(angle) + t * std::sin(angle)); }

/// Faces with a non-zero normal, grouped by their normal rounded to ~0.1
/// degree: (bin key, face) sorted by key then face. The key packs the rounded
/// components so that its order is the lexicographic order of (x, y, z).
std::vector<std::pair<uint64_t, uint32_t>> normal_bins(const OrientObjective& obj) {
  constexpr double kNormalBins = 500;
  auto q = [](double c) { return uint64_t(std::lround(c * kNormalBins) + long(kNormalBins)); };
  std::vector<std::pair<uint64_t, uint32_t>> out;
  out.reserve(obj.faces());
  for (size_t f = 0; f < obj.faces(); ++f) {
    const Vec3d n = obj.unit_normal(f);
    if (norm(n) == 0) continue;
    out.emplace_back((q(n.x) << 22) | (q(n.y) << 11) | q(n.z), uint32_t(f));
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Calls fn(begin, end) for each run of equal keys.
template <class Fn>
void for_each_bin(const std::vector<std::pair<uint64_t, uint32_t>>& bins, Fn&& fn) {
  for (size_t b = 0; b < bins.size();) {
    size_t e = b;
    while (e < bins.size() && bins[e].first == bins[b].first) ++e;
    fn(b, e);
    b = e;
  }
}

/// Up directions that put the largest flat faces (normal clusters by area) down.
std::vector<Vec3d> resting_directions(const OrientObjective& obj,
                                      const std::vector<std::pair<uint64_t, uint32_t>>& bins, int count) {
  // Normals agreeing to ~0.1 degree form one cluster; the cluster's largest
  // face gives the exact direction (so that face's vertices are level).
  std::vector<std::pair<double, size_t>> order;  // area sum, largest face
  for_each_bin(bins, [&](size_t b, size_t e) {
    std::pair<double, size_t> c{0.0, bins[b].second};
    for (size_t i = b; i < e; ++i) {
      const size_t f = bins[i].second;
      if (obj.area(f) > obj.area(c.second)) c.second = f;
      c.first += obj.area(f);
    }
    order.push_back(c);
  });
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<Vec3d> out;
  for (size_t i = 0; i < order.size() && int(i) < count; ++i) out.push_back(obj.unit_normal(order[i].second) * -1.0);
  return out;
}

/// Up directions where two heavy face clusters sit just inside the overhang
/// threshold (-n . d = sin phi_t - tiny): the objective is piecewise constant
/// and its lowest cells are often slivers between such threshold circles
/// (chamfers at exactly phi_t in CAD parts), which sampling misses.
std::vector<Vec3d> threshold_corners(const OrientObjective& obj,
                                     const std::vector<std::pair<uint64_t, uint32_t>>& bins, double phi_t_deg,
                                     int clusters) {
  constexpr double kInside = 1e-9;
  std::vector<std::pair<double, Vec3d>> order;  // weight sum, area-weighted normal
  for_each_bin(bins, [&](size_t b, size_t e) {
    std::pair<double, Vec3d> c{0.0, Vec3d{}};
    for (size_t i = b; i < e; ++i) {
      const size_t f = bins[i].second;
      if (obj.weights()[f] <= 0) continue;
      c.first += obj.weights()[f];
      c.second += obj.unit_normal(f) * obj.area(f);
    }
    if (c.first > 0) order.emplace_back(c.first, normalized(c.second));
  });
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (int(order.size()) > clusters) order.resize(size_t(clusters));
  const double c = std::sin(deg_to_rad(phi_t_deg)) - kInside;
  std::vector<Vec3d> out;
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size(); ++j) {
      // d . a = c and d . b = c with a = -n_i, b = -n_j, |d| = 1.
      const Vec3d a = order[i].second * -1.0, b = order[j].second * -1.0, axb = cross(a, b);
      const double g = dot(a, b), s2 = dot(axb, axb);
      if (s2 < 1e-12) continue;
      const double x = (c - g * c) / (1 - g * g), y = x;
      const Vec3d base = a * x + b * y;
      const double z2 = (1 - dot(base, base)) / s2;
      if (z2 < 0) continue;
      const double z = std::sqrt(z2);
      out.push_back(normalized(base + axb * z));
      out.push_back(normalized(base - axb * z));
    }
  return out;
}

struct Best {
  Angles at;
  double cost = 0;
  void offer(const Angles& a, double c) {
    if (c < cost) at = a, cost = c;
  }
};

/// Compass search on the sphere around `start`: poll 8 tangent directions,
/// move to the best improvement, halve the step when none improves.
void pattern_search(Counted& f, Best& best, Angles start, double start_cost) {
  constexpr double kStartStep = deg_to_rad(4.0), kMinStep = deg_to_rad(0.02);
  Angles cur = start;
  double cost = start_cost;
  for (double step = kStartStep; step >= kMinStep;) {
    const Vec3d d = orient_up_direction(cur.alpha, cur.beta);
    Vec3d e1, e2;
    tangent_frame(d, e1, e2);
    Angles next = cur;
    double next_cost = cost;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * kPi / 4;
      const Angles a = angles_of(move(d, e1 * std::cos(phi) + e2 * std::sin(phi), step));
      const double c = f(a);
      if (c < next_cost) next = a, next_cost = c;
    }
    if (next_cost < cost) cur = next, cost = next_cost;
    else step /= 2;
  }
  best.offer(cur, cost);
}

/// Uniform in [0, 1) from 53 random bits (the same on every platform).
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

void anneal(Counted& f, Best& best, const OrientOptions& opt, const Progress& progress) {
  // Costs are fractions of the total area (eq. 1's A_j), so the temperatures are too.
  constexpr double kT0 = 0.02, kT1 = 1e-5;
  constexpr double kStep0 = deg_to_rad(60.0), kStep1 = deg_to_rad(0.25);
  std::mt19937_64 rng(opt.seed);
  Angles cur = best.at;
  double cost = best.cost;
  const int n = std::max(1, opt.iterations);
  for (int i = 0; i < n; ++i) {
    if ((i & 255) == 0) progress("orient", double(i) / n);
    const double frac = n > 1 ? double(i) / (n - 1) : 1.0;
    const double temp = kT0 * std::pow(kT1 / kT0, frac), step = kStep0 * std::pow(kStep1 / kStep0, frac);
    const Vec3d d = orient_up_direction(cur.alpha, cur.beta);
    Vec3d e1, e2;
    tangent_frame(d, e1, e2);
    const double phi = 2 * kPi * uniform01(rng);
    // Step length: exponential-ish around `step`, so long jumps still happen.
    const double len = -step * std::log(1.0 - uniform01(rng) * 0.999);
    const Angles a = angles_of(move(d, e1 * std::cos(phi) + e2 * std::sin(phi), std::min(len, kPi)));
    const double c = f(a);
    best.offer(a, c);
    if (c <= cost || uniform01(rng) < std::exp(-(c - cost) / temp)) cur = a, cost = c;
    // Restart from the best point at each quarter, so cooling ends near it.
    if (n >= 4 && (i + 1) % (n / 4) == 0) cur = best.at, cost = best.cost;
  }
  // Polish: annealing ends with small random steps; a compass search settles
  // the last fraction of a degree systematically.
  pattern_search(f, best, best.at, best.cost);
}

void global_search(Counted& f, Best& best, const OrientOptions& opt, const Progress& progress) {
  const int m = std::max(1, opt.sphere_directions);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<std::pair<double, Angles>> cands;
  for (int i = 0; i < m; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / m, r = std::sqrt(std::max(0.0, 1 - z * z)), t = golden * i;
    const Angles a = angles_of({r * std::cos(t), r * std::sin(t), z});
    cands.emplace_back(f(a), a);
    if ((i & 255) == 0) progress("orient", 0.5 * i / m);
  }
  cands.emplace_back(best.cost, best.at);  // initial orientation and resting faces
  std::stable_sort(cands.begin(), cands.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Refine the best few that are at least 3 degrees apart.
  const double kMinSep = std::cos(deg_to_rad(3.0));
  std::vector<Vec3d> started;
  for (const auto& [c, a] : cands) {
    if (int(started.size()) >= opt.refine_starts) break;
    const Vec3d d = orient_up_direction(a.alpha, a.beta);
    bool near = false;
    for (const Vec3d& s : started) near = near || dot(s, d) > kMinSep;
    if (near) continue;
    started.push_back(d);
    best.offer(a, c);
    pattern_search(f, best, a, c);
    progress("orient", 0.5 + 0.5 * double(started.size()) / opt.refine_starts);
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

namespace {


/// The print objective: the best stable pose (orientation_candidates).
OrientResult optimize_print_objective(const TriangleMesh& mesh, const std::vector<float>& quality,
                                      const OrientOptions& opt, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  OrientResult r;
  r.print_objective = true;
  r.method = "stable poses";
  r.candidates = orientation_candidates(mesh, quality, opt, progress);
  r.evaluations = r.candidates.size();
  // The placed pose, taken as resting on the stable facet it is within snap_deg of.
  r.cost_initial = -1;
  double nearest = std::cos(deg_to_rad(opt.snap_deg));
  for (const OrientCandidate& c : r.candidates)
    if (c.pose.up.z >= nearest) nearest = c.pose.up.z, r.cost_initial = c.score;
  if (!r.candidates.empty()) {
    r.chosen = r.candidates.front();
    r.alpha = r.chosen.alpha, r.beta = r.chosen.beta, r.cost = r.chosen.score;
    r.stable = r.chosen.within_limits;
    if (!r.stable) r.note = orient_unstable_note(r.chosen);
  } else {
    r.note = "the mesh spans no volume: no resting pose; left as placed";
  }
  r.seconds = seconds_since(t0);
  return r;
}

}  // namespace

std::string orient_unstable_note(const OrientCandidate& c) {
  return "no pose is stable within the limits (the best " + c.refused +
         "); took the best pose: it needs a brim or supports to stay put";
}

OrientResult optimize_orientation(const TriangleMesh& mesh, const std::vector<float>& quality,
                                  const OrientOptions& opt, const Progress& progress) {
  if (opt.objective == OrientObjectiveKind::Print) return optimize_print_objective(mesh, quality, opt, progress);
  const auto t0 = std::chrono::steady_clock::now();
  const OrientObjective obj(mesh, quality, opt.omega, opt.p, opt.overhang_angle_deg);
  Counted f{obj};
  OrientResult r;
  r.cost_initial = f(Angles{});
  // Shared start: the placed orientation and the resting-face directions.
  Best start{Angles{}, r.cost_initial};
  const auto bins = normal_bins(obj);
  for (const Vec3d& d : resting_directions(obj, bins, opt.resting_faces)) {
    const Angles a = angles_of(d);
    start.offer(a, f(a));
  }
  for (const Vec3d& d : threshold_corners(obj, bins, opt.overhang_angle_deg, opt.threshold_clusters)) {
    const Angles a = angles_of(d);
    start.offer(a, f(a));
  }
  Best best = start;
  if (opt.method != OrientMethod::Global) {
    const auto t = std::chrono::steady_clock::now();
    Best b = start;
    anneal(f, b, opt, progress);
    r.anneal_cost = b.cost, r.anneal_seconds = seconds_since(t);
    best = b;
    r.method = "anneal";
  }
  if (opt.method != OrientMethod::Anneal) {
    const auto t = std::chrono::steady_clock::now();
    Best b = start;
    global_search(f, b, opt, progress);
    r.global_cost = b.cost, r.global_seconds = seconds_since(t);
    if (opt.method == OrientMethod::Global) best = b, r.method = "global";
    else if (b.cost < best.cost) best = b, r.method = "both:global";
    else r.method = "both:anneal";
  }
  r.alpha = best.at.alpha, r.beta = best.at.beta, r.cost = best.cost;
  r.evaluations = f.evals;
  r.seconds = seconds_since(t0);
  progress("orient", 1);
  return r;
}

std::string orient_message(const OrientResult& r) {
  if (r.print_objective) {
    const OrientCandidate& c = r.chosen;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "orient: %s pose alpha=%.2f beta=%.2f deg (score %.4f; support %.0f mm^3, bed contact %.1f mm^2, "
                  "centre of mass %.0f%% inside, height %.1f mm; best of %zu candidate poses, %.2f s)",
                  r.stable ? "stable" : "best", rad_to_deg(r.alpha), rad_to_deg(r.beta), r.cost,
                  c.terms.support_volume_mm3, c.terms.bed_contact_mm2, 100 * c.pose.margin_fraction,
                  c.terms.height_mm, r.candidates.size(), r.seconds);
    return r.note.empty() ? std::string(buf) : std::string(buf) + "; " + r.note;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "orient: rotated alpha=%.2f beta=%.2f deg (cost %.5f -> %.5f, %s, %zu evaluations, %.2f s)",
                rad_to_deg(r.alpha), rad_to_deg(r.beta), r.cost_initial, r.cost, r.method.c_str(), r.evaluations,
                r.seconds);
  return r.note.empty() ? std::string(buf) : std::string(buf) + "; " + r.note;
}

}  // namespace curvy
