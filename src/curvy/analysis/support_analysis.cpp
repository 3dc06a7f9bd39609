#include "curvy/analysis/support_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>

#include "curvy/geometry/crossing.hpp"
#include "curvy/geometry/segment_grid.hpp"

namespace curvy {

namespace {
using geo::SegmentGrid;

/// Grid cell edge (mm): about two extrusion widths, so a contact query touches few cells.
constexpr double kCellMm = 1.0;
/// Contact pieces closer than this (mm) along a path are one piece; shorter gaps are no span.
constexpr double kMergeTolMm = 1e-6;
/// Layers closer in Z than this (mm) are at the same height.
constexpr double kZTolMm = 1e-6;
/// Paths touch when they overlap by more than this (mm): centrelines closer than
/// (w_a + w_b)/2 − kContactTolMm. Two paths exactly at the contact distance, as slicers
/// often print them (side by side, or a path ending on another's edge), then do not touch
/// whatever the round-off of their coordinates (a 1e-14 mm shift, a G91 copy of the file).
/// Where they do touch, the contact is the full capsule interval.
constexpr double kContactTolMm = 1e-6;
/// Segments shorter than this (mm, a ninth of a bead) come only from G-code that cuts its
/// lines into crumbs. Consecutive ones of a path that stay within kRunTolMm (half of the
/// 0.001 mm resolution of 3-decimal G-code) of one line are one straight *run* for the
/// grids: a line cut into a million pieces then costs about as much as one line, not the
/// square of its pieces. Longer segments are never merged, so the figures of every
/// slicer's normal output stay exactly as they were.
constexpr double kShortSegmentMm = 0.05;
constexpr double kRunTolMm = 5e-4;
/// The carry window keeps at most carry_window_mm / kThinnestLayerMm + 1 layers below the
/// newest (66 at the default 0.45 mm), so memory and time stay bounded when thousands of
/// layers lie within it. No FFF printer lays layers this thin (the finest are 0.025 mm):
/// in real files every layer within the window is kept. Support layers beyond that count
/// are not measured, and the object layers above them are counted
/// (SupportAnalysis::layers_beyond_window), never silently.
constexpr double kThinnestLayerMm = 0.007;
constexpr size_t kMaxWindowLayersCap = 4096;  ///< whatever carry_window_mm a user sets
size_t max_window_layers(double carry_window_mm) {
  const double n = std::ceil(std::max(0.0, carry_window_mm) / kThinnestLayerMm - 1e-9) + 1;
  return n < double(kMaxWindowLayersCap) ? std::max<size_t>(2, static_cast<size_t>(n)) : kMaxWindowLayersCap;
}
/// A contact with a run is taken piece by piece, as the file has it, when at most this
/// many of its segments lie in reach: the crossing angle is then that of the segment
/// touching longest, exactly as without runs. Beyond (a line cut into crumbs), the run.
constexpr uint32_t kMaxPiecesPerContact = 16;

/// A piece of an object path, in arc length, that touches support or the object below.
struct Contact {
  double s = 0, e = 0;
  bool support = false;
  uint32_t object_seg = 0;  ///< segment of the object path (layer index)
  Vec2d support_dir;        ///< direction of the support run touching it (support contacts only)
};

/// Consecutive segments first..last of one path that lie on one straight line a–b.
struct Run {
  Vec2d a, b;
  double width_mm = 0;
  uint32_t path = 0, first = 0, last = 0;
};

/// Directions from a run's start that keep every vertex so far within tol of the line:
/// an interval of angles around the first segment's direction (the "sleeve" of
/// polyline simplification), empty when lo > hi.
struct Wedge {
  double lo = -kPi, hi = kPi;
  /// Narrows to the directions that pass within tol of p (offset d from the start).
  void add(Vec2d d, Vec2d ref, double tol) {
    const double dist = norm(d);
    if (dist <= tol) return;
    const double ang = std::atan2(ref.x * d.y - ref.y * d.x, ref.x * d.x + ref.y * d.y);
    const double half = std::asin(tol / dist);
    lo = std::max(lo, ang - half);
    hi = std::min(hi, ang + half);
  }
  bool holds(Vec2d d, Vec2d ref) const {
    const double ang = std::atan2(ref.x * d.y - ref.y * d.x, ref.x * d.x + ref.y * d.y);
    return ang >= lo && ang <= hi;
  }
};

/// The straight runs of the paths with one role in L (each segment in exactly one run).
std::vector<Run> make_runs(const LayerPaths& L, PathRole role) {
  std::vector<Run> runs;
  for (uint32_t pi = 0; pi < L.paths.size(); ++pi) {
    const LayerPath& p = L.paths[pi];
    if (p.role != role) continue;
    const uint32_t end = p.first_segment + p.segment_count;
    for (uint32_t k = p.first_segment; k < end;) {
      const PathSegment& s0 = L.segments[k];
      Run r{s0.a, s0.b, s0.width_mm, pi, k, k};
      const Vec2d ref = s0.b - s0.a;
      const double ref_len = norm(ref);
      Wedge w;
      w.add(ref, ref, kRunTolMm);
      double reach = ref_len;  // projection of the run's end on ref, from its start
      uint32_t n = k + 1;
      for (; ref_len < kShortSegmentMm && n < end; ++n) {
        const PathSegment& t = L.segments[n];
        const Vec2d d = t.b - r.a;
        const double proj = dot(d, ref) / ref_len;
        if (norm(t.b - t.a) >= kShortSegmentMm || t.width_mm != r.width_mm || norm(t.a - r.b) > kRunTolMm ||
            proj <= reach || !w.holds(d, ref))
          break;
        w.add(d, ref, kRunTolMm);  // the new end's own sleeve
        reach = proj;
        r.b = t.b;
        r.last = n;
      }
      runs.push_back(r);
      k = n;
    }
  }
  return runs;
}

/// The straight runs of one layer with one role, on a grid, and their widest width.
struct RoleGrid {
  std::vector<Run> runs;
  std::unique_ptr<SegmentGrid> grid;
  double max_width = 0;
  const PathSegment* segs = nullptr;  ///< the layer's segments (runs index them)
};

RoleGrid make_grid(const LayerPaths& L, PathRole role) {
  RoleGrid g;
  g.segs = L.segments.data();
  g.runs = make_runs(L, role);
  std::vector<uint32_t> ids(g.runs.size());
  for (uint32_t i = 0; i < ids.size(); ++i) {
    ids[i] = i;
    g.max_width = std::max(g.max_width, g.runs[i].width_mm);
  }
  g.grid = std::make_unique<SegmentGrid>(g.runs, std::move(ids), kCellMm);
  return g;
}

/// Raw samples of one layer, summarised at the end.
struct LayerRaw {
  std::vector<double> spans, spacing, angles;
  std::vector<double> angles_perimeter, angles_infill;  ///< the same angles by the object path's part
  double contact_mm = 0;
  double widest_gap_mm = 0;  ///< widest_gap_of
  Vec2d widest_gap_at{0, 0};
  UnsupportedLength perimeter, infill;  ///< sums; fraction set when summarised
  std::vector<int> carried_by;  ///< support layers whose contacts were measured
};

/// Pieces of `path` (segments of L) within contact distance of the runs in `other`.
void collect_contacts(const LayerPaths& L, const LayerPath& path, const std::vector<double>& offset,
                      const RoleGrid& other, bool support, double overlap, std::vector<Contact>& out) {
  if (other.grid->empty()) return;
  for (uint32_t k = 0; k < path.segment_count; ++k) {
    const uint32_t sid = path.first_segment + k;
    const PathSegment& s = L.segments[sid];
    const double len = norm(s.b - s.a);
    auto touch = [&](Vec2d a, Vec2d b, double r) {
      const auto iv = geo::capsule_interval(s.a, s.b, a, b, r);
      if (!iv || geo::segment_distance(s.a, s.b, a, b) > r - kContactTolMm) return;
      out.push_back({offset[k] + iv->t0 * len, offset[k] + iv->t1 * len, support, sid, b - a});
    };
    other.grid->visit(s.a, s.b, (s.width_mm + other.max_width) / 2, [&](uint32_t id) {
      const Run& t = other.runs[id];
      const double r = (s.width_mm + t.width_mm) / 2 - overlap;
      if (r <= kContactTolMm) return;
      if (t.first == t.last) return touch(t.a, t.b, r);
      // The run's segments in reach of s: those overlapping s's shadow on the run, widened by r.
      const Vec2d u = (t.b - t.a) * (1 / norm(t.b - t.a));
      auto along = [&](Vec2d q) { return dot(q - t.a, u); };
      const double x0 = std::min(along(s.a), along(s.b)) - r, x1 = std::max(along(s.a), along(s.b)) + r;
      uint32_t lo = t.first, hi = t.last;
      while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (along(other.segs[mid].b) < x0) lo = mid + 1;
        else hi = mid;
      }
      uint32_t end = lo;
      while (end <= t.last && end - lo <= kMaxPiecesPerContact && along(other.segs[end].a) <= x1) ++end;
      if (end - lo > kMaxPiecesPerContact) return touch(t.a, t.b, r);
      for (uint32_t q = lo; q < end; ++q) touch(other.segs[q].a, other.segs[q].b, r);
    });
  }
}

/// Union of contact pieces sorted by start; each merged piece keeps whether its first and
/// last point come from support.
struct Piece {
  double s, e;
  bool start_support, end_support;
};
std::vector<Piece> merge(std::vector<Contact>& cs) {
  std::sort(cs.begin(), cs.end(), [](const Contact& a, const Contact& b) { return a.s < b.s; });
  std::vector<Piece> out;
  for (const Contact& c : cs) {
    // Ends within kMergeTolMm are one end: it rests on support if either contact does.
    if (out.empty() || c.s > out.back().e + kMergeTolMm) {
      out.push_back({c.s, c.e, c.support, c.support});
    } else if (c.e > out.back().e + kMergeTolMm) {
      out.back().e = c.e;
      out.back().end_support = c.support;
    } else if (c.e >= out.back().e - kMergeTolMm) {
      out.back().e = std::max(out.back().e, c.e);
      out.back().end_support = out.back().end_support || c.support;
    }
    if (std::abs(c.s - out.back().s) <= kMergeTolMm && c.support) out.back().start_support = true;
  }
  return out;
}

/// Spans of one path from its merged contacts (see analyze_supports for the rule). Returns
/// their unsupported length: the points farther than d_max/2 from the nearer span end that
/// rests on something (a contact piece; a path's open end rests on nothing).
double spans_of(const std::vector<Piece>& ps, double total, bool closed, double d_max, std::vector<double>& spans) {
  if (ps.empty()) {
    spans.push_back(total);
    return total;  // touches nothing: every point is unsupported
  }
  double unsupported = 0;
  auto gap = [&](double from, double to, bool left_support, bool right_support, int resting_ends) {
    if (to - from > kMergeTolMm && (left_support || right_support)) {
      spans.push_back(to - from);
      unsupported += std::max(0.0, to - from - resting_ends * d_max / 2);
    }
  };
  for (size_t i = 0; i + 1 < ps.size(); ++i)
    gap(ps[i].e, ps[i + 1].s, ps[i].end_support, ps[i + 1].start_support, 2);
  if (closed) {
    gap(ps.back().e, total + ps.front().s, ps.back().end_support, ps.front().start_support, 2);
  } else {
    gap(0, ps.front().s, false, ps.front().start_support, 1);
    gap(ps.back().e, total, ps.back().end_support, false, 1);
  }
  return unsupported;
}

/// Crossings: connected pieces of support contact along the object path, judged as the
/// grazing cut judges them (geo::group_crossings).
void crossings_of(std::vector<Contact>& sup, const LayerPaths& L, LayerRaw& raw) {
  std::sort(sup.begin(), sup.end(), [](const Contact& a, const Contact& b) { return a.s < b.s; });
  std::vector<geo::CrossingTouch> ts;
  ts.reserve(sup.size());
  for (const Contact& c : sup) {
    const PathSegment& o = L.segments[c.object_seg];
    ts.push_back({c.s, c.e, c.s, c.e, geo::acute_angle_deg(o.b - o.a, c.support_dir)});
  }
  std::vector<geo::Crossing> crossings;
  geo::group_crossings(ts, crossings);
  for (const geo::Crossing& c : crossings) {
    raw.angles.push_back(c.angle_deg);
    raw.contact_mm += c.s1 - c.s0;
  }
}

/// The widest gap under an object path: twice the largest distance from a point of it
/// (every kGapStepMm) that neither rests on support nor on the object below, to what
/// carries it: the nearest support centreline below, or the edge of the object's bead
/// below where nearer. Points with no support within kGapReach·d_max, or not enclosed
/// by support and object (a bridge, an overhang the slicer left bare, the support's rim),
/// are not counted; the spans measure those. The figure `--stats` reports over E^i_free
/// (which lies within S^i), here on the G-code.
constexpr double kGapStepMm = 0.2, kGapReach = 2.0;
constexpr int kGapRays = 8, kGapOpenRays = 2;

/// Whether q lies within the support's footprint: all but kGapOpenRays of kGapRays rays
/// from it meet a support or object-below bead within `reach` (two may run out between
/// two parallel lines, both ways; at the rim of the support, or on an overhang no
/// support was made for, half of them leave into the open).
bool enclosed(Vec2d q, double reach, const std::vector<const RoleGrid*>& below, const RoleGrid* bg) {
  int open = 0;
  for (int k = 0; k < kGapRays; ++k) {
    const double a = 2 * kPi * k / kGapRays;
    const Vec2d end = q + Vec2d{std::cos(a), std::sin(a)} * reach;
    bool hit = false;
    auto test = [&](const RoleGrid& g) {
      g.grid->visit(q, end, g.max_width / 2, [&](uint32_t id) {
        const Run& r = g.runs[id];
        hit = geo::segment_distance(q, end, r.a, r.b) <= r.width_mm / 2;
        return hit;
      });
    };
    for (const RoleGrid* g : below)
      if (!hit) test(*g);
    if (!hit && bg) test(*bg);
    if (!hit && ++open > kGapOpenRays) return false;
  }
  return true;
}
void widest_gap_of(const LayerPaths& L, const LayerPath& p, const std::vector<double>& offset, const std::vector<Piece>& pieces,
                   const std::vector<const RoleGrid*>& below, const RoleGrid* bg, double d_max, LayerRaw& raw) {
  const double reach = kGapReach * d_max;
  size_t pi = 0;
  for (uint32_t k = 0; k < p.segment_count; ++k) {
    const PathSegment& s = L.segments[p.first_segment + k];
    const double len = offset[k + 1] - offset[k];
    const int n = std::max(1, int(std::ceil(len / kGapStepMm)));
    for (int m = 0; m < n; ++m) {
      const double t = offset[k] + len * (m + 0.5) / n;
      while (pi < pieces.size() && pieces[pi].e < t) ++pi;
      if (pi < pieces.size() && pieces[pi].s <= t) continue;  // on a contact (support or object below)
      const Vec2d q = s.a + (s.b - s.a) * ((m + 0.5) / n);
      double best = reach;
      for (const RoleGrid* g : below)
        g->grid->visit(q, q, best, [&](uint32_t id) {
          const Run& r = g->runs[id];
          best = std::min(best, geo::segment_distance(q, q, r.a, r.b));
        });
      if (best >= reach) continue;
      // The object below carries it where nearer: to its bead's edge (half a width out).
      if (bg)
        bg->grid->visit(q, q, best + bg->max_width / 2, [&](uint32_t id) {
          const Run& r = bg->runs[id];
          best = std::min(best, std::max(0.0, geo::segment_distance(q, q, r.a, r.b) - r.width_mm / 2));
        });
      if (2 * best > raw.widest_gap_mm && enclosed(q, reach, below, bg)) {
        raw.widest_gap_mm = 2 * best;
        raw.widest_gap_at = q;
      }
    }
  }
}

/// Spans and crossings of object layer L over the support layers below it (the grids of
/// their support runs; bg: the object runs of the object layer below, or null).
void measure_carried(const LayerPaths& L, const std::vector<const RoleGrid*>& below, const RoleGrid* bg,
                     double d_max, double overlap, LayerRaw& raw) {
  // Carried by the first layer alone, an object layer lies on the bed's own layer: what
  // overhangs there no support could be made for (it would lie under the bed), so its
  // gaps are not the support's.
  const bool gaps = !(raw.carried_by.size() == 1 && raw.carried_by.front() == 0);
  std::vector<double> offset;
  std::vector<Contact> all, sup;
  for (const LayerPath& p : L.paths) {
    if (p.role != PathRole::Object) continue;
    offset.assign(p.segment_count + 1, 0);
    for (uint32_t k = 0; k < p.segment_count; ++k) {
      const PathSegment& s = L.segments[p.first_segment + k];
      offset[k + 1] = offset[k] + norm(s.b - s.a);
    }
    sup.clear();
    for (const RoleGrid* c : below) collect_contacts(L, p, offset, *c, true, overlap, sup);
    all = sup;
    if (bg) collect_contacts(L, p, offset, *bg, false, overlap, all);
    const size_t spans_before = raw.spans.size();
    const double contact_before = raw.contact_mm;
    const std::vector<Piece> pieces = merge(all);
    const double unsupported = spans_of(pieces, offset.back(), p.closed, d_max, raw.spans);
    if (!sup.empty() && gaps) widest_gap_of(L, p, offset, pieces, below, bg, d_max, raw);
    const size_t angles_before = raw.angles.size();
    crossings_of(sup, L, raw);
    const ObjectPart part = classify_object_part(p.type);
    if (part == ObjectPart::Other) continue;
    auto& angles = part == ObjectPart::Perimeter ? raw.angles_perimeter : raw.angles_infill;
    angles.insert(angles.end(), raw.angles.begin() + long(angles_before), raw.angles.end());
    UnsupportedLength& acc = part == ObjectPart::Perimeter ? raw.perimeter : raw.infill;
    acc.over_support_mm += raw.contact_mm - contact_before;
    for (size_t i = spans_before; i < raw.spans.size(); ++i) acc.over_support_mm += raw.spans[i];
    acc.unsupported_mm += unsupported;
  }
}

/// Length of support centreline of L within (w_s + w_o)/2 − tol of L's object paths.
double inside_object(const LayerPaths& L, const RoleGrid& og, double tol) {
  if (og.grid->empty()) return 0;
  double total = 0;
  std::vector<geo::ParamInterval> ivs;
  for (const PathSegment& s : L.segments) {
    if (L.paths[s.path].role != PathRole::Support) continue;
    ivs.clear();
    og.grid->visit(s.a, s.b, (s.width_mm + og.max_width) / 2 - tol, [&](uint32_t id) {
      const Run& t = og.runs[id];
      if (auto iv = geo::capsule_interval(s.a, s.b, t.a, t.b, (s.width_mm + t.width_mm) / 2 - tol))
        ivs.push_back(*iv);
    });
    std::sort(ivs.begin(), ivs.end(), [](auto& a, auto& b) { return a.t0 < b.t0; });
    double covered = 0, cur0 = -1, cur1 = -1;
    for (const auto& iv : ivs) {
      if (iv.t0 > cur1) {
        covered += std::max(0.0, cur1 - cur0);
        cur0 = iv.t0;
        cur1 = iv.t1;
      } else {
        cur1 = std::max(cur1, iv.t1);
      }
    }
    covered += std::max(0.0, cur1 - cur0);
    total += covered * norm(s.b - s.a);
  }
  return total;
}

/// True when support segments i and j of L are the same or neighbours on one path.
bool path_neighbours(const LayerPaths& L, uint32_t i, uint32_t j) {
  if (i == j) return true;
  if (L.segments[i].path != L.segments[j].path) return false;
  if (i + 1 == j || j + 1 == i) return true;
  const LayerPath& p = L.paths[L.segments[i].path];
  const uint32_t first = p.first_segment, last = p.first_segment + p.segment_count - 1;
  return p.closed && ((i == first && j == last) || (i == last && j == first));
}

/// Where the ray from o along dir (hitting run r of L's support at p) meets a segment of
/// r other than `self` and its neighbours: the segment's own hit, as without runs; nullopt if none.
std::optional<double> hit_on_run(const LayerPaths& L, const Run& r, uint32_t self, Vec2d o, Vec2d dir, Vec2d p) {
  auto own = [&](uint32_t k) -> std::optional<double> {
    if (path_neighbours(L, self, k)) return std::nullopt;
    const auto t = geo::ray_hit(o, dir, L.segments[k].a, L.segments[k].b, kContactTolMm);
    if (t && *t > kContactTolMm) return t;
    return std::nullopt;
  };
  if (r.first == r.last) return own(r.first);
  if (self >= r.first && self <= r.last) return std::nullopt;  // its own straight line
  const Vec2d u = r.b - r.a;
  const double lu = norm(u);
  auto along = [&](Vec2d q) { return dot(q - r.a, u) / lu; };
  const double x = along(p);
  // The segment whose end projects first at or beyond x, and its neighbours on the run.
  uint32_t lo = r.first, hi = r.last;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (along(L.segments[mid].b) < x) lo = mid + 1;
    else hi = mid;
  }
  std::optional<double> best;
  for (uint32_t k = lo > r.first ? lo - 1 : lo; k <= std::min(r.last, lo + 1); ++k)
    if (const auto t = own(k); t && (!best || *t < *best)) best = t;
  return best;
}

