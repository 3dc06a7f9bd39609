#include "curvy/toolpath/streamlines.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

#include "curvy/geometry/bucket_grid.hpp"
#include "curvy/toolpath/curvy/chains.hpp"

namespace curvy {

double Streamline::length_mm() const { return polyline_length(pts); }

double SpacingField::d_sep(const Vec2d& p) const {
  const double d = D && grid && grid->size() ? std::clamp(double(geo::sample_bilinear(*grid, *D, p)), 0.0, 1.0) : 0.0;
  return d_sep_of(d, d_min, d_max);
}

namespace {

// Uniform buckets of streamline points for the distance tests (Jobard & Lefer's grid),
// the points kept in the buckets (a geo::BucketGrid of entries: the tracing's hot loop).
class PointIndex {
 public:
  PointIndex(const geo::RasterGrid& g, double cell)
      : rcell_(cell), b_({g.x0, g.y0}, cell, int(std::ceil(g.nx * g.cell / cell)) + 1, int(std::ceil(g.ny * g.cell / cell)) + 1) {}
  void add(const Vec2d& p, int line, Vec2d tangent = {}) { b_.add({p, line, tangent}, p); }
  // The tangent at the nearest point within r (false if none).
  bool nearest_tangent(const Vec2d& p, double r, Vec2d& t) const {
    double best = r * r;
    bool found = false;
    visit_ring(p, r, [&](const Entry& e) {
      const double d2 = dot(e.p - p, e.p - p);
      if (d2 < best && dot(e.t, e.t) > 0) { best = d2; t = e.t; found = true; }
    });
    return found;
  }
  // Whether a point of a line other than `a` and `b` lies within r of p.
  bool any_within_except(const Vec2d& p, double r, int a, int b) const {
    const double r2 = r * r;
    bool hit = false;
    visit_ring(p, r, [&](const Entry& e) { return hit = e.line != a && e.line != b && dot(e.p - p, e.p - p) < r2; });
    return hit;
  }
  // Whether a point of a line other than `exclude` lies within r of p.
  bool any_within(const Vec2d& p, double r, int exclude) const { return any_within_except(p, r, exclude, exclude); }

 private:
  struct Entry {
    Vec2d p;
    int line;
    Vec2d t;  // unit tangent of the line there
  };
  // The cells within ceil(r / cell) of p's.
  template <class F>
  void visit_ring(const Vec2d& p, double r, F&& f) const {
    const int rr = int(std::ceil(r / rcell_));
    const int cx = b_.cx(p.x), cy = b_.cy(p.y);
    b_.visit_cells(cx - rr, cx + rr, cy - rr, cy + rr, std::forward<F>(f));
  }
  double rcell_;
  geo::BucketGrid<Entry> b_;
};

// Lowers d2 (squared mm, per cell) to the squared distance to the points of `pts`
// within `radius`. Every other point is enough: points lie h apart, so skipping one
// overestimates a distance r by at most (2h)²/(8r), a few µm. Squared, so the inner loop
// has no square root: the distance is taken once per cell when read (dist_of), and as
// float(sqrt(.)) is monotone, float(sqrt(min d²)) is bit for bit the min of the distances.
// Built for AVX2 too, chosen at run time: the same IEEE operations in wider lanes, no FMA.
__attribute__((target_clones("avx2", "default")))
void stamp(const geo::RasterGrid& g, std::vector<double>& d2, const std::vector<Vec2d>& pts, double radius) {
  const int rr = int(std::ceil(radius / g.cell));
  const double r2 = radius * radius;
  // Locals: the rows are doubles too, and a store to them could otherwise alias the grid's
  // origin and cell (reloaded every step, and the loop would not vectorise).
  const double gx0 = g.x0, gy0 = g.y0, cell = g.cell;
  const int nx = g.nx, ny = g.ny;
  double* const data = d2.data();
  for (size_t k = 0; k < pts.size(); k += (k + 2 < pts.size() ? 2 : 1)) {
    const Vec2d p = pts[k];
    const int cx = int(std::floor((p.x - gx0) / cell)), cy = int(std::floor((p.y - gy0) / cell));
    const int y0 = std::max(0, cy - rr), y1 = std::min(ny - 1, cy + rr);
    const int x0 = std::max(0, cx - rr), x1 = std::min(nx - 1, cx + rr);
    for (int y = y0; y <= y1; ++y) {
      const double dy = gy0 + (y + 0.5) * cell - p.y;
      const double dy2 = dy * dy;
      if (dy2 > r2) continue;
      double* const row = data + size_t(y) * size_t(nx);
      for (int x = x0; x <= x1; ++x) {
        const double dx = gx0 + (x + 0.5) * cell - p.x;
        row[x] = std::min(row[x], dx * dx + dy2);
      }
    }
  }
}

// The distance (mm) of a stamped squared distance.
float dist_of(double d2) { return float(std::sqrt(d2)); }

// Unit tangent of a polyline at point k.
Vec2d tangent_at(const std::vector<Vec2d>& pts, size_t k) {
  if (pts.size() < 2) return {};
  const Vec2d v = pts[std::min(k + 1, pts.size() - 1)] - pts[k > 0 ? k - 1 : 0];
  const double l = norm(v);
  return l > 0 ? v * (1 / l) : Vec2d{};
}

class Placer {
 public:
  Placer(const BidirectionalField& B, const SpacingField& sp, const std::vector<uint8_t>& domain,
         const StreamlineOptions& opt, StreamlineStats& st, const std::vector<uint8_t>* short_fill)
      : B_(B), sp_(sp), dom_(domain), opt_(opt), st_(st), short_fill_(short_fill), g_(B.grid()),
        index_(g_, std::max(opt.d_max_mm, 4 * g_.cell)) {}

