#include "curvy/geometry/polygon.hpp"

#include <cmath>

namespace curvy::geo {

using namespace ClipperLib;

namespace {

void add_expolygons(Clipper& c, const ExPolygons& es, PolyType type) {
  for (const auto& e : es) {
    if (e.contour.size() >= 3) c.AddPath(e.contour, type, true);
    for (const auto& h : e.holes)
      if (h.size() >= 3) c.AddPath(h, type, true);
  }
}

ExPolygons run(Clipper& c, ClipType op, PolyFillType fill = pftNonZero) {
  PolyTree tree;
  c.Execute(op, tree, fill, fill);
  return to_expolygons(tree);
}

void nest(const PolyNode& outer, ExPolygons& out) {
  ExPolygon e;
  e.contour = outer.Contour;
  for (const PolyNode* hole : outer.Childs) {
    e.holes.push_back(hole->Contour);
    for (const PolyNode* island : hole->Childs) nest(*island, out);
  }
  out.push_back(std::move(e));
}

double seg_dist2(const Point& p, const Point& a, const Point& b) {
  const double dx = double(b.X - a.X), dy = double(b.Y - a.Y);
  const double px = double(p.X - a.X), py = double(p.Y - a.Y);
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? (px * dx + py * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = px - t * dx, ey = py - t * dy;
  return ex * ex + ey * ey;
}

void dp(const Path& in, size_t i0, size_t i1, double tol2, std::vector<char>& keep) {
  if (i1 <= i0 + 1) return;
  double best = -1;
  size_t bi = i0;
  for (size_t i = i0 + 1; i < i1; ++i) {
    const double d = seg_dist2(in[i], in[i0], in[i1]);
    if (d > best) { best = d; bi = i; }
  }
  if (best > tol2) {
    keep[bi] = 1;
    dp(in, i0, bi, tol2, keep);
    dp(in, bi, i1, tol2, keep);
  }
}

}  // namespace

double area_mm2(const Path& p) { return Area(p) / (kUnitsPerMm * kUnitsPerMm); }
double area_mm2(const ExPolygon& e) {
  double a = std::abs(area_mm2(e.contour));
  for (const auto& h : e.holes) a -= std::abs(area_mm2(h));
  return a;
}
double area_mm2(const ExPolygons& es) {
  double a = 0;
  for (const auto& e : es) a += area_mm2(e);
  return a;
}

double length_mm(const Path& p, bool closed) {
  if (p.size() < 2) return 0;
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i)
    l += std::hypot(double(p[i].X - p[i - 1].X), double(p[i].Y - p[i - 1].Y));
  if (closed) l += std::hypot(double(p.front().X - p.back().X), double(p.front().Y - p.back().Y));
  return l / kUnitsPerMm;
}

BBox2 bbox(const Path& p) {
  BBox2 b;
  for (const auto& q : p) b.add(q);
  return b;
}
BBox2 bbox(const ExPolygon& e) { return bbox(e.contour); }
BBox2 bbox(const ExPolygons& es) {
  BBox2 b;
  for (const auto& e : es)
    for (const auto& q : e.contour) b.add(q);
  return b;
}

Paths to_paths(const ExPolygon& e) {
  Paths out;
  out.reserve(1 + e.holes.size());
  out.push_back(e.contour);
  out.insert(out.end(), e.holes.begin(), e.holes.end());
  return out;
}
Paths to_paths(const ExPolygons& es) {
  Paths out;
  for (const auto& e : es) {
    out.push_back(e.contour);
    out.insert(out.end(), e.holes.begin(), e.holes.end());
  }
  return out;
}

ExPolygons to_expolygons(const PolyTree& tree) {
  ExPolygons out;
  for (const PolyNode* n : tree.Childs) nest(*n, out);
  return out;
}

ExPolygons union_ex(const Paths& rings, PolyFillType fill) {
  Clipper c;
  c.AddPaths(rings, ptSubject, true);
  return run(c, ctUnion, fill);
}
ExPolygons union_ex(const ExPolygons& a) {
  Clipper c;
  add_expolygons(c, a, ptSubject);
  return run(c, ctUnion);
}
ExPolygons union_ex(const ExPolygons& a, const ExPolygons& b) {
  Clipper c;
  add_expolygons(c, a, ptSubject);
  add_expolygons(c, b, ptSubject);
  return run(c, ctUnion);
}
ExPolygons difference_ex(const ExPolygons& subject, const ExPolygons& clip) {
  if (subject.empty()) return {};
  if (clip.empty()) return subject;
  Clipper c;
  add_expolygons(c, subject, ptSubject);
  add_expolygons(c, clip, ptClip);
  return run(c, ctDifference);
}
ExPolygons intersection_ex(const ExPolygons& subject, const ExPolygons& clip) {
  if (subject.empty() || clip.empty()) return {};
  Clipper c;
  add_expolygons(c, subject, ptSubject);
  add_expolygons(c, clip, ptClip);
  return run(c, ctIntersection);
}

// intersection_polylines / difference_polylines: polyline_clip.cpp.

ExPolygons offset_ex(const ExPolygons& es, double delta_mm, JoinType join, double miter_limit, double arc_tolerance_mm) {
  if (es.empty()) return {};
  ClipperOffset co(miter_limit, arc_tolerance_mm * kUnitsPerMm);
  for (const auto& e : es) {
    co.AddPath(e.contour, join, etClosedPolygon);
    for (const auto& h : e.holes) co.AddPath(h, join, etClosedPolygon);
  }
  PolyTree tree;
  co.Execute(tree, delta_mm * kUnitsPerMm);
  return to_expolygons(tree);
}

ExPolygons opening_ex(const ExPolygons& es, double delta_mm) {
  return offset_ex(offset_ex(es, -delta_mm), delta_mm);
}
ExPolygons closing_ex(const ExPolygons& es, double delta_mm) {
  return offset_ex(offset_ex(es, delta_mm), -delta_mm);
}

ExPolygons remove_small(const ExPolygons& es, double min_area_mm2) {
  ExPolygons out;
  for (const auto& e : es) {
    if (std::abs(area_mm2(e.contour)) < min_area_mm2) continue;
    ExPolygon k;
    k.contour = e.contour;
    for (const auto& h : e.holes)
      if (std::abs(area_mm2(h)) >= min_area_mm2) k.holes.push_back(h);
    out.push_back(std::move(k));
  }
  return out;
}

bool contains(const ExPolygon& e, const Point& p) {
  if (PointInPolygon(p, e.contour) == 0) return false;
  for (const auto& h : e.holes)
    if (PointInPolygon(p, h) == 1) return false;  // strictly inside a hole
  return true;
}
bool contains(const ExPolygons& es, const Point& p) {
  for (const auto& e : es)
    if (contains(e, p)) return true;
  return false;
}

Paths simplify_rings(const Paths& rings, double tolerance_mm) {
  const double tol = tolerance_mm * kUnitsPerMm;
  Paths out;
  out.reserve(rings.size());
  for (const auto& r : rings) {
    if (r.size() < 4) {
      out.push_back(r);
      continue;
    }
    // Close the ring explicitly so the first vertex may also be dropped by
    // splitting at the vertex farthest from it.
    size_t far = 0;
    double best = -1;
    for (size_t i = 1; i < r.size(); ++i) {
      const double d = double(r[i].X - r[0].X) * double(r[i].X - r[0].X) +
                       double(r[i].Y - r[0].Y) * double(r[i].Y - r[0].Y);
      if (d > best) { best = d; far = i; }
    }
    Path loop(r.begin(), r.end());
    loop.push_back(r[0]);
    std::vector<char> keep(loop.size(), 0);
    keep[0] = keep[far] = keep[loop.size() - 1] = 1;
    dp(loop, 0, far, tol * tol, keep);
    dp(loop, far, loop.size() - 1, tol * tol, keep);
    Path s;
    for (size_t i = 0; i + 1 < loop.size(); ++i)
      if (keep[i]) s.push_back(loop[i]);
    if (s.size() >= 3) out.push_back(std::move(s));
  }
  return out;
}

Path simplify_polyline(const Path& line, double tolerance_mm) {
  if (line.size() < 3) return line;
  const double tol = tolerance_mm * kUnitsPerMm;
  std::vector<char> keep(line.size(), 0);
  keep.front() = keep.back() = 1;
  dp(line, 0, line.size() - 1, tol * tol, keep);
  Path s;
  for (size_t i = 0; i < line.size(); ++i)
    if (keep[i]) s.push_back(line[i]);
  return s;
}

ExPolygons simplify(const ExPolygons& es, double tolerance_mm) {
  // Simplify every ring, then union again so self-touching results are cleaned.
  return union_ex(simplify_rings(to_paths(es), tolerance_mm), pftEvenOdd);
}

}  // namespace curvy::geo
