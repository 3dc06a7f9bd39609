#include "curvy/pipeline/curvy_work.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curvy/core/error.hpp"
#include "curvy/mesh/overhang.hpp"
#include "curvy/mesh/raycast.hpp"
#include "curvy/toolpath/streamlines.hpp"

namespace curvy {

namespace {

// The pitch and points for `area_mm2` of support over `layers` layers.
CurvyWorkEstimate finish(double area_mm2, size_t layers, const Settings& settings, const std::vector<float>& quality) {
  CurvyWorkEstimate w;
  if (!quality.empty()) w.max_q = std::clamp(double(*std::max_element(quality.begin(), quality.end())), 0.0, 1.0);
  const double d_max = settings.support.d_max, d_min = settings.support.d_min_ratio * d_max;
  w.d_sep_mm = d_sep_of(w.max_q, d_min, d_max);
  const double step = std::min(0.2, d_min / 4);
  w.area_mm2 = area_mm2;
  w.layers = layers;
  w.points = area_mm2 / w.d_sep_mm / step;
  return w;
}

}  // namespace

CurvyWorkEstimate estimate_curvy_work(const SupportResult& support, const Settings& settings,
                                      const std::vector<float>& quality) {
  double area = 0;
  size_t layers = 0;
  for (const SupportLayer& l : support.layers) {
    if (l.S.empty()) continue;
    area += geo::area_mm2(l.S);
    ++layers;
  }
  return finish(area, layers, settings, quality);
}

CurvyWorkEstimate estimate_curvy_work(const TriangleMesh& mesh, const Settings& settings,
                                      const std::vector<float>& quality) {
  const std::vector<char> needs = faces_needing_support(mesh, settings.support.overhang_angle_deg);
  if (std::find(needs.begin(), needs.end(), char(1)) == needs.end()) return finish(0, 0, settings, quality);
  const RayCaster caster(mesh);
  const BBox3d box = mesh.bbox();
  const double eps = 1e-9 * (box.diagonal() + 1);
  double volume = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!needs[f]) continue;
    const Face& t = mesh.faces[f];
    const Vec3d c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    const auto hit = caster.cast(c, {0, 0, -1}, c.z - box.min.z, eps);
    const double height = hit ? hit->t : c.z - box.min.z;
    volume += 0.5 * std::abs(mesh.face_normal(f).z) * height;
  }
  const double h = std::max(settings.print.layer_height, 1e-3);
  const size_t layers = size_t(std::ceil(box.size().z / h));
  return finish(volume / h, layers, settings, quality);
}

void check_curvy_work(const CurvyWorkEstimate& w, const Settings& settings) {
  const double budget = settings.support.max_work;
  if (w.points <= budget) return;
  char text[600];
  std::snprintf(text, sizeof text,
                "the curvy pattern would trace about %.3g million points (support area %.4g mm^2 at a line pitch "
                "down to %.3g mm over %zu layers), more than support.max_work = %.3g; raise support.max_work, or "
                "raise support.d_max / support.d_min_ratio / the layer height (print.layer_height)%s",
                w.points / 1e6, w.area_mm2, w.d_sep_mm, w.layers, budget,
                w.max_q < 1 ? "" : ", or lower the quality (Q = 1 asks for the narrowest pitch, d_min)");
  throw Error(ErrorKind::BadSettings, text);
}

}  // namespace curvy