  bool in_domain(const Vec2d& p) const {
    int ix, iy;
    return g_.locate(p, ix, iy) && dom_[g_.index(ix, iy)];
  }

  // Integrates from pts.back() in the direction closest to `prev` (unit), appending points.
  StopReason trace(std::vector<Vec2d>& pts, Vec2d prev, double test_ratio, int self, double length0,
                   const Vec2d* fixed = nullptr) {
    const double h = opt_.step_mm;
    const double cos_turn = std::cos(opt_.max_turn_rad);
    double length = length0;
    const size_t max_steps = size_t(opt_.max_length_mm / h) + 1;
    for (size_t k = 0; k < max_steps; ++k) {
      const Vec2d p = pts.back();
      double strength = 1;
      Vec2d b = fixed ? *fixed : B_.direction(p, &strength);
      if (strength < opt_.singular_strength) return StopReason::Singular;
      if (dot(b, prev) < 0) b = b * -1.0;               // eq. 5
      if (dot(b, prev) < cos_turn) return StopReason::SharpTurn;
      const Vec2d q = p + b * h;                        // eq. 4
      if (!in_domain(q)) {
        pts.push_back(q);  // overshoot; the trim to S^i cuts it at the boundary
        return StopReason::Boundary;
      }
      if (index_.any_within(q, test_ratio * sp_.d_sep(q), self)) return StopReason::TooClose;
      pts.push_back(q);
      prev = b;
      length += h;
      if (length > opt_.max_length_mm) return StopReason::MaxLength;
    }
    return StopReason::MaxLength;
  }

  void commit(Streamline&& s) {
    const int id = int(lines_.size());
    for (size_t k = 0; k < s.pts.size(); ++k) index_.add(s.pts[k], id, tangent_at(s.pts, k));
    s.order = id;
    st_.stops[int(s.stop_front)]++;
    st_.stops[int(s.stop_back)]++;
    lines_.push_back(std::move(s));
    queue_.push_back(size_t(id));
  }

  // A new line through `seed`, both ways; kept if long enough.
  // With `fixed`, the line runs straight along it instead of the field (gap
  // filling next to a singular point, where the field has no direction).
  bool grow(const Vec2d& seed, SeedKind kind, double test_ratio, const Vec2d* fixed = nullptr) {
    if (!in_domain(seed)) return false;
    double strength = 1;
    const Vec2d b = fixed ? *fixed : B_.direction(seed, &strength);
    if (strength < opt_.singular_strength) return false;
    const int self = int(lines_.size());
    std::vector<Vec2d> fwd{seed}, bwd{seed};
    Streamline s;
    s.stop_back = trace(fwd, b, test_ratio, self, 0, fixed);
    s.stop_front = trace(bwd, b * -1.0, test_ratio, self, 0, fixed);
    s.pts.assign(bwd.rbegin(), bwd.rend());
    s.pts.insert(s.pts.end(), fwd.begin() + 1, fwd.end());
    s.seed = kind;
    s.test_ratio = float(test_ratio);
    const double len = s.length_mm();
    if (len < opt_.min_length_mm &&
        !(kind == SeedKind::GapFill && len >= opt_.min_fill_length_mm && short_ok(seed) &&
          !(near_rim(s.pts.front()) && near_rim(s.pts.back())))) {
      st_.dropped_short++;
      st_.dropped_length_mm += len;
      return false;
    }
    commit(std::move(s));
    return true;
  }