/// Nearest crossing of the ray from `o` along `dir` with a support segment of L other than
/// `self` and its neighbours, up to max_mm; walks the ray a cell at a time.
double nearest_across(const LayerPaths& L, const RoleGrid& sg, uint32_t self, Vec2d o, Vec2d dir, double max_mm) {
  double best = std::numeric_limits<double>::infinity();
  // A cell of the grid at a time: on a hostile layer whose extent makes the cells huge
  // (a 1e35 mm line), one visit, not max_mm / kCellMm of the same cell.
  const double step = std::max(kCellMm, sg.grid->cell_mm());
  for (double from = 0; from < max_mm && best > from; from += step) {
    const double to = std::min(max_mm, from + step);
    sg.grid->visit(o + dir * from, o + dir * to, 0, [&](uint32_t id) {
      const Run& r = sg.runs[id];
      // A segment through the sample point itself (t ~ 0) is not across from it.
      const auto t = geo::ray_hit(o, dir, r.a, r.b, kContactTolMm);
      if (!t || (r.first == r.last && *t <= kContactTolMm)) return;
      const auto exact = hit_on_run(L, r, self, o, dir, o + dir * *t);
      if (exact && *exact < best) best = *exact;
    });
  }
  return best <= max_mm ? best : -1;
}

void spacing_of(const LayerPaths& L, const RoleGrid& sg, const SupportAnalysisOptions& opt, LayerRaw& raw) {
  const double cap = double(std::max<size_t>(1, std::min<size_t>(opt.spacing_max_samples_per_segment, 1u << 20)));
  auto steps_of = [&](double len) { return std::min(cap, std::max(1.0, std::ceil(len / opt.spacing_step_mm - 1e-9))); };
  // The layer's samples: beyond spacing_max_samples_per_layer, every segment gets the same share fewer.
  double total = 0;
  for (const PathSegment& s : L.segments)
    if (L.paths[s.path].role == PathRole::Support && norm(s.b - s.a) > 0) total += steps_of(norm(s.b - s.a));
  const double layer_cap = double(std::max<size_t>(1, opt.spacing_max_samples_per_layer));
  const double share = total > layer_cap ? layer_cap / total : 1.0;
  for (uint32_t i = 0; i < L.segments.size(); ++i) {
    const PathSegment& s = L.segments[i];
    if (L.paths[s.path].role != PathRole::Support) continue;
    const double len = norm(s.b - s.a);
    if (len <= 0) continue;
    const Vec2d u = (s.b - s.a) * (1 / len), n{-u.y, u.x};
    // A length that is a whole number of steps gives that many samples, also when
    // round-off makes it a hair longer.
    // At most spacing_max_samples_per_segment samples: a 1e49 mm line (hostile G-code)
    // stays bounded and defined.
    const double steps = share < 1 ? std::floor(steps_of(len) * share) : steps_of(len);
    const int count = steps > 1 ? static_cast<int>(steps) : 1;
    for (int k = 0; k < count; ++k) {
      const Vec2d p = s.a + (s.b - s.a) * ((k + 0.5) / count);
      // A neighbour at exactly spacing_max (PrusaSlicer's 10 mm outline offsets) counts.
      const double reach = opt.spacing_max_mm + kContactTolMm;
      const double d1 = nearest_across(L, sg, i, p, n, reach);
      const double d2 = nearest_across(L, sg, i, p, n * -1, reach);
      const double d = d1 < 0 ? d2 : (d2 < 0 ? d1 : std::min(d1, d2));
      if (d >= 0) raw.spacing.push_back(d);
    }
  }
}

