#include "curvy/geometry/polyline_segments.hpp"

#include <numeric>
#include <utility>

namespace curvy::geo {

namespace {

std::vector<PolylineSegments::Segment> segments_of(const std::vector<std::vector<Vec2d>>& lines) {
  std::vector<PolylineSegments::Segment> out;
  for (uint32_t p = 0; p < lines.size(); ++p)
    for (size_t k = 1; k < lines[p].size(); ++k)
      if (norm(lines[p][k] - lines[p][k - 1]) > 1e-9) out.push_back({lines[p][k - 1], lines[p][k], p});
  return out;
}

std::vector<uint32_t> all_ids(size_t n) {
  std::vector<uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  return ids;
}

}  // namespace

PolylineSegments::PolylineSegments(std::vector<std::vector<Vec2d>> lines)
    : polylines(std::move(lines)), segments(segments_of(polylines)), grid(segments, all_ids(segments.size()), 1.0) {}

}  // namespace curvy::geo
