#include "curvy/path/path_helpers.hpp"

#include <algorithm>
#include <cmath>

namespace curvy {

std::vector<InfillLine> rectilinear_lines(const geo::ExPolygons& region, double angle_deg,
                                          double spacing_mm) {
  // Scanline clipping: in a frame rotated so the lines are horizontal, every
  // ring edge adds its crossing with each grid line it spans (half-open in v,
  // so a vertex on a line counts once); sorted crossings pair up even-odd.
  std::vector<InfillLine> out;
  if (region.empty() || spacing_mm <= 0) return out;
  const double a = angle_deg * M_PI / 180.0;
  const double ux = std::cos(a), uy = std::sin(a);  // along the lines
  const double nx = -uy, ny = ux;                   // across the lines
  const double sp = spacing_mm * geo::kUnitsPerMm;
  struct Crossing {
    long long k;
    double t;
    size_t ring, edge;
  };
  std::vector<Crossing> xs;
  size_t ring_id = 0;
  auto add_ring = [&](const geo::Path& ring) {
    const size_t rid = ring_id++;
    if (ring.size() < 3) return;
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const double px = double(ring[j].X), py = double(ring[j].Y);
      const double qx = double(ring[i].X), qy = double(ring[i].Y);
      const double vp = px * nx + py * ny, vq = qx * nx + qy * ny;
      if (vp == vq) continue;
      const double tp = px * ux + py * uy, tq = qx * ux + qy * uy;
      const double v0 = std::min(vp, vq), v1 = std::max(vp, vq);
      for (auto k = static_cast<long long>(std::ceil(v0 / sp)); double(k) * sp < v1; ++k) {
        const double f = (double(k) * sp - vp) / (vq - vp);
        xs.push_back({k, tp + f * (tq - tp), rid, j});
      }
    }
  };
  for (const auto& e : region) {
    add_ring(e.contour);
    for (const auto& h : e.holes) add_ring(h);
  }
  std::sort(xs.begin(), xs.end(), [](const Crossing& p, const Crossing& q) {
    return p.k != q.k ? p.k < q.k : p.t < q.t;
  });
  auto to_point = [&](long long k, double t) {
    const double v = double(k) * sp;
    return geo::Point{std::llround(t * ux + v * nx), std::llround(t * uy + v * ny)};
  };
  for (size_t i = 0; i + 1 < xs.size();) {
    if (xs[i + 1].k != xs[i].k) {  // odd count on a line (degenerate input): skip the stray
      ++i;
      continue;
    }
    InfillLine l{to_point(xs[i].k, xs[i].t), to_point(xs[i].k, xs[i + 1].t), xs[i].k,
                 xs[i].ring,                 xs[i].edge, xs[i + 1].ring, xs[i + 1].edge};
    if (!(l.a == l.b)) out.push_back(l);
    i += 2;
  }
  return out;
}

bool boundary_path(const geo::Path& ring, const geo::Point& p, size_t e1, const geo::Point& q, size_t e2,
                   double max_len, geo::Path& via) {
  const size_t n = ring.size();
  via.clear();
  if (e1 == e2) return std::sqrt(geo::dist2(p, q)) <= max_len;
  for (const int dir : {1, -1}) {
    via.clear();
    double len = 0;
    geo::Point cur = p;
    size_t v = dir == 1 ? (e1 + 1) % n : e1;  // first vertex in this direction
    const size_t stop = dir == 1 ? e2 : (e2 + 1) % n;  // last vertex before q
    bool ok = true;
    for (size_t steps = 0;; ++steps) {
      len += std::sqrt(geo::dist2(cur, ring[v]));
      if (len > max_len || steps > n) { ok = false; break; }
      via.push_back(ring[v]);
      cur = ring[v];
      if (v == stop) break;
      v = dir == 1 ? (v + 1) % n : (v + n - 1) % n;
    }
    if (ok && len + std::sqrt(geo::dist2(cur, q)) <= max_len) return true;
  }
  return false;
}

std::vector<geo::Path> chain_lines(const std::vector<InfillLine>& lines, const geo::ExPolygons& region,
                                   const ChainParams& p, geo::Point& pos) {
  std::vector<geo::Path> out;
  if (lines.empty()) return out;
  // Bucket lines by grid index (input sorted by k) so zigzag candidates are found fast.
  const long long kmin = lines.front().k, kmax = lines.back().k;
  std::vector<size_t> first(size_t(kmax - kmin + 2), 0);
  for (const auto& l : lines) ++first[size_t(l.k - kmin) + 1];
  for (size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
  std::vector<const geo::Path*> rings;
  for (const auto& e : region) {
    rings.push_back(&e.contour);
    for (const auto& h : e.holes) rings.push_back(&h);
  }
  std::vector<char> used(lines.size(), 0);
  size_t remaining = lines.size();
  size_t pos_ring = 0, pos_edge = 0;
  geo::Path via;
  const double max_c = p.max_connect_factor * p.line_spacing_mm * geo::kUnitsPerMm;
  const double max_c2 = max_c * max_c;
  geo::Path cur;
  long long k_last = 0;
  int dir = 1;
  auto take = [&](size_t i, bool reversed) {
    const InfillLine& l = lines[i];
    cur.push_back(reversed ? l.b : l.a);
    cur.push_back(reversed ? l.a : l.b);
    pos = cur.back();
    pos_ring = reversed ? l.a_ring : l.b_ring;
    pos_edge = reversed ? l.a_edge : l.b_edge;
    k_last = l.k;
    used[i] = 1;
    --remaining;
  };
  while (remaining > 0) {
    if (!cur.empty()) {
      // Zigzag: the nearest free end on a neighbouring grid line, preferring to keep going.
      size_t best = SIZE_MAX;
      bool best_rev = false;
      double bd = max_c2;
      int best_dir = dir;
      for (const int dk : {dir, -dir}) {
        const long long k = k_last + dk;
        if (k < kmin || k > kmax) continue;
        for (size_t i = first[size_t(k - kmin)]; i < first[size_t(k - kmin) + 1]; ++i) {
          if (used[i]) continue;
          const double da = geo::dist2(pos, lines[i].a), db = geo::dist2(pos, lines[i].b);
          if (da <= bd) { bd = da; best = i; best_rev = false; best_dir = dk; }
          if (db <= bd) { bd = db; best = i; best_rev = true; best_dir = dk; }
        }
        if (best != SIZE_MAX) break;
      }
      if (best != SIZE_MAX) {
        const InfillLine& c = lines[best];
        const size_t r = best_rev ? c.b_ring : c.a_ring, e = best_rev ? c.b_edge : c.a_edge;
        if (r == pos_ring && r < rings.size() &&
            boundary_path(*rings[r], pos, pos_edge, best_rev ? c.b : c.a, e, max_c, via)) {
          cur.insert(cur.end(), via.begin(), via.end());
          dir = best_dir;
          take(best, best_rev);
          continue;
        }
      }
      out.push_back(std::move(cur));
      cur.clear();
    }
    // Start a new path at the nearest free end.
    size_t best = 0;
    bool best_rev = false;
    double bd = 1e300;
    for (size_t i = 0; i < lines.size(); ++i) {
      if (used[i]) continue;
      const double da = geo::dist2(pos, lines[i].a), db = geo::dist2(pos, lines[i].b);
      if (da < bd) { bd = da; best = i; best_rev = false; }
      if (db < bd) { bd = db; best = i; best_rev = true; }
    }
    dir = 1;
    take(best, best_rev);
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

}  // namespace curvy