AngleFigures angle_figures(const std::vector<double>& angles, double bin_deg) {
  AngleFigures a;
  const size_t bins = std::max<size_t>(1, static_cast<size_t>(std::ceil(90.0 / bin_deg - 1e-9)));
  a.histogram.assign(bins, 0);
  a.count = angles.size();
  double sum = 0;
  for (double v : angles) {
    sum += v;
    a.histogram[std::min(bins - 1, static_cast<size_t>(v / bin_deg))]++;
  }
  a.mean_deg = angles.empty() ? 0 : sum / double(angles.size());
  const size_t steep = static_cast<size_t>(std::count_if(angles.begin(), angles.end(), [](double v) { return v >= geo::kSteepCrossingDeg; }));
  a.at_least_30_fraction = angles.empty() ? 0 : double(steep) / double(angles.size());
  return a;
}

UnsupportedLength with_fraction(UnsupportedLength u) {
  u.fraction = u.over_support_mm > 0 ? std::min(1.0, u.unsupported_mm / u.over_support_mm) : 0;
  return u;
}

void add_to(UnsupportedLength& sum, const UnsupportedLength& u) {
  sum.over_support_mm += u.over_support_mm;
  sum.unsupported_mm += u.unsupported_mm;
}

SpanFigures span_figures(const std::vector<double>& spans, double contact_mm, double d_max,
                         const UnsupportedLength& perimeter, const UnsupportedLength& infill) {
  SpanFigures f;
  f.perimeter = with_fraction(perimeter);
  f.infill = with_fraction(infill);
  f.spans = summarize(spans);
  for (double s : spans)
    if (s > d_max) {
      ++f.over_d_max;
      f.over_d_max_length_mm += s;
    }
  f.over_d_max_fraction = spans.empty() ? 0 : double(f.over_d_max) / double(spans.size());
  f.contact_length_mm = contact_mm;
  return f;
}

