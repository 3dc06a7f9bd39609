// Mesh saliency after Lee, Varshney and Jacobs (2005), the starting quality of
// the paper's Sec. 3.2. Steps: signed mean curvature (Meyer et al. 2003);
// Gaussian-weighted averages G(C, v, sigma) over neighbours within 2 sigma;
// centre-surround levels |G(sigma) - G(2 sigma)|; non-linear suppression of
// each level by (M - mbar)^2; sum; normalise to [0, 1].
//
// Speed: every vertex gathers its neighbours once, from a uniform grid whose
// cells are a quarter of the widest window (rows cut to the window's ball),
// bucketed by the narrowest window holding them; each of the eight distinct sigmas then sums over a contiguous prefix
// with register accumulators. The Gaussian comes from a table. The work per
// vertex is the number of vertices within 2 * 12 epsilon, so meshes with
// dense regions (umbrella.stl's finely tessellated pole and ribs: ~5000 scanned
// per vertex against ~1400 on the bunny) cost more per vertex.
//
// Dense meshes (SaliencyMethod::Proxy, chosen by Auto when it is cheaper): each
// sigma gets its own proxy, the vertices merged into cubic cells of
// proxy_cell_sigmas * sigma, each cluster standing at its centroid with its
// mean curvature and its vertex count as weight. A window of 2 sigma then
// holds about pi * 8^2 = 200 clusters at every level and every density, so the
// work per vertex is bounded; every vertex still gets its own Gaussian sums
// (evaluated at its own position), so nothing has to be interpolated back.
#include "curvy/saliency/saliency.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "curvy/core/error.hpp"

#include "curvy/geometry/point_grid.hpp"
#include "curvy/mesh/topology.hpp"

namespace curvy {

namespace {

/// Cotangent of the angle at a between (b - a) and (c - a); 0 for degenerate corners.
double cot_at(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d u = b - a, v = c - a;
  const double s = norm(cross(u, v));
  return s > 0 ? dot(u, v) / s : 0.0;
}

/// exp(-t) on [0, t_max] with linear interpolation (error ~1e-5, far below
/// what the saliency's normalisation can see).
class GaussTable {
 public:
  explicit GaussTable(double t_max) : scale_(double(kN) / t_max) {
    for (int i = 0; i <= kN + 1; ++i) v_[size_t(i)] = float(std::exp(-double(i) / scale_));
  }
  float operator()(float t) const {
    const float x = t * float(scale_);
    const int i = std::min(int(x), kN);
    const float f = x - float(i);
    return v_[size_t(i)] + f * (v_[size_t(i) + 1] - v_[size_t(i)]);
  }

