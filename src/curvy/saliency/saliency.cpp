// Mesh saliency after Lee, Varshney and Jacobs (2005), the starting quality of
// the paper's Sec. 3.2. Steps: signed mean curvature (Meyer et al. 2003);
// Gaussian-weighted averages G(C, v, sigma) over neighbours within 2 sigma;
// centre-surround levels |G(sigma) - G(2 sigma)|; non-linear suppression of
// each level by (M - mbar)^2; sum; normalise to [0, 1].
//
// Exact sums (SaliencyMethod::Exact): every vertex gathers its neighbours once,
// from a uniform grid whose cells are a quarter of the widest window (rows cut
// to the window's ball), bucketed by the narrowest window holding them; each of
// the eight distinct sigmas then sums over a contiguous prefix with register
// accumulators. The Gaussian comes from a table. The work per vertex is the
// number of vertices within 2 * 12 epsilon, so meshes with dense regions
// (umbrella.stl's finely tessellated pole and ribs) cost more per vertex.
//
// Clustered sources (SaliencyMethod::Proxy and Bounded): each sigma gets its
// own proxy, the vertices merged into cubic cells of proxy_cell_sigmas * sigma,
// each cluster standing at its centroid with its mean curvature and its vertex
// count as weight. A window of 2 sigma then holds about pi * 8^2 = 200 clusters
// at every level and every density, so the work per evaluation is bounded.
//
// Clustered targets (Bounded, what Auto takes unless the exact sums are cheap):
// the vertices are merged again per level, into cells of target_cell_sigmas *
// sigma; the Gaussian average and its gradient (the same sums with the offsets
// as weights) are evaluated once per cell, at its centroid, and each vertex of
// the cell gets the first-order Taylor step from there. A cell with one vertex
// is evaluated at that vertex. The evaluations per level are then at most the
// occupied cells, about area / (target_cell_sigmas * sigma)^2, however dense
// the mesh is locally: the work follows the surface area, not the face count,
// and falls with sigma^2 over the levels.
//
// Auto counts what the exact sums would visit (around a sample of the
// vertices, so a locally dense part counts as it costs) and keeps them only
// while their total is small (auto_exact_visits).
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

/// Points merged per cubic cell of edge h (origin `o`): the members of cluster c
/// are order[start[c] .. start[c + 1]).
struct Clusters {
  std::vector<uint32_t> order, start;
  std::vector<Vec3d> centroid;
  size_t size() const { return centroid.size(); }
};

Clusters cluster_points(const std::vector<Vec3d>& pts, const Vec3d& o, double h) {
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
  Clusters cl;
  cl.order.resize(n);
  for (size_t a = 0; a < n;) {
    size_t b = a;
    Vec3d sum{};
    for (; b < n && key[b].first == key[a].first; ++b) sum += pts[key[b].second], cl.order[b] = key[b].second;
    cl.start.push_back(uint32_t(a));
    cl.centroid.push_back(sum * (1.0 / double(b - a)));
    a = b;
  }
  cl.start.push_back(uint32_t(n));
  return cl;
}

/// The proxy of one level: vertices merged per cubic cell of edge h (origin
/// `o`), each cluster at its centroid with its mean value and its vertex count.
geo::PointGrid cluster_grid(const std::vector<Vec3d>& pts, const std::vector<double>& val, const Vec3d& o, double h,
                            double grid_cell) {
  const Clusters cl = cluster_points(pts, o, h);
  std::vector<double> mean(cl.size()), count(cl.size());
  for (size_t c = 0; c < cl.size(); ++c) {
    double sum = 0;
    for (uint32_t i = cl.start[c]; i < cl.start[c + 1]; ++i) sum += val[cl.order[i]];
    count[c] = double(cl.start[c + 1] - cl.start[c]);
    mean[c] = sum / count[c];
  }
  return geo::build_point_grid(cl.centroid, mean, count, grid_cell);
}

/// The Gaussian sums at one point: sw = sum of weight * gauss, swc = the same
/// times value; with the moments, gw and gwc the same times (q - p), the
/// offsets of the summed points q from p (the sums' gradients times sigma^2).
struct GaussSums {
  double sw = 0, swc = 0;
  Vec3d gw{}, gwc{};
};

