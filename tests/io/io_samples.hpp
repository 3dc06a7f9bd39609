#pragma once
// Small mesh files made byte by byte by the tests (independently of our writers).
#include <string>

#include "curvy/core/vec.hpp"
#include "io_test_util.hpp"

namespace curvy::test::samples {

// Unit cube corners (i&1, i&2, i&4) and its faces as quads, counter-clockwise from outside.
inline const uint32_t kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
inline Vec3d corner(uint32_t i) { return {double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)}; }

inline std::string cube_triangles_ascii_stl() {
  std::string s = "solid cube\n";
  for (const auto& q : kQuads)
    for (int t = 0; t < 2; ++t) {
      const uint32_t v[3] = {q[0], q[1 + t], q[2 + t]};
      s += "  facet normal 0 0 0\n    outer loop\n";
      for (uint32_t i : v) {
        const Vec3d c = corner(i);
        s += "      vertex " + std::to_string(c.x) + " " + std::to_string(c.y) + " " + std::to_string(c.z) + "\n";
      }
      s += "    endloop\n  endfacet\n";
    }
  return s + "endsolid cube\n";
}

inline std::string cube_binary_stl(const std::string& header_text) {
  std::string s(80, ' ');
  std::copy(header_text.begin(), header_text.end(), s.begin());
  put<uint32_t>(s, 12);
  for (const auto& q : kQuads)
    for (int t = 0; t < 2; ++t) {
      for (int k = 0; k < 3; ++k) put<float>(s, 0.f);
      for (uint32_t i : {q[0], q[1 + t], q[2 + t]}) {
        const Vec3d c = corner(i);
        put<float>(s, float(c.x));
        put<float>(s, float(c.y));
        put<float>(s, float(c.z));
      }
      put<uint16_t>(s, 0);
    }
  return s;
}

/// A cube PLY with mixed vertex property types, quality, extra properties and
/// an extra element with a list after the faces (which must be skipped).
inline std::string cube_ply(const std::string& format) {
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  const float quality[8] = {0.f, 0.0625f, 0.25f, 0.5f, 0.75f, 1.f, 0.875f, 0.125f};
  std::string s = "ply\nformat " + format + " 1.0\ncomment made by the test\n"
                  "element vertex 8\nproperty float nx\nproperty double x\nproperty float32 y\n"
                  "property int16 z\nproperty uchar red\nproperty float quality\n"
                  "element face 6\nproperty uchar flags\nproperty list uint8 int vertex_indices\n"
                  "element material 2\nproperty list ushort uint ids\nproperty char tag\nend_header\n";
  for (uint32_t i = 0; i < 8; ++i) {
    const Vec3d c = corner(i);
    if (ascii) {
      s += "0 " + std::to_string(c.x) + " " + std::to_string(c.y) + " " + std::to_string(int(c.z)) + " 255 " +
           std::to_string(quality[i]) + "\n";
    } else {
      put<float>(s, 0.f, big);
      put<double>(s, c.x, big);
      put<float>(s, float(c.y), big);
      put<int16_t>(s, int16_t(c.z), big);
      put<uint8_t>(s, 255, big);
      put<float>(s, quality[i], big);
    }
  }
  for (const auto& q : kQuads) {
    if (ascii) {
      s += "7 4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "\n";
    } else {
      put<uint8_t>(s, 7, big);
      put<uint8_t>(s, 4, big);
      for (uint32_t i : q) put<int32_t>(s, int32_t(i), big);
    }
  }
  for (int m = 0; m < 2; ++m) {
    if (ascii) {
      s += "3 1 2 3 -1\n";
    } else {
      put<uint16_t>(s, 3, big);
      for (uint32_t k = 0; k < 3; ++k) put<uint32_t>(s, k, big);
      put<int8_t>(s, -1, big);
    }
  }
  return s;
}


}  // namespace curvy::test::samples