 private:
  static constexpr int kN = 1024;
  double scale_;
  std::array<float, kN + 2> v_{};
};

/// The neighbours of one vertex within the widest window, bucketed by the
/// narrowest window that still holds them (a counting sort): the neighbours of
/// window q are then the contiguous prefix [0, start[q + 1]).
struct NeighbourBuffer {
  explicit NeighbourBuffer(size_t levels) : start(levels + 1), count(levels + 1) {}
  std::vector<uint32_t> start, count;
  std::vector<float> d2, value;          // bucketed
  std::vector<float> raw_d2, raw_value;  // in scan order
  std::vector<uint8_t> raw_level;
};

/// Fills `buf` with the vertices within sqrt(cut2.back()) of p (cut2 ascending).
void gather_neighbours(const geo::PointGrid& g, const Vec3d& pv, int reach, const std::vector<float>& cut2,
                       NeighbourBuffer& buf) {
  const size_t ns = cut2.size();
  const float px = float(pv.x - g.origin.x), py = float(pv.y - g.origin.y), pz = float(pv.z - g.origin.z);
  const int ci = g.cell_of(pv.x, g.origin.x, g.nx), cj = g.cell_of(pv.y, g.origin.y, g.ny),
            ck = g.cell_of(pv.z, g.origin.z, g.nz);
  const float widest = cut2.back(), cell = float(g.cell);
  // Distance from t to the cell interval [c * cell, (c + 1) * cell] (0 inside).
  auto gap = [cell](float t, int c) { return std::max({0.0f, float(c) * cell - t, t - float(c + 1) * cell}); };
  size_t m = 0;
  for (int k = std::max(0, ck - reach); k <= std::min(g.nz - 1, ck + reach); ++k)
    for (int j = std::max(0, cj - reach); j <= std::min(g.ny - 1, cj + reach); ++j) {
      // Rows of cells that the widest window cannot reach are skipped, and
      // each row is cut to the window's extent along x.
      const float gy = gap(py, j), gz = gap(pz, k), rest = widest - gy * gy - gz * gz;
      if (rest < 0) continue;
      const float half = std::sqrt(rest);
      const int i0 = std::max({0, ci - reach, int(std::floor((px - half) / cell))});
      const int i1 = std::min({g.nx - 1, ci + reach, int(std::floor((px + half) / cell))});
      if (i0 > i1) continue;
      // One row of cells is one contiguous slot range.
      const uint32_t b = g.start[g.index(i0, j, k)], e = g.start[g.index(i1, j, k) + 1];
      if (buf.raw_d2.size() < m + (e - b)) buf.raw_d2.resize(2 * (m + (e - b))), buf.raw_value.resize(buf.raw_d2.size());
      float* rd = buf.raw_d2.data();
      float* rv = buf.raw_value.data();
      for (uint32_t s = b; s < e; ++s) {
        const float dx = g.x[s] - px, dy = g.y[s] - py, dz = g.z[s] - pz;
        const float d2 = dx * dx + dy * dy + dz * dz;
        rd[m] = d2, rv[m] = g.value[s];  // branch-free compaction: kept when inside
        m += d2 <= widest ? 1 : 0;
      }
    }
  // Counting sort by the narrowest window that holds each neighbour.
  buf.raw_level.resize(m);
  std::fill(buf.count.begin(), buf.count.end(), 0u);
  for (size_t i = 0; i < m; ++i) {
    uint32_t q = 0;  // windows that do not hold it; a count, not a loop exit: no branch to mispredict
    for (size_t l = 0; l + 1 < ns; ++l) q += buf.raw_d2[i] > cut2[l] ? 1u : 0u;
    buf.raw_level[i] = uint8_t(q);
    ++buf.count[q];
  }
  buf.start[0] = 0;
  for (size_t q = 0; q < ns; ++q) buf.start[q + 1] = buf.start[q] + buf.count[q];
  buf.d2.resize(m), buf.value.resize(m);
  std::copy(buf.start.begin(), buf.start.end() - 1, buf.count.begin());  // fill cursors
  for (size_t i = 0; i < m; ++i) {
    const uint32_t at = buf.count[buf.raw_level[i]]++;
    buf.d2[at] = buf.raw_d2[i], buf.value[at] = buf.raw_value[i];
  }
}

/// Lee et al.'s non-linear suppression: normalise the level to [0, 1], then
/// weight by (M - mbar)^2 with M = 1 its maximum and mbar the mean of the other
/// local maxima, so a level with one strong peak counts more than one with many.
/// A level whose maximum is at most `floor` is round-off, not contrast: all 0.
void suppress_level(std::vector<double>& s, const MeshTopology& topo, double floor) {
  const auto top = std::max_element(s.begin(), s.end());
  if (top == s.end() || *top <= floor) {
    std::fill(s.begin(), s.end(), 0.0);
    return;
  }
  const double m = *top;
  for (double& x : s) x /= m;
  const size_t global = size_t(top - s.begin());
  double sum = 0;
  size_t count = 0;
  for (size_t v = 0; v < s.size(); ++v) {
    if (v == global || s[v] <= 0 || topo.vertex_corners(uint32_t(v)).empty()) continue;
    bool is_max = true;  // not below any 1-ring neighbour
    topo.for_each_ring_vertex(uint32_t(v), [&](uint32_t u) { is_max = is_max && s[v] >= s[u]; });
    if (is_max) sum += s[v], ++count;
  }
  const double mbar = count ? sum / double(count) : 0.0;
  const double w = (1.0 - mbar) * (1.0 - mbar);
  for (double& x : s) x *= w;
}

/// The proxy of one level: vertices merged per cubic cell of edge h (origin
/// `o`), each cluster at its centroid with its mean value and its vertex count.
geo::PointGrid cluster_grid(const std::vector<Vec3d>& pts, const std::vector<double>& val, const Vec3d& o, double h,
                            double grid_cell) {
  const size_t n = pts.size();
  std::vector<std::pair<uint64_t, uint32_t>> key(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      // 21 bits per axis: the cells are >= 1/4000 of the diagonal, far fewer than 2^21.
      auto c = [&](double p, double q) { return uint64_t(std::clamp((p - q) / h, 0.0, double((1 << 21) - 1))); };
      key[v] = {(c(pts[v].z, o.z) << 42) | (c(pts[v].y, o.y) << 21) | c(pts[v].x, o.x), uint32_t(v)};
    }
  });
  tbb::parallel_sort(key.begin(), key.end());
  std::vector<Vec3d> centroid;
  std::vector<double> mean, count;
  for (size_t a = 0; a < n;) {
    size_t b = a;
    Vec3d sum_p{};
    double sum_v = 0;
    for (; b < n && key[b].first == key[a].first; ++b) sum_p += pts[key[b].second], sum_v += val[key[b].second];
    const double m = double(b - a);
    centroid.push_back(sum_p * (1.0 / m));
    mean.push_back(sum_v / m);
    count.push_back(m);
    a = b;
  }
  return geo::build_point_grid(centroid, mean, count, grid_cell);
}