  // Within two cells of the domain's rim (a short line with both ends there runs along it).
  bool near_rim(const Vec2d& p) const { return geo::near_outside(g_, dom_, p, 2); }

  bool short_ok(const Vec2d& p) const {
    int ix, iy;
    return short_fill_ && g_.locate(p, ix, iy) && (*short_fill_)[g_.index(ix, iy)];
  }

  bool seed_ok(const Vec2d& p) const {
    return in_domain(p) && !index_.any_within(p, 0.999 * sp_.d_sep(p), -1);
  }

  // Elongates a carried line from both ends in the new field, then smooths the junctions.
  void elongate(Streamline& c, int self) {
    if (c.pts.size() < 2) return;
    const size_t n0 = c.pts.size();
    // The direction an end leaves in: over the last step h of the line, not its last
    // segment. The trim to C^i leaves a last segment of any length down to the
    // coordinates' micrometre, whose direction is noise; from it, the first step could
    // turn by more than max_turn and stop a line that runs on straight.
    auto leaving = [&](bool at_back) {
      const Vec2d end = at_back ? c.pts.back() : c.pts.front();
      Vec2d v{0, 0};
      for (size_t k = 1; k < n0; ++k) {
        v = end - (at_back ? c.pts[n0 - 1 - k] : c.pts[k]);
        if (norm(v) >= opt_.step_mm) break;
      }
      const double l = norm(v);
      return l > 0 ? v * (1 / l) : v;
    };
    std::vector<Vec2d> back{c.pts.back()};
    c.stop_back = trace(back, leaving(true), opt_.d_test_ratio, self, 0);
    std::vector<Vec2d> front{c.pts.front()};
    c.stop_front = trace(front, leaving(false), opt_.d_test_ratio, self, 0);
    std::vector<Vec2d> pts(front.rbegin(), front.rend() - 1);
    c.front_new = pts.size();
    c.carried_points = n0;
    pts.insert(pts.end(), c.pts.begin(), c.pts.end());
    pts.insert(pts.end(), back.begin() + 1, back.end());
    c.pts = std::move(pts);
    smooth_junctions(c);
  }

  // Laplacian smoothing (Botsch et al.) of the new points next to each
  // junction; the carried points stay where they are, so the stack is exact.
  void smooth_junctions(Streamline& c) const {
    const int m = opt_.junction_smooth_points;
    if (m <= 0) return;
    const size_t lo = c.front_new, hi = c.front_new + c.carried_points;  // carried: [lo, hi)
    for (int pass = 0; pass < 3; ++pass) {
      for (size_t k = hi; k < std::min(c.pts.size() - 1, hi + size_t(m)); ++k)
        c.pts[k] = c.pts[k] * 0.5 + (c.pts[k - 1] + c.pts[k + 1]) * 0.25;
      for (size_t k = lo > size_t(m) ? lo - size_t(m) : 1; k < lo && k + 1 < c.pts.size(); ++k)
        c.pts[k] = c.pts[k] * 0.5 + (c.pts[k - 1] + c.pts[k + 1]) * 0.25;
    }
  }

  void offset_seeds(size_t id) {
    // Copy: growing lines may reallocate lines_.
    const std::vector<Vec2d> pts = lines_[id].pts;
    if (pts.size() < 3) return;
    // A carried line's own points lie where the layer above already seeded
    // from them: only its new points (the elongations) seed here. Where S^i
    // grew beside it, the grid seeds and the gap filling take over.
    const bool carried = lines_[id].seed == SeedKind::Carried;
    const size_t lo = lines_[id].front_new, hi = lo + lines_[id].carried_points;
    double since = 1e9;
    for (size_t k = 1; k + 1 < pts.size(); ++k) {
      since += norm(pts[k] - pts[k - 1]);
      if (carried && k >= lo && k < hi) continue;
      // Every third of the local spacing (Jobard & Lefer try every point; a
      // third of d_sep finds the same seeds at a fraction of the queries).
      if (since < std::max(opt_.step_mm, sp_.d_sep(pts[k]) / 3)) continue;
      since = 0;
      Vec2d t = pts[k + 1] - pts[k - 1];
      const double l = norm(t);
      if (l <= 0) continue;
      const Vec2d n{-t.y / l, t.x / l};
      const double d = sp_.d_sep(pts[k]);
      for (double side : {1.0, -1.0}) {
        const Vec2d s = pts[k] + n * (side * d);
        if (seed_ok(s)) grow(s, SeedKind::Offset, opt_.d_test_ratio);
      }
    }
  }

