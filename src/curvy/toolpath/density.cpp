#include "curvy/toolpath/density.hpp"

#include <algorithm>
#include <cmath>

#include "curvy/core/assert.hpp"

namespace curvy {

namespace {

using QPoint = QualitySlabs::Corner;

// Sutherland-Hodgman against z >= lo (keep_above) or z <= hi.
std::vector<QPoint> clip_z(const std::vector<QPoint>& in, double z, bool keep_above) {
  std::vector<QPoint> out;
  const size_t n = in.size();
  for (size_t k = 0; k < n; ++k) {
    const QPoint& a = in[k];
    const QPoint& b = in[(k + 1) % n];
    const bool ina = keep_above ? a.p.z >= z : a.p.z <= z;
    const bool inb = keep_above ? b.p.z >= z : b.p.z <= z;
    if (ina) out.push_back(a);
    if (ina != inb) {
      const double t = (z - a.p.z) / (b.p.z - a.p.z);
      out.push_back({a.p + (b.p - a.p) * t, float(a.q + (b.q - a.q) * t)});
    }
  }
  return out;
}

void put(const geo::RasterGrid& g, std::vector<float>& d, std::vector<uint8_t>& known, int ix, int iy, float q) {
  if (!g.inside(ix, iy)) return;
  const size_t i = g.index(ix, iy);
  if (!known[i] || q > d[i]) d[i] = q;
  known[i] = 1;
}

// Rasterise the projected triangle (a, b, c) with linear Q: cells whose centre is
// inside, plus the cells its edges pass through (slivers and walls seen edge-on).
void raster_triangle(const geo::RasterGrid& g, const QPoint& a, const QPoint& b, const QPoint& c,
                     std::vector<float>& d, std::vector<uint8_t>& known) {
  const Vec2d A{a.p.x, a.p.y}, B{b.p.x, b.p.y}, C{c.p.x, c.p.y};
  const double area = cross(B - A, C - A);
  if (std::abs(area) > 1e-12) {
    const double minx = std::min({A.x, B.x, C.x}), maxx = std::max({A.x, B.x, C.x});
    const double miny = std::min({A.y, B.y, C.y}), maxy = std::max({A.y, B.y, C.y});
    const int x0 = std::max(0, int(std::floor((minx - g.x0) / g.cell))), x1 = std::min(g.nx - 1, int((maxx - g.x0) / g.cell));
    const int y0 = std::max(0, int(std::floor((miny - g.y0) / g.cell))), y1 = std::min(g.ny - 1, int((maxy - g.y0) / g.cell));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Vec2d p = g.center(ix, iy);
        const double wa = cross(B - p, C - p) / area, wb = cross(C - p, A - p) / area, wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        put(g, d, known, ix, iy, float(wa * a.q + wb * b.q + wc * c.q));
      }
  }
  const QPoint* v[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const QPoint& p = *v[e];
    const QPoint& q = *v[(e + 1) % 3];
    const double len = std::hypot(q.p.x - p.p.x, q.p.y - p.p.y);
    const int steps = std::max(1, int(std::ceil(len / (0.5 * g.cell))));
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      int ix, iy;
      if (g.locate({p.p.x + (q.p.x - p.p.x) * t, p.p.y + (q.p.y - p.p.y) * t}, ix, iy))
        put(g, d, known, ix, iy, float(p.q + (q.q - p.q) * t));
    }
  }
}

}  // namespace

QualitySlabs::QualitySlabs(const TriangleMesh& mesh, const std::vector<float>& quality,
                           const std::vector<std::pair<double, double>>& slabs)
    : slabs_(slabs), faces_(slabs.size()) {
  if (slabs.empty() || quality.size() != mesh.vertices.size()) return;
  uniform_ = std::all_of(quality.begin(), quality.end(), [&](float v) { return v == quality.front(); });
  uniform_value_ = quality.empty() ? 0.f : std::clamp(quality.front(), 0.0f, 1.0f);
  // Slabs are sorted by z_lo (one per support layer, bottom up); find the range by bisection.
  CURVY_ASSERT(std::is_sorted(slabs.begin(), slabs.end(), [](const auto& a, const auto& b) { return a.first < b.first; }),
               "QualitySlabs' slabs come bottom up (sorted by their lower z)");
  // Uniform Q: D is that value everywhere, no face is read (the faces would be a copy of
  // every downward face's corners, 4 MB on the bunny x40, held through the whole pattern).
  if (uniform_) return;
  std::vector<double> lo(slabs.size());
  double widest = 0;
  for (size_t k = 0; k < slabs.size(); ++k) {
    lo[k] = slabs[k].first;
    widest = std::max(widest, slabs[k].second - slabs[k].first);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3d n = mesh.face_normal(f);
    if (n.z > 0.1 * norm(n)) continue;
    const auto& fc = mesh.faces[f];
    const double zmin = std::min({mesh.vertices[fc[0]].z, mesh.vertices[fc[1]].z, mesh.vertices[fc[2]].z});
    const double zmax = std::max({mesh.vertices[fc[0]].z, mesh.vertices[fc[1]].z, mesh.vertices[fc[2]].z});
    size_t k = size_t(std::lower_bound(lo.begin(), lo.end(), zmin - widest) - lo.begin());
    bool kept = false;
    for (; k < slabs.size() && slabs[k].first <= zmax; ++k)
      if (slabs[k].second >= zmin) {
        if (!kept) {
          std::array<Corner, 3> t;
          for (size_t c = 0; c < 3; ++c) t[c] = {mesh.vertices[fc[c]], std::clamp(quality[fc[c]], 0.0f, 1.0f)};
          tris_.push_back(t);
          tri_face_.push_back(uint32_t(f));
          kept = true;
        }
        faces_[k].push_back(uint32_t(tris_.size() - 1));
      }
  }
}

std::vector<uint8_t> QualitySlabs::slabs_with_faces(const std::vector<uint8_t>& face_marked) const {
  std::vector<uint8_t> out(faces_.size(), 0);
  for (size_t k = 0; k < faces_.size(); ++k)
    for (uint32_t t : faces_[k])
      if (const uint32_t f = tri_face_[t]; f < face_marked.size() && face_marked[f]) { out[k] = 1; break; }
  return out;
}

std::vector<float> QualitySlabs::density(size_t k, const geo::RasterGrid& g, std::vector<uint8_t>* sampled) const {
  if (uniform_) {  // D ≡ Q: nothing to interpolate, nothing sampled
    if (sampled) sampled->assign(g.size(), 0);
    return std::vector<float>(g.size(), uniform_value_);
  }
  std::vector<float> d(g.size(), 0.0f);
  std::vector<uint8_t> known(g.size(), 0);
  if (k < faces_.size()) {
    const auto [zlo, zhi] = slabs_[k];
    for (uint32_t tri : faces_[k]) {
      std::vector<QPoint> poly(tris_[tri].begin(), tris_[tri].end());
      poly = clip_z(clip_z(poly, zlo, true), zhi, false);
      for (size_t t = 1; t + 1 < poly.size(); ++t) raster_triangle(g, poly[0], poly[t], poly[t + 1], d, known);
      if (poly.size() == 2) raster_triangle(g, poly[0], poly[1], poly[1], d, known);
    }
  }
  if (sampled) *sampled = known;
  geo::extend_nearest(g, d, known);
  return d;
}

}  // namespace curvy