/// Sums of weight * gauss and weight * gauss * value over the grid's points
/// within sqrt(cut2) of p (rows cut to the ball, as in gather_neighbours). The
/// Gaussian exp(-t), t <= window^2 / 2, is (1 - t / 256)^256 (eight squarings;
/// 0.8% low at t = 2, smooth): unlike the table's lookups, it vectorises.
std::pair<double, double> gauss_sums(const geo::PointGrid& g, const Vec3d& pv, int reach, float cut2, float inv2s2) {
  const float px = float(pv.x - g.origin.x), py = float(pv.y - g.origin.y), pz = float(pv.z - g.origin.z);
  const int ci = g.cell_of(pv.x, g.origin.x, g.nx), cj = g.cell_of(pv.y, g.origin.y, g.ny),
            ck = g.cell_of(pv.z, g.origin.z, g.nz);
  const float cell = float(g.cell), k256 = inv2s2 / 256.0f;
  auto gap = [cell](float t, int c) { return std::max({0.0f, float(c) * cell - t, t - float(c + 1) * cell}); };
  double sw = 0, swc = 0;
  const float *xs = g.x.data(), *ys = g.y.data(), *zs = g.z.data(), *vs = g.value.data(), *ws = g.weight.data();
  for (int k = std::max(0, ck - reach); k <= std::min(g.nz - 1, ck + reach); ++k)
    for (int j = std::max(0, cj - reach); j <= std::min(g.ny - 1, cj + reach); ++j) {
      const float gy = gap(py, j), gz = gap(pz, k), rest = cut2 - gy * gy - gz * gz;
      if (rest < 0) continue;
      const float half = std::sqrt(rest);
      const int i0 = std::max({0, ci - reach, int(std::floor((px - half) / cell))});
      const int i1 = std::min({g.nx - 1, ci + reach, int(std::floor((px + half) / cell))});
      if (i0 > i1) continue;
      float rw = 0, rwc = 0;  // one row: few terms, float sums are exact enough
      const uint32_t b = g.start[g.index(i0, j, k)], e = g.start[g.index(i1, j, k) + 1];
#pragma omp simd reduction(+ : rw, rwc)
      for (uint32_t s = b; s < e; ++s) {
        const float dx = xs[s] - px, dy = ys[s] - py, dz = zs[s] - pz;
        const float d2 = dx * dx + dy * dy + dz * dz;
        float x = 1.0f - d2 * k256;
        x *= x, x *= x, x *= x, x *= x, x *= x, x *= x, x *= x, x *= x;
        const float w = d2 <= cut2 ? x * ws[s] : 0.0f;
        rw += w;
        rwc += w * vs[s];
      }
      sw += double(rw), swc += double(rwc);
    }
  return {sw, swc};
}

}  // namespace

