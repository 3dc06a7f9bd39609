// Questions about the open model: the checks a slicer makes on import (PrusaSlicer
// asks about inches and metres: does it fit the bed, does its size look like a unit
// mistake), and the face nearest to a point (scripted picks).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "document.hpp"

namespace curvy::studio {

namespace {
/// Below this, a model from a file without units is more likely in cm, inches or metres
/// than a real part (the bunny's file gives 1.5 mm).
constexpr double kTinyMm = 5;
/// A size that prints well on any bed, offered when no unit guess fits.
constexpr double kPlainSizeMm = 50;
}  // namespace

void Document::check_placement(const std::string& placement_error) {
  advice_ = ModelAdvice{};
  if (placed_.vertices.empty()) return;
  const BBox3d b = placed_.bbox();
  const Vec3d size = b.max - b.min;
  const double largest = std::max({size.x, size.y, size.z});
  const std::string name = model_path_.filename().string();
  char line[400];
  if (!placement_error.empty()) {
    std::snprintf(line, sizeof line, "%s does not fit the bed (%.0f x %.0f x %.0f mm on %.0f x %.0f x %.0f): %s",
                  name.c_str(), size.x, size.y, size.z, settings_.printer.bed_x, settings_.printer.bed_y,
                  settings_.printer.max_z, placement_error.c_str());
    advice_.fit_warning = line;
  }
  if (model_has_units_ || !(largest > 0) || largest >= kTinyMm) return;
  std::snprintf(line, sizeof line,
                "%s is only %.2f mm across. Its file has no units: it may be in centimetres, inches or metres.",
                name.c_str(), largest);
  advice_.scale_hint = line;
  auto fits = [&](double f) {
    return size.x * f <= settings_.printer.bed_x && size.y * f <= settings_.printer.bed_y &&
           size.z * f <= settings_.printer.max_z;
  };
  const double scale = settings_.model.scale;
  const std::pair<const char*, double> units[] = {{"cm (x10)", 10}, {"inches (x25.4)", 25.4}, {"metres (x1000)", 1000}};
  for (const auto& [label, f] : units)
    if (fits(f)) advice_.scale_offers.emplace_back(label, scale * f);
  std::snprintf(line, sizeof line, "%.0f mm (x%.3g)", kPlainSizeMm, kPlainSizeMm / largest);
  if (fits(kPlainSizeMm / largest)) advice_.scale_offers.emplace_back(line, scale * kPlainSizeMm / largest);
  std::string ext = model_path_.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  advice_.offer_y_up = settings_.model.up == ModelUp::Z && (ext == ".obj" || ext == ".ply");
}

std::optional<uint32_t> Document::face_near(const Vec3d& p, double max_mm) const {
  // Distance from p to each triangle: to its plane where p projects inside it, else to its nearest edge.
  auto segment = [](const Vec3d& x, const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = b - a;
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(dot(x - a, ab) / l2, 0.0, 1.0) : 0.0;
    return norm(x - (a + ab * t));
  };
  std::optional<uint32_t> best;
  double best_d = max_mm / mm_per_unit();
  for (size_t f = 0; f < file_.faces.size(); ++f) {
    const Vec3d& a = file_.vertices[file_.faces[f][0]];
    const Vec3d& b = file_.vertices[file_.faces[f][1]];
    const Vec3d& c = file_.vertices[file_.faces[f][2]];
    const Vec3d n = cross(b - a, c - a);
    const double n2 = dot(n, n);
    if (!(n2 > 0)) continue;
    const double plane = dot(p - a, n) / std::sqrt(n2);
    if (std::fabs(plane) >= best_d) continue;
    const Vec3d q = p - n * (dot(p - a, n) / n2);
    const bool inside = dot(cross(b - a, q - a), n) >= 0 && dot(cross(c - b, q - b), n) >= 0 &&
                        dot(cross(a - c, q - c), n) >= 0;
    const double d = inside ? std::fabs(plane) : std::min({segment(p, a, b), segment(p, b, c), segment(p, c, a)});
    if (d < best_d) {
      best_d = d;
      best = uint32_t(f);
    }
  }
  return best;
}

}  // namespace curvy::studio
