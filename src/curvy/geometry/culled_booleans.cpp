#include "curvy/geometry/culled_booleans.hpp"

namespace curvy::geo {

namespace {

std::vector<BBox2> boxes(const ExPolygons& es) {
  std::vector<BBox2> b;
  b.reserve(es.size());
  for (const auto& e : es) b.push_back(bbox(e));
  return b;
}

}  // namespace

bool boxes_overlap(const ExPolygons& a, const ExPolygons& b) {
  const BBox2 p = bbox(a), q = bbox(b);
  return p.min_x <= q.max_x && q.min_x <= p.max_x && p.min_y <= q.max_y && q.min_y <= p.max_y;
}

void split_near(const ExPolygons& subject, const ExPolygons& other, ExPolygons& near, ExPolygons& far,
                ExPolygons& other_near) {
  const auto ob = boxes(other);
  std::vector<char> used(other.size(), 0);
  for (const auto& e : subject) {
    const BBox2 b = bbox(e);
    bool any = false;
    for (size_t j = 0; j < ob.size(); ++j)
      if (b.overlaps(ob[j])) { any = true; used[j] = 1; }
    (any ? near : far).push_back(e);
  }
  for (size_t j = 0; j < other.size(); ++j)
    if (used[j]) other_near.push_back(other[j]);
}

ExPolygons difference_near(const ExPolygons& subject, const ExPolygons& clip) {
  if (subject.empty() || clip.empty()) return subject;
  ExPolygons near, far, clip_near;
  split_near(subject, clip, near, far, clip_near);
  if (near.empty()) return subject;
  ExPolygons out = difference_ex(near, clip_near);
  out.insert(out.end(), far.begin(), far.end());
  return out;
}

ExPolygons intersection_near(const ExPolygons& a, const ExPolygons& b) {
  if (a.empty() || b.empty()) return {};
  ExPolygons near, far, b_near;
  split_near(a, b, near, far, b_near);
  return near.empty() ? ExPolygons{} : intersection_ex(near, b_near);
}

ExPolygons union_near(const ExPolygons& a, const ExPolygons& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  ExPolygons near, far, b_near;
  split_near(a, b, near, far, b_near);
  // b's polygons far from a are still unioned among themselves (they may overlap).
  ExPolygons out = union_ex(near, b);
  out.insert(out.end(), far.begin(), far.end());
  return out;
}

ExPolygons near_box(const ExPolygons& es, BBox2 box, double margin_mm) {
  const Coord m = scaled(margin_mm);
  box.min_x -= m; box.min_y -= m; box.max_x += m; box.max_y += m;
  ExPolygons out;
  for (const auto& e : es)
    if (bbox(e).overlaps(box)) out.push_back(e);
  return out;
}

}  // namespace curvy::geo