std::vector<double> mean_curvature(const TriangleMesh& mesh) {
  // Meyer et al. 2003: K(v) = 1/(2 A_mixed) sum_j (cot a_ij + cot b_ij)(v - v_j) = 2 H n.
  const size_t n = mesh.vertices.size();
  std::vector<Vec3d> lap(n), normal(n);
  std::vector<double> area(n, 0.0);
  for (const Face& f : mesh.faces) {
    const Vec3d p[3] = {mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]};
    const Vec3d fn = cross(p[1] - p[0], p[2] - p[0]);
    const double a = 0.5 * norm(fn);
    if (!(a > 0)) continue;
    double cot[3];
    for (int c = 0; c < 3; ++c) cot[c] = cot_at(p[c], p[(c + 1) % 3], p[(c + 2) % 3]);
    int obtuse = -1;
    for (int c = 0; c < 3; ++c)
      if (dot(p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]) < 0) obtuse = c;
    for (int c = 0; c < 3; ++c) {
      const int i = (c + 1) % 3, j = (c + 2) % 3;  // the edge opposite corner c
      const Vec3d e = p[i] - p[j];
      lap[f[size_t(i)]] += e * cot[c];
      lap[f[size_t(j)]] += e * -cot[c];
      normal[f[size_t(c)]] += fn;
      // Mixed area: Voronoi for non-obtuse triangles, else area/2 or area/4.
      double ac;
      if (obtuse < 0) {
        const Vec3d ei = p[c] - p[i], ej = p[c] - p[j];
        ac = (dot(ej, ej) * cot[i] + dot(ei, ei) * cot[j]) / 8.0;
      } else {
        ac = obtuse == c ? a / 2 : a / 4;
      }
      area[f[size_t(c)]] += ac;
    }
  }
  std::vector<double> h(n, 0.0);
  for (size_t v = 0; v < n; ++v)
    if (area[v] > 0) h[v] = dot(lap[v], normalized(normal[v])) / (4.0 * area[v]);
  return h;
}

double saliency_exact_neighbours(const TriangleMesh& mesh, const SaliencyOptions& opt) {
  if (mesh.vertices.empty() || opt.scales.empty()) return 0;
  const double eps = opt.epsilon_rel * mesh.bbox().diagonal();
  const double widest = 2 * *std::max_element(opt.scales.begin(), opt.scales.end());
  const double radius = opt.window_sigmas * widest * eps;
  double area = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) area += mesh.face_area(f);
  // The widest window's disc on the surface holds its share of the vertices.
  return area > 0 ? double(mesh.vertices.size()) * std::min(1.0, kPi * radius * radius / area) : 0.0;
}

bool saliency_uses_proxy(const TriangleMesh& mesh, const SaliencyOptions& opt) {
  if (opt.method != SaliencyMethod::Auto) return opt.method == SaliencyMethod::Proxy;
  return saliency_exact_neighbours(mesh, opt) > opt.auto_proxy_neighbours;
}