/// GaussSums over the grid's points within sqrt(cut2) of p (rows cut to the
/// ball, as in gather_neighbours). The Gaussian exp(-t), t <= window^2 / 2, is
/// (1 - t / 256)^256 (eight squarings; 0.8% low at t = 2, smooth): unlike the
/// table's lookups, it vectorises.
template <bool kMoments>
GaussSums gauss_sums(const geo::PointGrid& g, const Vec3d& pv, int reach, float cut2, float inv2s2) {
  const float px = float(pv.x - g.origin.x), py = float(pv.y - g.origin.y), pz = float(pv.z - g.origin.z);
  const int ci = g.cell_of(pv.x, g.origin.x, g.nx), cj = g.cell_of(pv.y, g.origin.y, g.ny),
            ck = g.cell_of(pv.z, g.origin.z, g.nz);
  const float cell = float(g.cell), k256 = inv2s2 / 256.0f;
  auto gap = [cell](float t, int c) { return std::max({0.0f, float(c) * cell - t, t - float(c + 1) * cell}); };
  GaussSums out;
  const float *xs = g.x.data(), *ys = g.y.data(), *zs = g.z.data(), *vs = g.value.data(), *ws = g.weight.data();
  for (int k = std::max(0, ck - reach); k <= std::min(g.nz - 1, ck + reach); ++k)
    for (int j = std::max(0, cj - reach); j <= std::min(g.ny - 1, cj + reach); ++j) {
      const float gy = gap(py, j), gz = gap(pz, k), rest = cut2 - gy * gy - gz * gz;
      if (rest < 0) continue;
      const float half = std::sqrt(rest);
      const int i0 = std::max({0, ci - reach, int(std::floor((px - half) / cell))});
      const int i1 = std::min({g.nx - 1, ci + reach, int(std::floor((px + half) / cell))});
      if (i0 > i1) continue;
      // One row: few terms, float sums are exact enough.
      float rw = 0, rwc = 0, rx = 0, ry = 0, rz = 0, rcx = 0, rcy = 0, rcz = 0;
      const uint32_t b = g.start[g.index(i0, j, k)], e = g.start[g.index(i1, j, k) + 1];
#pragma omp simd reduction(+ : rw, rwc, rx, ry, rz, rcx, rcy, rcz)
      for (uint32_t s = b; s < e; ++s) {
        const float dx = xs[s] - px, dy = ys[s] - py, dz = zs[s] - pz;
        const float d2 = dx * dx + dy * dy + dz * dz;
        float x = 1.0f - d2 * k256;
        x *= x, x *= x, x *= x, x *= x, x *= x, x *= x, x *= x, x *= x;
        const float w = d2 <= cut2 ? x * ws[s] : 0.0f;
        const float wc = w * vs[s];
        rw += w;
        rwc += wc;
        if constexpr (kMoments) {
          rx += w * dx, ry += w * dy, rz += w * dz;
          rcx += wc * dx, rcy += wc * dy, rcz += wc * dz;
        }
      }
      out.sw += double(rw), out.swc += double(rwc);
      if constexpr (kMoments) {
        out.gw += Vec3d{double(rx), double(ry), double(rz)};
        out.gwc += Vec3d{double(rcx), double(rcy), double(rcz)};
      }
    }
  return out;
}

/// One level of the bounded method: G(C, v, sigma) for every vertex v into out,
/// evaluated once per target cluster (at its centroid x) and carried to each
/// member by the first-order Taylor step G(v) = G(x) + grad G(x) . (v - x).
/// With G = swc / sw and d/dx gauss = gauss * (q - x) / sigma^2:
/// grad G = (gwc - G gw) / (sigma^2 sw).
void smooth_level_bounded(const geo::PointGrid& src, int reach, float cut2, float inv2s2, const Clusters& targets,
                          const std::vector<Vec3d>& verts, const std::vector<double>& curv, double* out,
                          const Progress& progress) {
  const double inv_s2 = 2.0 * double(inv2s2);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, targets.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    progress.check();
    for (size_t c = r.begin(); c != r.end(); ++c) {
      const uint32_t b = targets.start[c], e = targets.start[c + 1];
      if (e - b == 1) {  // a lone vertex: its own sums, no step
        const uint32_t v = targets.order[b];
        const GaussSums g = gauss_sums<false>(src, verts[v], reach, cut2, inv2s2);
        out[v] = g.sw > 0 ? g.swc / g.sw : curv[v];
        continue;
      }
      const Vec3d& x = targets.centroid[c];
      const GaussSums g = gauss_sums<true>(src, x, reach, cut2, inv2s2);
      if (!(g.sw > 0)) {
        for (uint32_t i = b; i < e; ++i) out[targets.order[i]] = curv[targets.order[i]];
        continue;
      }
      const double G = g.swc / g.sw;
      const Vec3d grad = (g.gwc - g.gw * G) * (inv_s2 / g.sw);
      for (uint32_t i = b; i < e; ++i) {
        const uint32_t v = targets.order[i];
        out[v] = G + dot(grad, verts[v] - x);
      }
    }
  });
}

}  // namespace

