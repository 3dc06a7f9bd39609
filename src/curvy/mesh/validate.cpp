// Mesh validation and repair. See validate.hpp for the rules. Everything is
// O(F log F) (one sort of the 3F half-edges), with no per-face allocation.
#include "curvy/mesh/validate.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <numeric>

#include "curvy/core/error.hpp"

namespace curvy {

namespace {

/// A face is "zero area" below this fraction of the squared bbox diagonal.
/// Relative, so it means the same for a model in metres or in microns.
constexpr double kZeroAreaRel = 1e-12;
constexpr uint32_t kNone = UINT32_MAX;

uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

struct Bits3 {
  uint64_t x, y, z;
  bool operator==(const Bits3&) const = default;
};

Bits3 bits_of(const Vec3d& v) {
  // + 0.0 turns -0.0 into +0.0, so the two zeros weld.
  return {std::bit_cast<uint64_t>(v.x + 0.0), std::bit_cast<uint64_t>(v.y + 0.0),
          std::bit_cast<uint64_t>(v.z + 0.0)};
}

/// One directed half-edge of a face, keyed by its undirected edge.
struct HalfEdge {
  uint64_t key;   ///< (min vertex << 32) | max vertex
  uint32_t face;
  uint8_t slot;   ///< edge k goes from corner k to corner k+1
  bool forward;   ///< goes from the smaller to the larger vertex index
};

/// Undirected edges with the faces using them.
struct EdgeTable {
  std::vector<HalfEdge> half;      ///< sorted by key, then face
  std::vector<uint32_t> start;     ///< group g is half[start[g] .. start[g+1])
  std::vector<uint32_t> group_of;  ///< group of face-edge slot 3f+k
  uint32_t size(uint32_t g) const { return start[g + 1] - start[g]; }
  size_t groups() const { return start.size() - 1; }
};

EdgeTable build_edges(const std::vector<Face>& faces) {
  EdgeTable t;
  t.half.resize(faces.size() * 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (uint8_t k = 0; k < 3; ++k) {
      const uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      const uint64_t lo = std::min(a, b), hi = std::max(a, b);
      t.half[3 * f + k] = {(lo << 32) | hi, uint32_t(f), k, a < b};
    }
  // Counting sort by the smaller vertex (stable, so faces stay in order),
  // then a tiny insertion sort inside each vertex's bucket: much faster than
  // a comparison sort of all 3F half-edges, and fully deterministic.
  uint32_t nv = 0;
  for (const HalfEdge& h : t.half) nv = std::max(nv, uint32_t(h.key >> 32) + 1);
  std::vector<uint32_t> bucket(size_t(nv) + 1, 0);
  for (const HalfEdge& h : t.half) ++bucket[(h.key >> 32) + 1];
  for (size_t i = 1; i < bucket.size(); ++i) bucket[i] += bucket[i - 1];
  std::vector<HalfEdge> sorted(t.half.size());
  std::vector<uint32_t> fill(bucket.begin(), bucket.end() - 1);
  for (const HalfEdge& h : t.half) sorted[fill[h.key >> 32]++] = h;
  for (size_t b = 0; b < nv; ++b) {
    // Equal keys keep face order because the insertion sort is stable.
    for (uint32_t i = bucket[b] + 1; i < bucket[b + 1]; ++i) {
      const HalfEdge h = sorted[i];
      uint32_t j = i;
      for (; j > bucket[b] && sorted[j - 1].key > h.key; --j) sorted[j] = sorted[j - 1];
      sorted[j] = h;
    }
  }
  t.half = std::move(sorted);
  t.group_of.resize(t.half.size());
  for (uint32_t i = 0; i < t.half.size(); ++i) {
    if (i == 0 || t.half[i].key != t.half[i - 1].key) t.start.push_back(i);
    t.group_of[3 * size_t(t.half[i].face) + t.half[i].slot] = uint32_t(t.start.size() - 1);
  }
  t.start.push_back(uint32_t(t.half.size()));
  return t;
}

void check_fatal(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.faces.empty()) {
    throw Error(ErrorKind::BadInput, "mesh '" + source + "' has no faces; there is nothing to print");
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3d& v = mesh.vertices[i];
    if (!is_finite(v)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
      throw Error(ErrorKind::BadInput, "mesh '" + source + "': vertex " + std::to_string(i) +
                                           " has a non-finite coordinate " + buf +
                                           "; the file is damaged, re-export it");
    }
  }
  const size_t n = mesh.vertices.size();
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f])
      if (v >= n) {
        throw Error(ErrorKind::BadInput, "mesh '" + source + "': face " + std::to_string(f) +
                                             " refers to vertex " + std::to_string(v) + " but the mesh has " +
                                             std::to_string(n) + " vertices; the file is damaged, re-export it");
      }
}

