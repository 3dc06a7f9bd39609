#include "curvy/support/support_regions.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "curvy/core/vec.hpp"

namespace curvy {

namespace {

// Slices are simplified to 0.01 mm (SliceOptions::simplify_tolerance_mm), so two
// layers of a vertical wall may differ by about that much: differences below
// this are noise, never overhang (matters only when h·tan(phi_t) is tiny).
constexpr double kOverhangNoiseMm = 0.02;
// The grown-back overhang is made this much wider so the strips of neighbouring
// layers overlap instead of touching (CuraEngine adds 50 micrometres for the same reason).
constexpr double kStripOverlapMm = 0.005;

template <class Body>
void parallel_layers(size_t n, const Progress& progress, double base, double weight, Body body) {
  const auto caller = std::this_thread::get_id();
  std::atomic<size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      progress.check();
      body(i);
      const size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (std::this_thread::get_id() == caller) progress("support", base + weight * double(d) / double(n));
    }
  });
}

// The regular layer height (layer 0 may differ): what gaps are rounded against.
double regular_layer_height(const std::vector<SliceLayer>& L) {
  return L.size() > 1 ? L[1].height() : L.front().height();
}

// shadow[k] = union of the slices 0..k: what a column from above layer k would
// meet on its way to the bed (for build_plate_only).
std::vector<geo::ExPolygons> shadows_from_below(const std::vector<SliceLayer>& L) {
  std::vector<geo::ExPolygons> shadow(L.size());
  geo::ExPolygons acc;
  for (size_t k = 0; k < L.size(); ++k) {
    acc = acc.empty() ? L[k].regions : geo::union_ex(acc, L[k].regions);
    shadow[k] = acc;
  }
  return shadow;
}

// The union of the contact regions of layers k .. k+count-1: where support is
// within `count` layers of the surface it carries (its interface).
geo::ExPolygons contact_window(const std::vector<geo::ExPolygons>& contact, size_t k, int count) {
  geo::ExPolygons acc;
  for (size_t m = k; m < contact.size() && m < k + size_t(std::max(count, 0)); ++m)
    if (!contact[m].empty()) acc = acc.empty() ? contact[m] : geo::union_ex(acc, contact[m]);
  return acc;
}

}  // namespace

bool SupportResult::empty() const {
  return std::all_of(layers.begin(), layers.end(), [](const SupportLayer& l) { return l.S.empty(); });
}

int gap_layers(double gap_mm, double layer_height_mm) {
  if (gap_mm <= 0 || layer_height_mm <= 0) return 0;
  // Halves round up; the epsilon keeps 0.3 / 0.2 (1.4999... in doubles) a half.
  constexpr double kHalfEps = 1e-9;
  return static_cast<int>(std::floor(gap_mm / layer_height_mm + 0.5 + kHalfEps));
}

geo::ExPolygons layer_overhang(const geo::ExPolygons& below, const geo::ExPolygons& layer, double dz_mm,
                               double phi_t_deg) {
  if (layer.empty() || phi_t_deg >= 90.0) return {};
  if (below.empty()) return layer;
  const double reach = std::max(dz_mm * std::tan(deg_to_rad(phi_t_deg)), kOverhangNoiseMm);
  const geo::ExPolygons basic = geo::difference_ex(layer, geo::offset_ex(below, reach));
  if (basic.empty()) return {};
  // Grow back inside the layer: the whole step of the wall, as CuraEngine's "full overhang".
  return geo::intersection_ex(layer, geo::offset_ex(basic, reach + kStripOverlapMm));
}

SupportResult generate_support_regions(const std::vector<SliceLayer>& L, const SupportOptions& opt,
                                       const Progress& progress) {
  SupportResult r;
  const size_t n = L.size();
  r.layers.resize(n);
  if (n == 0) return r;
  const double h = regular_layer_height(L);
  r.top_gap_layers = gap_layers(opt.z_gap_mm, h);
  r.bottom_gap_layers = gap_layers(opt.bottom_z_gap_mm, h);
  const size_t g = size_t(r.top_gap_layers);

  // Per layer, independent: the overhang (layer rule) and the object grown by xy_gap.
  std::vector<geo::ExPolygons> grown(n);
  parallel_layers(n, progress, 0.0, 0.5, [&](size_t i) {
    SupportLayer& s = r.layers[i];
    s.index = L[i].index;
    s.print_z = L[i].print_z;
    s.height_mm = L[i].height();
    // Layer 0 rests on the bed (the face rule's kOnBedTolMm case).
    if (i > 0) s.overhang = layer_overhang(L[i - 1].regions, L[i].regions, L[i].slice_z - L[i - 1].slice_z,
                                           opt.overhang_angle_deg);
    grown[i] = opt.xy_gap_mm > 0 ? geo::offset_ex(L[i].regions, opt.xy_gap_mm) : L[i].regions;
  });

  // contact[k]: overhangs whose support tops out at layer k (the object layer
  // k+1+g rests on it across the g empty gap layers). An overhang within g+1
  // layers of the bed needs none: the bed is that close.
  std::vector<geo::ExPolygons> contact(n);
  const auto shadow = opt.build_plate_only ? shadows_from_below(L) : std::vector<geo::ExPolygons>{};
  for (size_t k = 0; k + 1 + g < n; ++k) {
    contact[k] = r.layers[k + 1 + g].overhang;
    if (opt.build_plate_only && !contact[k].empty()) contact[k] = geo::difference_ex(contact[k], shadow[k]);
  }

  // Top-down: `alive` is the union of support columns reaching down to layer k;
  // a column ends where it meets the object.
  geo::ExPolygons alive;
  for (size_t k = n; k-- > 0;) {
    if ((n - k) % 16 == 0) progress("support", 0.5 + 0.5 * double(n - k) / double(n));
    if (!contact[k].empty()) alive = alive.empty() ? contact[k] : geo::union_ex(alive, contact[k]);
    if (alive.empty()) continue;
    alive = geo::difference_ex(alive, L[k].regions);
    geo::ExPolygons S = geo::difference_ex(alive, grown[k]);
    // bottom_z_gap: no support in the gap layers right above an upward surface.
    for (size_t m = k >= size_t(r.bottom_gap_layers) ? k - size_t(r.bottom_gap_layers) : 0; m < k && !S.empty(); ++m)
      S = geo::difference_ex(S, L[m].regions);
    S = geo::remove_small(S, opt.min_area_mm2);
    // Dropping small holes may fill one an object passes through: take it out again.
    if (!S.empty()) S = geo::difference_ex(S, grown[k]);
    SupportLayer& s = r.layers[k];
    s.S = std::move(S);
    if (s.S.empty()) continue;
    if (k + 1 + g < n) {
      s.T_above = L[k + 1 + g].regions;
      s.E = geo::intersection_ex(s.T_above, s.S);
      s.C = geo::difference_ex(s.S, s.T_above);
    } else {
      s.C = s.S;
    }
    if (opt.interface_layers > 0) {
      const geo::ExPolygons top = contact_window(contact, k, opt.interface_layers);
      if (!top.empty()) s.interface = geo::intersection_ex(s.S, top);
    }
  }
  progress("support", 1.0);
  return r;
}

}  // namespace curvy