std::vector<float> mesh_saliency(const TriangleMesh& mesh, const SaliencyOptions& opt, const Progress& progress) {
  const size_t n = mesh.vertices.size();
  if (n == 0 || opt.scales.empty()) return std::vector<float>(n, 0.0f);
  progress("saliency", 0);
  const std::vector<double> curv = mean_curvature(mesh);
  const double eps = opt.epsilon_rel * mesh.bbox().diagonal();
  if (!(eps > 0)) return std::vector<float>(n, 0.0f);
  // The distinct sigmas (centre and surround), ascending, in units of epsilon.
  std::vector<double> sig;
  for (double k : opt.scales) sig.push_back(k), sig.push_back(2 * k);
  std::sort(sig.begin(), sig.end());
  sig.erase(std::unique(sig.begin(), sig.end()), sig.end());
  const size_t ns = sig.size();
  std::vector<float> cut2(ns), inv2s2(ns);
  for (size_t k = 0; k < ns; ++k) {
    const double s = sig[k] * eps;
    cut2[k] = float(opt.window_sigmas * opt.window_sigmas * s * s);
    inv2s2[k] = float(1.0 / (2 * s * s));
  }
  const double radius = opt.window_sigmas * sig.back() * eps;
  const GaussTable gauss(opt.window_sigmas * opt.window_sigmas / 2);
  // smoothed[k * n + v] = G(C, v, sigma_k)
  std::vector<double> smoothed(ns * n);
  const bool proxy = saliency_uses_proxy(mesh, opt);
  if (proxy) {
    if (!(opt.proxy_cell_sigmas > 0))
      throw Error(ErrorKind::BadSettings, "saliency: the proxy cell (proxy_cell_sigmas) must be > 0");
    const BBox3d box = mesh.bbox();
    std::vector<geo::PointGrid> grid;
    std::vector<int> reach_q;
    for (size_t q = 0; q < ns; ++q) {
      const double s = sig[q] * eps, r = opt.window_sigmas * s;
      // Search cells of one window: 27 cells of ~60 clusters each scan faster
      // (long vectorised rows) than finer cells cut to the ball.
      grid.push_back(cluster_grid(mesh.vertices, curv, box.min, opt.proxy_cell_sigmas * s, r));
      reach_q.push_back(int(std::ceil(r / grid.back().cell)));
    }
    progress("saliency", 0.1);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
      progress.check();
      for (size_t v = r.begin(); v != r.end(); ++v)
        for (size_t q = 0; q < ns; ++q) {
          const auto [sw, swc] = gauss_sums(grid[q], mesh.vertices[v], reach_q[q], cut2[q], inv2s2[q]);
          smoothed[q * n + v] = sw > 0 ? swc / sw : curv[v];
        }
    });
  } else {
    // Cells of a quarter window: rows are cut to the window, so finer cells
    // scan less outside it (the box of half-window cells scans 3.7x the ball).
    const geo::PointGrid g = geo::build_point_grid(mesh.vertices, curv, radius / 4);
    const int reach = int(std::ceil(radius / g.cell));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
      progress.check();
      NeighbourBuffer buf(ns);
      for (size_t v = r.begin(); v != r.end(); ++v) {
        gather_neighbours(g, mesh.vertices[v], reach, cut2, buf);
        for (size_t q = 0; q < ns; ++q) {
          // Level q's neighbours are the prefix of buckets 0..q; accumulating in
          // locals keeps the sums in registers.
          double sw = 0, swc = 0;
          const float f = inv2s2[q];
          for (uint32_t i = 0, e = buf.start[q + 1]; i < e; ++i) {
            const double w = gauss(buf.d2[i] * f);
            sw += w;
            swc += w * double(buf.value[i]);
          }
          smoothed[q * n + v] = sw > 0 ? swc / sw : curv[v];
        }
      }
    });
  }
  progress("saliency", 0.8);
  const MeshTopology topo(mesh);
  std::vector<double> total(n, 0.0), level(n);
  auto slot = [&](double s) { return size_t(std::lower_bound(sig.begin(), sig.end(), s) - sig.begin()); };
  // Centre-surround differences below this are the round-off of the averages
  // (the proxy sums in float: ~1e-7 of the curvature), not contrast.
  double curv_max = 0;
  for (double c : curv) curv_max = std::max(curv_max, std::abs(c));
  const double floor = 1e-5 * curv_max;
  for (double k : opt.scales) {
    const size_t a = slot(k), b = slot(2 * k);
    for (size_t v = 0; v < n; ++v) level[v] = std::abs(smoothed[a * n + v] - smoothed[b * n + v]);
    suppress_level(level, topo, floor);
    for (size_t v = 0; v < n; ++v) total[v] += level[v];
  }
  const double top = *std::max_element(total.begin(), total.end());
  std::vector<float> out(n, 0.0f);
  // Each level is at most its weight (1 - mbar)^2; below 1e-6 in all of them,
  // every local maximum is within 0.1% of the top: no peak stands out (a
  // symmetric box), and normalising would only blow round-off up to 1.
  if (top > 1e-6)
    for (size_t v = 0; v < n; ++v) out[v] = float(std::clamp(total[v] / top, 0.0, 1.0));
  progress("saliency", 1);
  return out;
}

}  // namespace curvy