/// Removes faces with a repeated vertex and later copies of the same vertex set.
void remove_degenerate_and_duplicates(TriangleMesh& mesh, ValidationReport& r) {
  std::vector<uint64_t> table(std::bit_ceil(std::max<size_t>(16, mesh.faces.size() * 2)), 0);
  std::vector<Face> keys;  // sorted triples of kept faces, indexed by slot value - 1
  keys.reserve(mesh.faces.size());
  const size_t mask = table.size() - 1;
  size_t out = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    Face s = mesh.faces[f];
    if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2]) {
      ++r.degenerate_faces;
      continue;
    }
    std::sort(s.begin(), s.end());
    size_t h = size_t(mix((uint64_t(s[0]) << 42) ^ (uint64_t(s[1]) << 21) ^ s[2])) & mask;
    bool dup = false;
    for (; table[h] != 0; h = (h + 1) & mask)
      if (keys[table[h] - 1] == s) {
        dup = true;
        break;
      }
    if (dup) {
      ++r.duplicate_faces;
      continue;
    }
    keys.push_back(s);
    table[h] = keys.size();
    mesh.faces[out++] = mesh.faces[f];
  }
  mesh.faces.resize(out);
}

/// Removes zero-area faces unless that would open the mesh (an edge of the
/// face shared with exactly one other face would become a boundary edge).
/// Returns true when faces were removed (the edge table is then stale).
bool remove_zero_area(TriangleMesh& mesh, const EdgeTable& et, ValidationReport& r) {
  const double d = mesh.bbox().diagonal();
  const double min_area = kZeroAreaRel * d * d;
  std::vector<char> remove(mesh.faces.size(), 0);
  bool any = false;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!(mesh.face_area(f) < min_area)) continue;
    bool needed = false;
    for (size_t k = 0; k < 3; ++k) needed |= et.size(et.group_of[3 * f + k]) == 2;
    if (needed) {
      ++r.zero_area_faces_kept;
    } else {
      remove[f] = 1;
      any = true;
      ++r.degenerate_faces;
    }
  }
  if (any) {
    size_t out = 0;
    for (size_t f = 0; f < mesh.faces.size(); ++f)
      if (!remove[f]) mesh.faces[out++] = mesh.faces[f];
    mesh.faces.resize(out);
  }
  return any;
}

void flip(Face& f) { std::swap(f[1], f[2]); }

/// Makes every edge-connected patch (over manifold edges) consistently
/// oriented, flipping the minority so the fewest faces change.
void orient_patches(TriangleMesh& mesh, const EdgeTable& et, ValidationReport& r) {
  const size_t nf = mesh.faces.size();
  std::vector<int8_t> state(nf, -1);  // -1 unvisited, 0 keep, 1 flip
  std::vector<uint32_t> patch, queue;
  for (size_t seed = 0; seed < nf; ++seed) {
    if (state[seed] >= 0) continue;
    patch.clear();
    queue.assign(1, uint32_t(seed));
    state[seed] = 0;
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const uint32_t f = queue[qi];
      patch.push_back(f);
      for (size_t k = 0; k < 3; ++k) {
        const uint32_t g = et.group_of[3 * size_t(f) + k];
        if (et.size(g) != 2) continue;
        const HalfEdge& a = et.half[et.start[g]];
        const HalfEdge& b = et.half[et.start[g] + 1];
        const HalfEdge& mine = a.face == f ? a : b;
        const HalfEdge& other = a.face == f ? b : a;
        if (state[other.face] >= 0) continue;  // conflicts (non-orientable) are left as they are
        const bool consistent = mine.forward != other.forward;
        state[other.face] = int8_t(state[f] ^ (consistent ? 0 : 1));
        queue.push_back(other.face);
      }
    }
    size_t ones = 0;
    for (uint32_t f : patch) ones += size_t(state[f]);
    const int8_t to_flip = ones * 2 > patch.size() ? 0 : 1;
    for (uint32_t f : patch)
      if (state[f] == to_flip) {
        flip(mesh.faces[f]);
        ++r.flipped_faces;
      }
  }
}

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

