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
#include "curvy/saliency/saliency.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
void suppress_level(std::vector<double>& s, const MeshTopology& topo) {
  const auto top = std::max_element(s.begin(), s.end());
  if (top == s.end() || *top <= 0) {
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
  // Cells of a quarter window: rows are cut to the window, so finer cells
  // scan less outside it (the box of half-window cells scans 3.7x the ball).
  const geo::PointGrid g = geo::build_point_grid(mesh.vertices, curv, radius / 4);
  const int reach = int(std::ceil(radius / g.cell));
  const GaussTable gauss(opt.window_sigmas * opt.window_sigmas / 2);
  // smoothed[k * n + v] = G(C, v, sigma_k)
  std::vector<double> smoothed(ns * n);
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
  progress("saliency", 0.8);
  const MeshTopology topo(mesh);
  std::vector<double> total(n, 0.0), level(n);
  auto slot = [&](double s) { return size_t(std::lower_bound(sig.begin(), sig.end(), s) - sig.begin()); };
  for (double k : opt.scales) {
    const size_t a = slot(k), b = slot(2 * k);
    for (size_t v = 0; v < n; ++v) level[v] = std::abs(smoothed[a * n + v] - smoothed[b * n + v]);
    suppress_level(level, topo);
    for (size_t v = 0; v < n; ++v) total[v] += level[v];
  }
  const double top = *std::max_element(total.begin(), total.end());
  std::vector<float> out(n, 0.0f);
  if (top > 0)
    for (size_t v = 0; v < n; ++v) out[v] = float(std::clamp(total[v] / top, 0.0, 1.0));
  progress("saliency", 1);
  return out;
}

}  // namespace curvy