std::vector<double> default_saliency_scales() { return {2, 3, 4, 5, 6}; }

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
  const size_t n = mesh.vertices.size();
  if (n == 0 || opt.scales.empty()) return 0;
  const double eps = opt.epsilon_rel * mesh.bbox().diagonal();
  const double widest = 2 * *std::max_element(opt.scales.begin(), opt.scales.end());
  const float radius = float(opt.window_sigmas * widest * eps);
  if (!(radius > 0)) return double(n);
  // Counted, not estimated from the area: where the mesh is dense in one part,
  // that part's vertices each visit many (the mean over all vertices is what
  // the exact sums cost). Every (n / kSamples)-th vertex is counted.
  constexpr size_t kSamples = 1024;
  const geo::PointGrid g = geo::build_point_grid(mesh.vertices, std::vector<double>(n, 0.0), double(radius) / 2);
  const int reach = int(std::ceil(double(radius) / g.cell));
  const size_t step = std::max<size_t>(1, n / kSamples);
  std::vector<size_t> picked;
  for (size_t v = step / 2; v < n; v += step) picked.push_back(v);
  std::vector<size_t> count(picked.size(), 0);
  const float r2 = radius * radius;
  tbb::parallel_for(size_t(0), picked.size(), [&](size_t i) {
    const Vec3d& pv = mesh.vertices[picked[i]];
    const float px = float(pv.x - g.origin.x), py = float(pv.y - g.origin.y), pz = float(pv.z - g.origin.z);
    const int ci = g.cell_of(pv.x, g.origin.x, g.nx), cj = g.cell_of(pv.y, g.origin.y, g.ny),
              ck = g.cell_of(pv.z, g.origin.z, g.nz);
    size_t c = 0;
    for (int k = std::max(0, ck - reach); k <= std::min(g.nz - 1, ck + reach); ++k)
      for (int j = std::max(0, cj - reach); j <= std::min(g.ny - 1, cj + reach); ++j) {
        const uint32_t b = g.start[g.index(std::max(0, ci - reach), j, k)];
        const uint32_t e = g.start[g.index(std::min(g.nx - 1, ci + reach), j, k) + 1];
        for (uint32_t s = b; s < e; ++s) {
          const float dx = g.x[s] - px, dy = g.y[s] - py, dz = g.z[s] - pz;
          c += dx * dx + dy * dy + dz * dz <= r2 ? 1 : 0;
        }
      }
    count[i] = c;
  });
  double sum = 0;
  for (size_t c : count) sum += double(c);
  return picked.empty() ? 0.0 : sum / double(picked.size());
}

bool saliency_uses_proxy(const TriangleMesh& mesh, const SaliencyOptions& opt) {
  if (opt.method != SaliencyMethod::Auto) return opt.method != SaliencyMethod::Exact;
  return double(mesh.vertices.size()) * saliency_exact_neighbours(mesh, opt) > opt.auto_exact_visits;
}