  void drain() {
    while (!queue_.empty()) {
      const size_t id = queue_.front();
      queue_.pop_front();
      offset_seeds(id);
    }
  }

  // The distance raster of gap filling, up to radius_ (infinity beyond); lines
  // from `stamped_` on are not in it yet.
  double radius_ = 0;
  std::vector<double> dist_;  ///< squared (stamp)
  size_t stamped_ = 0;
  void update_dist() {
    if (dist_.empty()) {
      radius_ = 0.5 * opt_.d_max_mm + 2 * g_.cell;
      dist_.assign(g_.size(), std::numeric_limits<double>::infinity());
    }
    for (; stamped_ < lines_.size(); ++stamped_) stamp(g_, dist_, lines_[stamped_].pts, radius_);
  }

  void gap_fill() {
    update_dist();
    const double radius = radius_;
    const std::vector<double>& dist = dist_;
    using Item = std::pair<float, size_t>;  // excess over d_sep/2, cell
    std::priority_queue<Item> heap;
    std::vector<float> half(g_.size(), 0.f);
    for (size_t i = 0; i < g_.size(); ++i) {
      if (!dom_[i] || (!opt_.fill_everywhere && !(short_fill_ && (*short_fill_)[i]))) continue;
      // A gap wider than d_sep (with 10% slack: Jobard–Lefer lines drift a
      // little apart after seeding), and never wider than d_max, is filled;
      // plus a quarter cell for measuring on the grid of points.
      half[i] = float(0.5 * std::min(opt_.fill_gap_ratio * sp_.d_sep(g_.center(i)), opt_.fill_gap_max_ratio * opt_.d_max_mm) +
                      0.25 * g_.cell);
      const float ex = std::min(dist_of(dist[i]), float(radius)) - half[i];
      if (ex > 0) heap.push({ex, i});
    }
    std::vector<uint8_t> blocked(g_.size(), 0);
    while (!heap.empty()) {
      const auto [ex, i] = heap.top();
      heap.pop();
      if (blocked[i]) continue;
      const float now = std::min(dist_of(dist[i]), float(radius)) - half[i];
      if (now <= 0) continue;
      if (now < ex - 1e-4f) { heap.push({now, i}); continue; }
      const size_t before = lines_.size();
      // Along the field; failing that (near-singular, or too short), straight
      // along the nearest line, which is the direction that fits a wedge.
      Vec2d t;
      const Vec2d at = g_.center(i);
      const bool ok = grow(at, SeedKind::GapFill, opt_.fill_test_ratio) ||
                      (index_.nearest_tangent(at, 2 * opt_.d_max_mm, t) &&
                       grow(at, SeedKind::GapFill, opt_.fill_test_ratio, &t));
      if (ok) {
        st_.gap_fill_lines++;
        (void)before;
        update_dist();
        queue_.clear();
      } else {
        // Nothing long enough fits here: do not try this neighbourhood again.
        const double r = 0.5 * half[i];
        const int rr = int(std::ceil(r / g_.cell));
        const int cx = int(i % size_t(g_.nx)), cy = int(i / size_t(g_.nx));
        for (int y = std::max(0, cy - rr); y <= std::min(g_.ny - 1, cy + rr); ++y)
          for (int x = std::max(0, cx - rr); x <= std::min(g_.nx - 1, cx + rr); ++x) blocked[g_.index(x, y)] = 1;
      }
    }
  }

