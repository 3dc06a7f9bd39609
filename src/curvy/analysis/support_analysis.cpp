#include "curvy/analysis/support_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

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

/// A piece of an object path, in arc length, that touches support or the object below.
struct Contact {
  double s = 0, e = 0;
  bool support = false;
  uint32_t object_seg = 0;   ///< segment of the object path (layer index)
  uint32_t support_seg = 0;  ///< support segment touching it (support contacts only)
  const LayerPaths* support_layer = nullptr;  ///< the layer of support_seg
};

/// The segments of one layer with one role, on a grid, and their widest width.
struct RoleGrid {
  std::unique_ptr<SegmentGrid> grid;
  double max_width = 0;
};

RoleGrid make_grid(const LayerPaths& L, PathRole role) {
  std::vector<uint32_t> ids;
  RoleGrid g;
  for (uint32_t i = 0; i < L.segments.size(); ++i)
    if (L.paths[L.segments[i].path].role == role) {
      ids.push_back(i);
      g.max_width = std::max(g.max_width, L.segments[i].width_mm);
    }
  g.grid = std::make_unique<SegmentGrid>(L.segments, std::move(ids), kCellMm);
  return g;
}

/// Raw samples of one layer, summarised at the end.
struct LayerRaw {
  std::vector<double> spans, spacing, angles;
  std::vector<double> angles_perimeter, angles_infill;  ///< the same angles by the object path's part
  double contact_mm = 0;
  UnsupportedLength perimeter, infill;  ///< sums; fraction set when summarised
  std::vector<int> carried_by;  ///< support layers whose contacts were measured
};