void fill_amounts(const LayerPaths& L, double short_mm, SupportLayerFigures& f) {
  f.time_s = L.time_s;
  for (const LayerPath& p : L.paths) {
    if (p.role == PathRole::Object) f.object_length_mm += p.length_mm;
    if (p.role != PathRole::Support) continue;
    f.support_length_mm += p.length_mm;
    f.support_filament_mm += p.filament_mm;
    if (p.type == "Support material interface") f.interface_length_mm += p.length_mm;
    ++f.support_paths;
    if (p.length_mm < short_mm) {
      ++f.short_support_paths;
      f.short_support_length_mm += p.length_mm;
    }
    if (p.after_travel) {
      ++f.support_travels;
      f.support_travel_mm += p.travel_mm;
    }
    f.support_time_s += p.time_s;
    f.support_travel_time_s += p.travel_time_s;
    // Turning along the path: the angle between consecutive moves (moves shorter than a
    // micrometre have no direction and are skipped).
    Vec2d prev{0, 0};
    bool have = false;
    for (uint32_t k = p.first_segment; k < p.first_segment + p.segment_count; ++k) {
      const Vec2d d = L.segments[k].b - L.segments[k].a;
      const double len = norm(d);
      if (len < 1e-3) continue;
      const Vec2d u = d * (1 / len);
      if (have) {
        const double turn = rad_to_deg(std::acos(std::clamp(dot(prev, u), -1.0, 1.0)));
        f.support_turning_deg += turn;
        if (turn >= kSupportCornerDeg) ++f.support_corners;
      }
      prev = u;
      have = true;
    }
  }
}