  // Joins lines that stopped head-on at each other's ends into one line.
  // Lines carried down from the tops of columns meet end to end along one
  // track, each stopped d_test short of the next (Jobard–Lefer's rule); as
  // separate lines every one of them would need a connector and stay short
  // layer after layer. Joined, the track is one line, carried whole. An end
  // joins the nearest end within d_sep of another line when the gap runs on
  // in both lines' directions (within 35°), no other line comes within
  // d_test of the gap (so the joined line keeps d_test too), and no cycle forms. The gap becomes a straight piece.
  void heal_tracks() {
    const size_t n = lines_.size();
    if (n < 2) return;
    const double cos_tol = std::cos(deg_to_rad(35.0));
    auto end_pt = [&](size_t e) { const auto& l = lines_[e / 2].pts; return e % 2 ? l.back() : l.front(); };
    // Outward unit tangent at an end.
    auto out_dir = [&](size_t e) {
      const auto& l = lines_[e / 2].pts;
      Vec2d v = e % 2 ? l[l.size() - 1] - l[l.size() - 2] : l[0] - l[1];
      const double len = norm(v);
      return len > 0 ? v * (1 / len) : v;
    };
    struct Join {
      double d;
      size_t e, f;
    };
    std::vector<Join> joins;
    // Ends in buckets of d_max.
    const double cs = opt_.d_max_mm;
    geo::BucketGrid<> bk({g_.x0, g_.y0}, cs, int(g_.nx * g_.cell / cs) + 2, int(g_.ny * g_.cell / cs) + 2);
    for (size_t e = 0; e < 2 * n; ++e)
      if (lines_[e / 2].pts.size() >= 2) bk.add(uint32_t(e), end_pt(e));
    for (size_t e = 0; e < 2 * n; ++e) {
      if (lines_[e / 2].pts.size() < 2) continue;
      const StopReason why = e % 2 ? lines_[e / 2].stop_back : lines_[e / 2].stop_front;
      if (why != StopReason::TooClose) continue;
      const Vec2d p = end_pt(e), oe = out_dir(e);
      const double r = sp_.d_sep(p);
      bk.visit({p.x - r, p.y - r}, {p.x + r, p.y + r}, [&](uint32_t id) {
        const size_t f = id;
        if (f / 2 == e / 2 || f < e) return;
        const Vec2d q = end_pt(f);
        const Vec2d gap = q - p;
        const double d = norm(gap);
        if (d > r || d < 1e-6) return;
        const Vec2d u = gap * (1 / d), of = out_dir(f);
        if (dot(oe, u) < cos_tol || dot(of, u * -1.0) < cos_tol) return;
        joins.push_back({d, e, f});
      });
    }
    if (joins.empty()) return;
    std::sort(joins.begin(), joins.end(), [](const Join& a, const Join& b) { return a.d < b.d; });
    std::vector<size_t> parent(n);
    for (size_t i = 0; i < n; ++i) parent[i] = i;
    auto find = [&](size_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
    std::vector<long> partner(2 * n, -1);
    for (const Join& j : joins) {
      if (partner[j.e] >= 0 || partner[j.f] >= 0) continue;
      if (find(j.e / 2) == find(j.f / 2)) continue;
      // The gap must be clear of every other line.
      const Vec2d a = end_pt(j.e), b = end_pt(j.f);
      bool clear = true;
      const int steps = std::max(1, int(std::ceil(norm(b - a) / opt_.step_mm)));
      for (int k = 1; k < steps && clear; ++k) {
        const Vec2d m = a + (b - a) * (double(k) / steps);
        const double ratio = std::min(lines_[j.e / 2].test_ratio, lines_[j.f / 2].test_ratio);
        clear = !index_.any_within_except(m, ratio * sp_.d_sep(m), int(j.e / 2), int(j.f / 2));
      }
      if (!clear) continue;
      partner[j.e] = long(j.f);
      partner[j.f] = long(j.e);
      parent[find(j.e / 2)] = find(j.f / 2);
    }
    // Rebuild the chains as single lines.
    std::vector<Streamline> out;
    for (const std::vector<size_t>& chain : detail::chains_of(n, partner)) {
      Streamline merged;
      for (size_t j = 0; j < chain.size(); ++j) {
        const size_t enter = chain[j];
        Streamline& l = lines_[enter / 2];
        if (j == 0) {
          merged = l;  // keeps seed kind, order, stop reasons of the first piece
          merged.pts.clear();
          merged.stop_front = enter % 2 == 0 ? l.stop_front : l.stop_back;
        } else {
          // The joined line keeps the smallest d_test of its pieces, and the
          // latest creation order (every line made after it kept its own
          // d_test from all of its pieces).
          merged.test_ratio = std::min(merged.test_ratio, l.test_ratio);
          merged.order = std::max(merged.order, l.order);
          if (l.seed == SeedKind::Carried) merged.seed = SeedKind::Carried;
          st_.healed++;
        }
        if (enter % 2 == 0) merged.pts.insert(merged.pts.end(), l.pts.begin(), l.pts.end());
        else merged.pts.insert(merged.pts.end(), l.pts.rbegin(), l.pts.rend());
        const size_t exit = enter ^ 1;
        merged.stop_back = exit % 2 ? l.stop_back : l.stop_front;
      }
      // Carried points of a merged line: not tracked per piece; 0 = none.
      if (merged.seed == SeedKind::Carried) { merged.front_new = 0; merged.carried_points = 0; }
      out.push_back(std::move(merged));
    }
    lines_ = std::move(out);
  }

  std::vector<Streamline> run(std::vector<Streamline> carried, const std::vector<Vec2d>& boundary_seeds) {
    // Carried lines first: in the index before any is elongated.
    const int base = int(lines_.size());
    for (size_t k = 0; k < carried.size(); ++k)
      for (size_t j = 0; j < carried[k].pts.size(); ++j)
        index_.add(carried[k].pts[j], base + int(k), tangent_at(carried[k].pts, j));
    for (size_t k = 0; k < carried.size(); ++k) {
      Streamline c = std::move(carried[k]);
      c.seed = SeedKind::Carried;
      const size_t old = c.pts.size();
      if (opt_.fixed_tag == 0 || c.tag != opt_.fixed_tag) elongate(c, base + int(k));
      const int id = int(lines_.size());
      for (size_t j = 0; j < c.pts.size(); ++j)
        if (j < c.front_new || j >= c.front_new + old) index_.add(c.pts[j], id, tangent_at(c.pts, j));
      c.order = id;
      st_.stops[int(c.stop_front)]++;
      st_.stops[int(c.stop_back)]++;
      st_.carried++;
      lines_.push_back(std::move(c));
      if (opt_.seed_beside_carried) queue_.push_back(size_t(id));
    }
    drain();
    for (const Vec2d& s : boundary_seeds) {
      if (seed_ok(s) && grow(s, SeedKind::BoundarySeed, opt_.d_test_ratio)) drain();
    }
    const double pitch = 0.5 * opt_.d_max_mm;
    const int step = std::max(1, int(std::round(pitch / g_.cell)));
    // Only where the distance raster says no line is within d_sep (or beyond
    // its reach) can a grid seed be valid: the exact test runs there only.
    update_dist();
    for (int y = step / 2; opt_.grid_seeds && y < g_.ny; y += step)
      for (int x = step / 2; x < g_.nx; x += step) {
        const size_t c = g_.index(x, y);
        if (!dom_[c]) continue;
        const Vec2d s = g_.center(x, y);
        if (double(dist_of(dist_[c])) < std::min(0.999 * sp_.d_sep(s), radius_)) continue;
        if (seed_ok(s) && grow(s, SeedKind::GridSeed, opt_.d_test_ratio)) {
          drain();
          update_dist();
        }
      }
    if (opt_.gap_fill) gap_fill();
    if (opt_.heal_tracks) heal_tracks();
    st_.lines = lines_.size();
    return std::move(lines_);
  }

 private:
  const BidirectionalField& B_;
  const SpacingField& sp_;
  const std::vector<uint8_t>& dom_;
  const StreamlineOptions& opt_;
  StreamlineStats& st_;
  const std::vector<uint8_t>* short_fill_;  // StreamlineInput::short_fill_cells
  const geo::RasterGrid& g_;
  PointIndex index_;
  std::vector<Streamline> lines_;
  std::deque<size_t> queue_;
};

}  // namespace

std::vector<Streamline> place_streamlines_seeded(const BidirectionalField& B, const SpacingField& spacing,
                                                 const std::vector<uint8_t>& domain, StreamlineInput in,
                                                 const StreamlineOptions& opt, StreamlineStats* stats) {
  StreamlineStats local;
  StreamlineStats& st = stats ? *stats : local;
  Placer placer(B, spacing, domain, opt, st, in.short_fill_cells);
  return placer.run(std::move(in.carried), in.boundary_seeds);
}

std::vector<Streamline> place_streamlines(const BidirectionalField& B, const SpacingField& spacing,
                                          const std::vector<uint8_t>& domain, std::vector<Streamline> carried,
                                          const StreamlineOptions& opt, StreamlineStats* stats) {
  StreamlineInput in;
  in.carried = std::move(carried);
  return place_streamlines_seeded(B, spacing, domain, std::move(in), opt, stats);
}

std::vector<float> distance_to_lines(const geo::RasterGrid& g, const std::vector<Streamline>& lines, double radius_mm) {
  std::vector<double> d2(g.size(), std::numeric_limits<double>::infinity());
  for (const auto& l : lines) stamp(g, d2, l.pts, radius_mm);
  std::vector<float> dist(g.size());
  for (size_t c = 0; c < d2.size(); ++c) dist[c] = dist_of(d2[c]);
  return dist;
}

}  // namespace curvy