/// Counts shells (faces joined by any shared edge) and turns closed shells
/// with negative signed volume inside out.
void fix_shells(TriangleMesh& mesh, const EdgeTable& et, ValidationReport& r) {
  const size_t nf = mesh.faces.size();
  std::vector<uint32_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t g = 0; g < et.groups(); ++g) {
    const uint32_t s = et.start[g], n = et.size(uint32_t(g));
    if (n == 1) ++r.boundary_edges;
    if (n > 2) ++r.non_manifold_edges;
    const uint32_t r0 = find_root(parent, et.half[s].face);
    for (uint32_t i = 1; i < n; ++i) {
      const uint32_t ri = find_root(parent, et.half[s + i].face);
      if (ri != r0) parent[ri] = r0;
    }
  }
  std::vector<uint32_t> shell_of(nf), root_to_shell(nf, kNone);
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t root = find_root(parent, uint32_t(f));
    if (root_to_shell[root] == kNone) root_to_shell[root] = uint32_t(r.shells++);
    shell_of[f] = root_to_shell[root];
  }
  std::vector<char> closed(r.shells, 1);
  for (size_t g = 0; g < et.groups(); ++g)
    if (et.size(uint32_t(g)) != 2)
      for (uint32_t i = et.start[g]; i < et.start[g + 1]; ++i) closed[shell_of[et.half[i].face]] = 0;
  // Volumes relative to the bbox centre, to keep the sums well conditioned.
  const Vec3d c = mesh.bbox().center();
  std::vector<double> volume(r.shells, 0.0);
  for (size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    volume[shell_of[f]] += dot(mesh.vertices[t[0]] - c, cross(mesh.vertices[t[1]] - c, mesh.vertices[t[2]] - c));
  }
  for (size_t s = 0; s < r.shells; ++s)
    if (closed[s] && volume[s] < 0) ++r.inverted_shells;
  if (r.inverted_shells == 0) return;
  for (size_t f = 0; f < nf; ++f)
    if (closed[shell_of[f]] && volume[shell_of[f]] < 0) flip(mesh.faces[f]);
}

}  // namespace

void weld_vertices(TriangleMesh& mesh) {
  const size_t n = mesh.vertices.size();
  const bool has_quality = mesh.quality.size() == n && n > 0;
  std::vector<uint32_t> table(std::bit_ceil(std::max<size_t>(16, n * 2)), kNone);
  const size_t mask = table.size() - 1;
  std::vector<uint32_t> remap(n);
  std::vector<Vec3d> verts;
  std::vector<float> quality;
  verts.reserve(n);
  if (has_quality) quality.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Bits3 b = bits_of(mesh.vertices[i]);
    size_t h = size_t(mix(b.x ^ mix(b.y ^ mix(b.z)))) & mask;
    while (table[h] != kNone && !(bits_of(verts[table[h]]) == b)) h = (h + 1) & mask;
    if (table[h] == kNone) {
      table[h] = uint32_t(verts.size());
      verts.push_back(mesh.vertices[i]);
      if (has_quality) quality.push_back(mesh.quality[i]);
    }
    remap[i] = table[h];
  }
  for (Face& f : mesh.faces)
    for (uint32_t& v : f)
      if (v < n) v = remap[v];  // out-of-range indices are left for validation to report
  mesh.vertices = std::move(verts);
  if (has_quality) mesh.quality = std::move(quality);
}

ValidationReport validate_and_repair(TriangleMesh& mesh, const std::string& source) {
  check_fatal(mesh, source);
  ValidationReport r;
  remove_degenerate_and_duplicates(mesh, r);
  if (mesh.faces.empty()) {
    throw Error(ErrorKind::BadInput, "mesh '" + source + "': all " + std::to_string(r.degenerate_faces) +
                                         " faces are degenerate; there is nothing to print");
  }
  EdgeTable et = build_edges(mesh.faces);
  if (remove_zero_area(mesh, et, r)) {
    if (mesh.faces.empty()) {
      throw Error(ErrorKind::BadInput, "mesh '" + source + "': all faces have zero area; there is nothing to print");
    }
    et = build_edges(mesh.faces);
  }
  orient_patches(mesh, et, r);
  fix_shells(mesh, et, r);
  r.vertices = mesh.vertices.size();
  r.faces = mesh.faces.size();
  return r;
}

std::vector<std::string> ValidationReport::messages() const {
  std::vector<std::string> m;
  auto n = [](size_t v) { return std::to_string(v); };
  if (degenerate_faces)
    m.push_back("repaired: removed " + n(degenerate_faces) + " degenerate faces (repeated vertex or zero area)");
  if (duplicate_faces) m.push_back("repaired: removed " + n(duplicate_faces) + " duplicate faces");
  if (flipped_faces) m.push_back("repaired: flipped " + n(flipped_faces) + " faces to agree with their neighbours");
  if (inverted_shells)
    m.push_back("repaired: turned " + n(inverted_shells) + " closed shells inside out (they had negative volume)");
  if (zero_area_faces_kept)
    m.push_back("note: kept " + n(zero_area_faces_kept) +
                " zero-area faces because removing them would open the mesh");
  if (boundary_edges)
    m.push_back("warning: " + n(boundary_edges) +
                " boundary edges (the mesh has holes); open contours will be closed when slicing");
  if (non_manifold_edges)
    m.push_back("warning: " + n(non_manifold_edges) +
                " non-manifold edges (used by more than two faces); slicing may give unexpected contours");
  return m;
}

}  // namespace curvy