void add_amounts(const SupportLayerFigures& f, SupportLayerFigures& t) {
  t.support_length_mm += f.support_length_mm;
  t.support_filament_mm += f.support_filament_mm;
  t.interface_length_mm += f.interface_length_mm;
  t.support_paths += f.support_paths;
  t.short_support_paths += f.short_support_paths;
  t.short_support_length_mm += f.short_support_length_mm;
  t.support_travels += f.support_travels;
  t.support_travel_mm += f.support_travel_mm;
  t.support_time_s += f.support_time_s;
  t.support_travel_time_s += f.support_travel_time_s;
  t.support_corners += f.support_corners;
  t.support_turning_deg += f.support_turning_deg;
}
}  // namespace

LengthSummary summarize(std::vector<double> v) {
  LengthSummary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.total += x;
  s.mean = s.total / double(v.size());
  s.min = v.front();
  s.max = v.back();
  auto pct = [&v](double q) {
    const double r = q * double(v.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(r));
    const double f = r - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  s.p5 = pct(0.05);
  s.p50 = pct(0.5);
  s.p95 = pct(0.95);
  return s;
}

/// A layer kept for the layers above it: its support and object runs on grids.
struct KeptLayer {
  double z = 0;
  bool has_sup = false, has_obj = false;
  std::vector<PathSegment> segments;  ///< the layer's (RoleGrid::segs points into it)
  RoleGrid sup, obj;
};

struct SupportAnalyzer::Impl {
  SupportAnalysisOptions opt;
  SupportAnalysis a;
  std::deque<KeptLayer> window;  ///< the latest layers, oldest first
  std::vector<double> all_spans, all_spacing, all_angles, all_angles_perimeter, all_angles_infill;
  double all_contact = 0;
  UnsupportedLength all_perimeter, all_infill;
  size_t next_layer = 0;
  size_t max_window = 64;
  /// Z of the newest support layer dropped from a full window (NaN: none).
  double dropped_support_z = std::numeric_limits<double>::quiet_NaN();

  void add(LayerPaths&& L);
};

/// One layer, in file order (analyze_supports explains the figures). The layers below
/// that matter are those in the window: searched downwards, up to the first one that
/// lies farther below than carry_window_mm or above this layer (in files whose layer Z
/// rises, as every slicer's does, that is every layer in the window).
void SupportAnalyzer::Impl::add(LayerPaths&& L) {
  const size_t l = next_layer++;
  KeptLayer k;
  k.z = L.z_mm;
  k.sup = make_grid(L, PathRole::Support);
  k.obj = make_grid(L, PathRole::Object);
  k.has_sup = !k.sup.grid->empty();
  k.has_obj = !k.obj.grid->empty();
  // The window: the layers below within reach, newest first; drop the rest for good.
  size_t reach = 0;  // window[size - reach .. size) are within reach
  while (reach < window.size()) {
    const KeptLayer& j = window[window.size() - 1 - reach];
    if (L.z_mm - j.z > opt.carry_window_mm + kZTolMm || j.z > L.z_mm + kZTolMm) break;
    ++reach;
  }
  window.erase(window.begin(), window.end() - static_cast<long>(reach));
  LayerRaw raw;
  if (k.has_obj) {
    std::vector<const RoleGrid*> below;
    const RoleGrid* bg = nullptr;
    for (size_t i = window.size(); i-- > 0;) {
      const KeptLayer& j = window[i];
      if (j.z >= L.z_mm - kZTolMm) continue;
      if (j.has_sup) {
        below.push_back(&j.sup);
        raw.carried_by.push_back(static_cast<int>(l - (window.size() - i)));
      }
      if (j.has_obj && !bg) bg = &j.obj;
    }
    if (!below.empty()) measure_carried(L, below, bg, opt.d_max_mm, opt.contact_overlap_mm, raw);
    // A support layer within reach was dropped from the full window: say so.
    const double dz = L.z_mm - dropped_support_z;
    if (dz <= opt.carry_window_mm + kZTolMm && dz > kZTolMm) ++a.layers_beyond_window;
  }
  if (k.has_sup) spacing_of(L, k.sup, opt, raw);
  SupportLayerFigures f;
  f.layer = static_cast<int>(l);
  f.z_mm = L.z_mm;
  fill_amounts(L, opt.short_path_mm, f);
  for (const LayerPath& p : L.paths)
    if (p.role == PathRole::Object) a.object_filament_mm += p.filament_mm;
  a.total.object_length_mm += f.object_length_mm;
  a.total.time_s += f.time_s;
  const bool row = k.has_sup || !raw.spans.empty() || !raw.angles.empty();
  if (row) {
    if (k.has_sup) ++a.support_layers;
    f.inside_object_mm = k.has_sup ? inside_object(L, k.obj, opt.inside_tolerance_mm) : 0;
    add_amounts(f, a.total);
    a.total.inside_object_mm += f.inside_object_mm;
    if (opt.keep_per_layer || opt.on_layer) {
      f.carried_by = raw.carried_by;
      f.widest_gap_mm = raw.widest_gap_mm;
      f.widest_gap_at = raw.widest_gap_at;
      f.widest_gap_layer = raw.widest_gap_mm > 0 ? f.layer : -1;
      f.spans = span_figures(raw.spans, raw.contact_mm, opt.d_max_mm, raw.perimeter, raw.infill);
      f.angles = angle_figures(raw.angles, opt.angle_bin_deg);
      f.angles_perimeter = angle_figures(raw.angles_perimeter, opt.angle_bin_deg);
      f.angles_infill = angle_figures(raw.angles_infill, opt.angle_bin_deg);
      f.spacing = summarize(raw.spacing);
      if (opt.on_layer) opt.on_layer(f);
      if (opt.keep_per_layer) a.per_layer.push_back(std::move(f));
    }
    auto pool = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
    pool(all_spans, raw.spans);
    pool(all_spacing, raw.spacing);
    pool(all_angles, raw.angles);
    pool(all_angles_perimeter, raw.angles_perimeter);
    pool(all_angles_infill, raw.angles_infill);
    all_contact += raw.contact_mm;
    if (raw.widest_gap_mm > a.total.widest_gap_mm) {
      a.total.widest_gap_mm = raw.widest_gap_mm;
      a.total.widest_gap_at = raw.widest_gap_at;
      a.total.widest_gap_layer = f.layer;
    }
    add_to(all_perimeter, raw.perimeter);
    add_to(all_infill, raw.infill);
  }
  // Keep the layer for those above (its segments: the grids point into their buffer).
  if (k.has_sup || k.has_obj) k.segments = std::move(L.segments);
  if (window.size() >= max_window) {
    if (window.front().has_sup) dropped_support_z = window.front().z;
    window.pop_front();
  }
  window.push_back(std::move(k));
}

SupportAnalyzer::SupportAnalyzer(const SupportAnalysisOptions& opt, const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = opt;
  impl_->max_window = max_window_layers(opt.carry_window_mm);
  impl_->a.source = source;
  impl_->a.options = opt;
}

SupportAnalyzer::~SupportAnalyzer() = default;

void SupportAnalyzer::add_layer(LayerPaths layer) { impl_->add(std::move(layer)); }

SupportAnalysis SupportAnalyzer::finish(const std::string& slicer, double filament_diameter_mm) {
  Impl& m = *impl_;
  SupportAnalysis a = std::move(m.a);
  const SupportAnalysisOptions& opt = m.opt;
  a.slicer = slicer;
  a.layers = m.next_layer;
  a.total.spans = span_figures(m.all_spans, m.all_contact, opt.d_max_mm, m.all_perimeter, m.all_infill);
  a.total.angles = angle_figures(m.all_angles, opt.angle_bin_deg);
  a.total.angles_perimeter = angle_figures(m.all_angles_perimeter, opt.angle_bin_deg);
  a.total.angles_infill = angle_figures(m.all_angles_infill, opt.angle_bin_deg);
  a.total.spacing = summarize(std::move(m.all_spacing));
  const double d = filament_diameter_mm;
  a.support_volume_mm3 = a.total.support_filament_mm * kPi * d * d / 4;
  auto fresh = std::make_unique<Impl>();  // ready for another file, with the same options
  fresh->opt = opt;
  fresh->max_window = m.max_window;
  impl_ = std::move(fresh);
  return a;
}

SupportAnalysis analyze_supports(const ParsedGcode& g, const SupportAnalysisOptions& opt, const std::string& source) {
  SupportAnalyzer an(opt, source);
  for (LayerPaths& L : extract_layer_paths(g, opt.paths)) an.add_layer(std::move(L));
  return an.finish(detect_slicer(g), filament_diameter_of(g, opt.paths.filament_diameter_mm));
}

namespace {
/// Streams a file into the analysis: moves -> layer paths -> figures, a layer at a time.
struct AnalysisSink : GcodeSink {
  const SupportAnalysisOptions& opt;
  SupportAnalyzer analyzer;
  std::unique_ptr<LayerPathsBuilder> paths;
  SlicerDetector slicer;
  double filament_diameter = 0;
  size_t moves = 0;

  AnalysisSink(const SupportAnalysisOptions& o, const std::string& source) : opt(o), analyzer(o, source) {}
  void start(const GcodeFacts& facts) override {
    filament_diameter = filament_diameter_from(facts.filament_diameter, opt.paths.filament_diameter_mm);
    paths = std::make_unique<LayerPathsBuilder>(opt.paths, filament_diameter);
  }
  void move(const GcodeMove& m) override {
    ++moves;
    paths->move(m);
  }
  void layer_end(size_t, double z_mm) override { analyzer.add_layer(paths->end_layer(z_mm)); }
  void command(const GcodeCommand& c) override { paths->command(c); }
  void header_comment(std::string_view line) override { slicer.header_comment(line); }
  void key_value(std::string_view k, std::string_view) override { slicer.key(k); }
};
}  // namespace

SupportAnalysis analyze_gcode_file(const std::filesystem::path& path, const SupportAnalysisOptions& opt,
                                   const std::string& source, size_t* moves) {
  AnalysisSink sink(opt, source);
  stream_gcode_file(path, sink);
  if (moves) *moves = sink.moves;
  return sink.analyzer.finish(sink.slicer.name(), sink.filament_diameter);
}

SupportAnalysis analyze_gcode_text(std::string_view text, const SupportAnalysisOptions& opt,
                                   const std::string& source, size_t* moves) {
  AnalysisSink sink(opt, source);
  stream_gcode_text(text, sink, source);
  if (moves) *moves = sink.moves;
  return sink.analyzer.finish(sink.slicer.name(), sink.filament_diameter);
}

}  // namespace curvy