/// Pieces of `path` (segments of L) within contact distance of the segments in `other`.
void collect_contacts(const LayerPaths& L, const LayerPath& path, const std::vector<double>& offset,
                      const LayerPaths& O, const RoleGrid& other, bool support, double overlap,
                      std::vector<Contact>& out) {
  if (other.grid->empty()) return;
  for (uint32_t k = 0; k < path.segment_count; ++k) {
    const uint32_t sid = path.first_segment + k;
    const PathSegment& s = L.segments[sid];
    const double len = norm(s.b - s.a);
    other.grid->visit(s.a, s.b, (s.width_mm + other.max_width) / 2, [&](uint32_t id) {
      const PathSegment& t = O.segments[id];
      const double r = (s.width_mm + t.width_mm) / 2 - overlap;
      if (r <= kContactTolMm) return;
      const auto iv = geo::capsule_interval(s.a, s.b, t.a, t.b, r);
      if (!iv || geo::segment_distance(s.a, s.b, t.a, t.b) > r - kContactTolMm) return;
      out.push_back({offset[k] + iv->t0 * len, offset[k] + iv->t1 * len, support, sid, id});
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

/// Crossings: connected pieces of support contact; the angle from the longest contributor.
void crossings_of(std::vector<Contact>& sup, const LayerPaths& L, LayerRaw& raw) {
  std::sort(sup.begin(), sup.end(), [](const Contact& a, const Contact& b) { return a.s < b.s; });
  size_t i = 0;
  while (i < sup.size()) {
    double end = sup[i].e, best_len = -1;
    size_t best = i, j = i;
    for (; j < sup.size() && sup[j].s <= end + kMergeTolMm; ++j) {
      end = std::max(end, sup[j].e);
      if (sup[j].e - sup[j].s > best_len) {
        best_len = sup[j].e - sup[j].s;
        best = j;
      }
    }
    const PathSegment& o = L.segments[sup[best].object_seg];
    const PathSegment& t = sup[best].support_layer->segments[sup[best].support_seg];
    raw.angles.push_back(geo::acute_angle_deg(o.b - o.a, t.b - t.a));
    raw.contact_mm += end - sup[i].s;
    i = j;
  }
}

/// A support layer within the carry window below an object layer.
struct Carrier {
  const LayerPaths* layer;
  const RoleGrid* grid;
};

/// Spans and crossings of object layer L over the support layers below it (B: the object
/// layer below, or null).
void measure_carried(const LayerPaths& L, const std::vector<Carrier>& below, const LayerPaths* B,
                     const RoleGrid* bg, double d_max, double overlap, LayerRaw& raw) {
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
    for (const Carrier& c : below) {
      const size_t before = sup.size();
      collect_contacts(L, p, offset, *c.layer, *c.grid, true, overlap, sup);
      for (size_t i = before; i < sup.size(); ++i) sup[i].support_layer = c.layer;
    }
    all = sup;
    if (B) collect_contacts(L, p, offset, *B, *bg, false, overlap, all);
    const size_t spans_before = raw.spans.size();
    const double contact_before = raw.contact_mm;
    const double unsupported = spans_of(merge(all), offset.back(), p.closed, d_max, raw.spans);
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
      const PathSegment& t = L.segments[id];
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

/// Nearest crossing of the ray from `o` along `dir` with a support segment of L other than
/// `self` and its neighbours, up to max_mm; walks the ray a cell at a time.
double nearest_across(const LayerPaths& L, const SegmentGrid& grid, uint32_t self, Vec2d o, Vec2d dir,
                      double max_mm) {
  double best = std::numeric_limits<double>::infinity();
  for (double from = 0; from < max_mm && best > from; from += kCellMm) {
    const double to = std::min(max_mm, from + kCellMm);
    grid.visit(o + dir * from, o + dir * to, 0, [&](uint32_t id) {
      if (path_neighbours(L, self, id)) return;
      // A segment through the sample point itself (t ~ 0) is not across from it.
      const auto t = geo::ray_hit(o, dir, L.segments[id].a, L.segments[id].b, kContactTolMm);
      if (t && *t > kContactTolMm && *t < best) best = *t;
    });
  }
  return best <= max_mm ? best : -1;
}

void spacing_of(const LayerPaths& L, const RoleGrid& sg, const SupportAnalysisOptions& opt, LayerRaw& raw) {
  for (uint32_t i = 0; i < L.segments.size(); ++i) {
    const PathSegment& s = L.segments[i];
    if (L.paths[s.path].role != PathRole::Support) continue;
    const double len = norm(s.b - s.a);
    if (len <= 0) continue;
    const Vec2d u = (s.b - s.a) * (1 / len), n{-u.y, u.x};
    // A length that is a whole number of steps gives that many samples, also when
    // round-off makes it a hair longer.
    const int count = std::max(1, static_cast<int>(std::ceil(len / opt.spacing_step_mm - 1e-9)));
    for (int k = 0; k < count; ++k) {
      const Vec2d p = s.a + (s.b - s.a) * ((k + 0.5) / count);
      // A neighbour at exactly spacing_max (PrusaSlicer's 10 mm outline offsets) counts.
      const double reach = opt.spacing_max_mm + kContactTolMm;
      const double d1 = nearest_across(L, *sg.grid, i, p, n, reach);
      const double d2 = nearest_across(L, *sg.grid, i, p, n * -1, reach);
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
  const size_t steep = static_cast<size_t>(std::count_if(angles.begin(), angles.end(), [](double v) { return v >= 30.0; }));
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

/// Highest layer below `l` (within the window) that has paths of `role`, or -1.
int layer_below(const std::vector<LayerPaths>& layers, const std::vector<char>& has, size_t l, double window) {
  for (size_t j = l; j-- > 0;) {
    if (layers[l].z_mm - layers[j].z_mm > window + kZTolMm) return -1;
    if (has[j] && layers[j].z_mm < layers[l].z_mm - kZTolMm) return static_cast<int>(j);
  }
  return -1;
}

void fill_amounts(const LayerPaths& L, SupportLayerFigures& f) {
  for (const LayerPath& p : L.paths) {
    if (p.role == PathRole::Object) f.object_length_mm += p.length_mm;
    if (p.role != PathRole::Support) continue;
    f.support_length_mm += p.length_mm;
    f.support_filament_mm += p.filament_mm;
    if (p.type == "Support material interface") f.interface_length_mm += p.length_mm;
    ++f.support_paths;
  }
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

SupportAnalysis analyze_supports(const ParsedGcode& g, const SupportAnalysisOptions& opt, const std::string& source) {
  SupportAnalysis a;
  a.source = source;
  a.slicer = detect_slicer(g);
  a.options = opt;
  const std::vector<LayerPaths> layers = extract_layer_paths(g, opt.paths);
  a.layers = layers.size();
  std::vector<RoleGrid> sgrid, ogrid;
  std::vector<char> has_sup(layers.size()), has_obj(layers.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    sgrid.push_back(make_grid(layers[i], PathRole::Support));
    ogrid.push_back(make_grid(layers[i], PathRole::Object));
    has_sup[i] = !sgrid.back().grid->empty();
    has_obj[i] = !ogrid.back().grid->empty();
  }
  std::vector<LayerRaw> raw(layers.size());
  for (size_t l = 0; l < layers.size(); ++l) {
    if (!has_obj[l]) continue;
    std::vector<Carrier> below;
    for (size_t j = l; j-- > 0;) {
      if (layers[l].z_mm - layers[j].z_mm > opt.carry_window_mm + kZTolMm) break;
      if (has_sup[j] && layers[j].z_mm < layers[l].z_mm - kZTolMm) {
        below.push_back({&layers[j], &sgrid[j]});
        raw[l].carried_by.push_back(static_cast<int>(j));
      }
    }
    if (below.empty()) continue;
    const int b = layer_below(layers, has_obj, l, opt.carry_window_mm);
    measure_carried(layers[l], below, b < 0 ? nullptr : &layers[size_t(b)], b < 0 ? nullptr : &ogrid[size_t(b)],
                    opt.d_max_mm, opt.contact_overlap_mm, raw[l]);
  }
  std::vector<double> all_spans, all_spacing, all_angles, all_angles_perimeter, all_angles_infill;
  double all_contact = 0;
  UnsupportedLength all_perimeter, all_infill;
  for (size_t l = 0; l < layers.size(); ++l) {
    if (has_sup[l]) spacing_of(layers[l], sgrid[l], opt, raw[l]);
    SupportLayerFigures f;
    f.layer = static_cast<int>(l);
    f.z_mm = layers[l].z_mm;
    fill_amounts(layers[l], f);
    for (const LayerPath& p : layers[l].paths)
      if (p.role == PathRole::Object) a.object_filament_mm += p.filament_mm;
    a.total.object_length_mm += f.object_length_mm;
    if (!has_sup[l] && raw[l].spans.empty() && raw[l].angles.empty()) continue;
    if (has_sup[l]) ++a.support_layers;
    f.inside_object_mm = has_sup[l] ? inside_object(layers[l], ogrid[l], opt.inside_tolerance_mm) : 0;
    f.carried_by = raw[l].carried_by;
    f.spans = span_figures(raw[l].spans, raw[l].contact_mm, opt.d_max_mm, raw[l].perimeter, raw[l].infill);
    f.angles = angle_figures(raw[l].angles, opt.angle_bin_deg);
    f.angles_perimeter = angle_figures(raw[l].angles_perimeter, opt.angle_bin_deg);
    f.angles_infill = angle_figures(raw[l].angles_infill, opt.angle_bin_deg);
    f.spacing = summarize(raw[l].spacing);
    a.total.support_length_mm += f.support_length_mm;
    a.total.support_filament_mm += f.support_filament_mm;
    a.total.interface_length_mm += f.interface_length_mm;
    a.total.support_paths += f.support_paths;
    a.total.inside_object_mm += f.inside_object_mm;
    auto pool = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
    pool(all_spans, raw[l].spans);
    pool(all_spacing, raw[l].spacing);
    pool(all_angles, raw[l].angles);
    pool(all_angles_perimeter, raw[l].angles_perimeter);
    pool(all_angles_infill, raw[l].angles_infill);
    all_contact += raw[l].contact_mm;
    add_to(all_perimeter, raw[l].perimeter);
    add_to(all_infill, raw[l].infill);
    a.per_layer.push_back(std::move(f));
  }
  a.total.spans = span_figures(all_spans, all_contact, opt.d_max_mm, all_perimeter, all_infill);
  a.total.angles = angle_figures(all_angles, opt.angle_bin_deg);
  a.total.angles_perimeter = angle_figures(all_angles_perimeter, opt.angle_bin_deg);
  a.total.angles_infill = angle_figures(all_angles_infill, opt.angle_bin_deg);
  a.total.spacing = summarize(std::move(all_spacing));
  const double d = filament_diameter_of(g, opt.paths.filament_diameter_mm);
  a.support_volume_mm3 = a.total.support_filament_mm * kPi * d * d / 4;
  return a;
}

}  // namespace curvy