namespace {

/// The distinct sigmas (centre and surround) of the levels, ascending, with
/// their window cut (squared) and Gaussian factor 1 / (2 sigma^2).
struct Sigmas {
  std::vector<double> sigma;  ///< in units of epsilon
  std::vector<float> cut2, inv2s2;
  size_t size() const { return sigma.size(); }
  size_t slot(double s) const { return size_t(std::lower_bound(sigma.begin(), sigma.end(), s) - sigma.begin()); }
};

Sigmas make_sigmas(const SaliencyOptions& opt, double eps) {
  Sigmas z;
  for (double k : opt.scales) z.sigma.push_back(k), z.sigma.push_back(2 * k);
  std::sort(z.sigma.begin(), z.sigma.end());
  z.sigma.erase(std::unique(z.sigma.begin(), z.sigma.end()), z.sigma.end());
  for (double k : z.sigma) {
    const double s = k * eps;
    z.cut2.push_back(float(opt.window_sigmas * opt.window_sigmas * s * s));
    z.inv2s2.push_back(float(1.0 / (2 * s * s)));
  }
  return z;
}

/// smoothed[q * n + v] = G(C, v, sigma_q) by the exact sums over every vertex in the window.
void smooth_exact(const TriangleMesh& mesh, const std::vector<double>& curv, const Sigmas& z, double eps,
                  const SaliencyOptions& opt, std::vector<double>& smoothed, const Progress& progress) {
  const size_t n = mesh.vertices.size(), ns = z.size();
  const double radius = opt.window_sigmas * z.sigma.back() * eps;
  const GaussTable gauss(opt.window_sigmas * opt.window_sigmas / 2);
  // Cells of a quarter window: rows are cut to the window, so finer cells
  // scan less outside it (the box of half-window cells scans 3.7x the ball).
  const geo::PointGrid g = geo::build_point_grid(mesh.vertices, curv, radius / 4);
  const int reach = int(std::ceil(radius / g.cell));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    progress.check();
    NeighbourBuffer buf(ns);
    for (size_t v = r.begin(); v != r.end(); ++v) {
      gather_neighbours(g, mesh.vertices[v], reach, z.cut2, buf);
      for (size_t q = 0; q < ns; ++q) {
        // Level q's neighbours are the prefix of buckets 0..q; accumulating in
        // locals keeps the sums in registers.
        double sw = 0, swc = 0;
        const float f = z.inv2s2[q];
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

/// smoothed[q * n + v] = G(C, v, sigma_q) over cell clusters of the vertices
/// (Proxy: evaluated at every vertex; Bounded: once per target cluster).
void smooth_clustered(const TriangleMesh& mesh, const std::vector<double>& curv, const Sigmas& z, double eps,
                      const SaliencyOptions& opt, bool bounded, std::vector<double>& smoothed,
                      const Progress& progress) {
  if (!(opt.proxy_cell_sigmas > 0))
    throw Error(ErrorKind::BadSettings, "saliency: the proxy cell (proxy_cell_sigmas) must be > 0");
  const size_t n = mesh.vertices.size(), ns = z.size();
  const Vec3d origin = mesh.bbox().min;
  const bool per_target = bounded && opt.target_cell_sigmas > 0;
  std::vector<geo::PointGrid> grid(ns);
  std::vector<Clusters> targets(per_target ? ns : 0);
  std::vector<int> reach(ns);
  tbb::parallel_for(size_t(0), ns, [&](size_t q) {
    const double s = z.sigma[q] * eps, r = opt.window_sigmas * s;
    // Search cells of one window: 27 cells of ~60 clusters each scan faster
    // (long vectorised rows) than finer cells cut to the ball.
    grid[q] = cluster_grid(mesh.vertices, curv, origin, opt.proxy_cell_sigmas * s, r);
    reach[q] = int(std::ceil(r / grid[q].cell));
    if (per_target) targets[q] = cluster_points(mesh.vertices, origin, opt.target_cell_sigmas * s);
  });
  progress("saliency", 0.1);
  if (per_target) {
    for (size_t q = 0; q < ns; ++q)
      smooth_level_bounded(grid[q], reach[q], z.cut2[q], z.inv2s2[q], targets[q], mesh.vertices, curv,
                           smoothed.data() + q * n, progress);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    progress.check();
    for (size_t v = r.begin(); v != r.end(); ++v)
      for (size_t q = 0; q < ns; ++q) {
        const GaussSums g = gauss_sums<false>(grid[q], mesh.vertices[v], reach[q], z.cut2[q], z.inv2s2[q]);
        smoothed[q * n + v] = g.sw > 0 ? g.swc / g.sw : curv[v];
      }
  });
}

/// Lee et al.'s levels |G(sigma) - G(2 sigma)|, each suppressed, summed and
/// normalised to [0, 1].
std::vector<float> combine_levels(const TriangleMesh& mesh, const std::vector<double>& curv, const Sigmas& z,
                                  const SaliencyOptions& opt, const std::vector<double>& smoothed) {
  const size_t n = mesh.vertices.size();
  const MeshTopology topo(mesh);
  std::vector<double> total(n, 0.0), level(n);
  // Centre-surround differences below this are the round-off of the averages
  // (the proxy sums in float: ~1e-7 of the curvature), not contrast.
  double curv_max = 0;
  for (double c : curv) curv_max = std::max(curv_max, std::abs(c));
  const double floor = 1e-5 * curv_max;
  for (double k : opt.scales) {
    const size_t a = z.slot(k), b = z.slot(2 * k);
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
  return out;
}

}  // namespace

std::vector<float> mesh_saliency(const TriangleMesh& mesh, const SaliencyOptions& opt, const Progress& progress) {
  const size_t n = mesh.vertices.size();
  if (n == 0 || opt.scales.empty()) return std::vector<float>(n, 0.0f);
  progress("saliency", 0);
  const std::vector<double> curv = mean_curvature(mesh);
  const double eps = opt.epsilon_rel * mesh.bbox().diagonal();
  if (!(eps > 0)) return std::vector<float>(n, 0.0f);
  const Sigmas z = make_sigmas(opt, eps);
  std::vector<double> smoothed(z.size() * n);  // [q * n + v] = G(C, v, sigma_q)
  if (saliency_uses_proxy(mesh, opt))
    smooth_clustered(mesh, curv, z, eps, opt, opt.method != SaliencyMethod::Proxy, smoothed, progress);
  else
    smooth_exact(mesh, curv, z, eps, opt, smoothed, progress);
  progress("saliency", 0.8);
  std::vector<float> out = combine_levels(mesh, curv, z, opt, smoothed);
  progress("saliency", 1);
  return out;
}

}  // namespace curvy
