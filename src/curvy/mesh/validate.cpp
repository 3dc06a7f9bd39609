// Mesh validation and repair. See validate.hpp for the rules. Everything is
// O(V + F): the edges come from the mesh topology (counting sorts).
#include "curvy/mesh/validate.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "curvy/core/error.hpp"
#include "curvy/mesh/topology.hpp"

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
/// Returns true when faces were removed (the topology is then stale).
bool remove_zero_area(TriangleMesh& mesh, const MeshTopology& topo, ValidationReport& r) {
  const double d = mesh.bbox().diagonal();
  const double min_area = kZeroAreaRel * d * d;
  std::vector<char> remove(mesh.faces.size(), 0);
  bool any = false;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!(mesh.face_area(f) < min_area)) continue;
    bool needed = false;
    for (size_t k = 0; k < 3; ++k) needed |= topo.edge_face_count(topo.side_edge(3 * f + k)) == 2;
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
/// oriented, flipping the minority so the fewest faces change. Directions are
/// read from the topology's snapshot of the faces, taken before any flip.
void orient_patches(TriangleMesh& mesh, const MeshTopology& topo, ValidationReport& r) {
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
        const uint32_t e = topo.side_edge(3 * size_t(f) + k);
        if (topo.edge_kind(e) != EdgeKind::Manifold) continue;
        const auto sides = topo.edge_sides(e);
        const uint32_t mine = sides[0] / 3 == f ? sides[0] : sides[1];
        const uint32_t other = sides[0] / 3 == f ? sides[1] : sides[0];
        if (state[other / 3] >= 0) continue;  // conflicts (non-orientable) are left as they are
        // Consistent neighbours run along their shared edge in opposite directions.
        const bool consistent = topo.side_tail(mine) != topo.side_tail(other);
        state[other / 3] = int8_t(state[f] ^ (consistent ? 0 : 1));
        queue.push_back(other / 3);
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

// Crossings of the ray from `p` along `d` with `faces` (Moller-Trumbore), or -1
// when the ray passes within a hair of an edge or a vertex, or starts on a face,
// where the count would be ambiguous.
long ray_crossings(const TriangleMesh& mesh, const std::vector<uint32_t>& faces, const Vec3d& p, const Vec3d& d) {
  constexpr double kEdge = 1e-9;
  long n = 0;
  for (const uint32_t f : faces) {
    const Face& t = mesh.faces[f];
    const Vec3d a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Vec3d h = cross(d, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-300) continue;  // parallel to the face
    const Vec3d s = p - a;
    const double u = dot(s, h) / det;
    if (u < -kEdge || u > 1 + kEdge) continue;
    const Vec3d q = cross(s, e1);
    const double v = dot(d, q) / det;
    if (v < -kEdge || u + v > 1 + kEdge) continue;
    const double dist = dot(e2, q) / det;
    if (dist < -kEdge * norm(e1)) continue;
    if (u < kEdge || v < kEdge || u + v > 1 - kEdge || dist < kEdge * norm(e1)) return -1;
    ++n;
  }
  return n;
}

// Whether `p` lies inside the closed shell `faces`: ray parity, along skew
// directions (no simple ratio to the axes, so rays of grid-aligned models miss
// their edges), the next one when a ray grazes an edge.
bool inside_shell(const TriangleMesh& mesh, const std::vector<uint32_t>& faces, const Vec3d& p) {
  static const Vec3d dirs[] = {{0.7548776662466927, 0.5698402909980532, 0.3247179572447460},
                               {-0.3090169943749474, 0.8090169943749475, 0.5},
                               {0.5773502691896258, -0.6324555320336759, 0.5163977794943222}};
  for (const Vec3d& d : dirs) {
    const long n = ray_crossings(mesh, faces, p, d);
    if (n >= 0) return n % 2 == 1;
  }
  return false;  // every ray grazed an edge: not counted as nested
}

// Probe points of a shell: its extreme vertices along each axis (the ones that
// leave a containing shell first if the two overlap instead of nesting).
std::vector<Vec3d> shell_probes(const TriangleMesh& mesh, const std::vector<uint32_t>& faces) {
  std::vector<Vec3d> probes(6, mesh.vertices[mesh.faces[faces[0]][0]]);
  for (const uint32_t f : faces)
    for (const uint32_t v : mesh.faces[f]) {
      const Vec3d& x = mesh.vertices[v];
      for (int k = 0; k < 3; ++k) {
        if (x[k] < probes[size_t(2 * k)][k]) probes[size_t(2 * k)] = x;
        if (x[k] > probes[size_t(2 * k + 1)][k]) probes[size_t(2 * k + 1)] = x;
      }
    }
  return probes;
}

// Work limit of the nesting test (face tests): beyond it shells keep the plain
// rule (positive volume), so thousands of small shells cannot make repair quadratic.
constexpr double kMaxNestingTests = 2e8;

// How many other closed shells contain each closed shell: all its probe points
// inside (odd ray parity) and its box within theirs. Overlapping bodies, whose
// probes are not all inside, do not count as nested.
std::vector<size_t> nesting_depths(const TriangleMesh& mesh, const std::vector<std::vector<uint32_t>>& faces_of,
                                   const std::vector<char>& closed) {
  const size_t ns = faces_of.size();
  std::vector<BBox3d> box(ns);
  for (size_t s = 0; s < ns; ++s)
    for (const uint32_t f : faces_of[s])
      for (const uint32_t v : mesh.faces[f]) box[s].add(mesh.vertices[v]);
  auto within = [&](size_t a, size_t b) {  // a's box inside b's
    return box[b].min.x <= box[a].min.x && box[b].min.y <= box[a].min.y && box[b].min.z <= box[a].min.z &&
           box[a].max.x <= box[b].max.x && box[a].max.y <= box[b].max.y && box[a].max.z <= box[b].max.z;
  };
  std::vector<std::pair<size_t, size_t>> candidates;  // (inner, outer)
  double work = 0;
  for (size_t a = 0; a < ns; ++a)
    for (size_t b = 0; b < ns && closed[a]; ++b)
      if (a != b && closed[b] && within(a, b) && !within(b, a)) {
        candidates.push_back({a, b});
        work += 6.0 * double(faces_of[b].size());  // one ray per probe, as a rule
      }
  std::vector<size_t> depth(ns, 0);
  if (work > kMaxNestingTests) return depth;
  for (const auto& [a, b] : candidates) {
    bool inside = true;
    for (const Vec3d& p : shell_probes(mesh, faces_of[a])) inside = inside && inside_shell(mesh, faces_of[b], p);
    if (inside) ++depth[a];
  }
  return depth;
}

/// Counts shells (faces joined by any shared edge) and orients closed shells by
/// their nesting: a shell inside an even number of others is an outer surface
/// and is turned to face out; one inside an odd number that faces in is a
/// cavity and kept, so a hollow part keeps its cavity.
void fix_shells(TriangleMesh& mesh, const MeshTopology& topo, ValidationReport& r) {
  const size_t nf = mesh.faces.size();
  std::vector<uint32_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0u);
  r.boundary_edges = topo.boundary_edge_count();
  r.non_manifold_edges = topo.non_manifold_edge_count();
  for (uint32_t e = 0; e < topo.edge_count(); ++e) {
    const auto sides = topo.edge_sides(e);
    const uint32_t r0 = find_root(parent, sides[0] / 3);
    for (size_t i = 1; i < sides.size(); ++i) {
      const uint32_t ri = find_root(parent, sides[i] / 3);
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
  for (uint32_t e = 0; e < topo.edge_count(); ++e)
    if (topo.edge_kind(e) != EdgeKind::Manifold)
      for (const uint32_t side : topo.edge_sides(e)) closed[shell_of[side / 3]] = 0;
  // Volumes relative to the bbox centre, to keep the sums well conditioned.
  const Vec3d c = mesh.bbox().center();
  std::vector<double> volume(r.shells, 0.0);
  std::vector<std::vector<uint32_t>> faces_of(r.shells);
  for (size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    volume[shell_of[f]] += dot(mesh.vertices[t[0]] - c, cross(mesh.vertices[t[1]] - c, mesh.vertices[t[2]] - c));
    faces_of[shell_of[f]].push_back(uint32_t(f));
  }
  const std::vector<size_t> depth =
      r.shells > 1 ? nesting_depths(mesh, faces_of, closed) : std::vector<size_t>(r.shells, 0);
  std::vector<char> flip_shell(r.shells, 0);
  for (size_t s = 0; s < r.shells; ++s) {
    // Even depth must face out. At odd depth an inward shell is a cavity and
    // kept; an outward one is left too: files mean a union by it (PrusaSlicer's
    // extruder_idler.obj has two such blocks inside its part), not a hole.
    const bool even = depth[s] % 2 == 0;
    flip_shell[s] = closed[s] && even && volume[s] < 0;
    if (flip_shell[s]) ++r.inverted_shells;
    if (closed[s] && !even && volume[s] < 0) ++r.cavities;
  }
  if (r.inverted_shells == 0) return;
  for (size_t f = 0; f < nf; ++f)
    if (flip_shell[shell_of[f]]) flip(mesh.faces[f]);
}

}  // namespace

WeldReport weld_vertices(TriangleMesh& mesh) {
  WeldReport w;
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
    } else if (has_quality && quality[table[h]] != mesh.quality[i]) {
      const float kept = quality[table[h]], dropped = mesh.quality[i];
      if (w.quality_conflicts++ == 0) {
        w.first_position = mesh.vertices[i];
        w.first_kept = kept;
        w.first_dropped = dropped;
      }
      w.largest_difference = std::max(w.largest_difference, std::abs(kept - dropped));
    }
    remap[i] = table[h];
  }
  for (Face& f : mesh.faces)
    for (uint32_t& v : f)
      if (v < n) v = remap[v];  // out-of-range indices are left for validation to report
  mesh.vertices = std::move(verts);
  if (has_quality) mesh.quality = std::move(quality);
  return w;
}

ValidationReport validate_and_repair(TriangleMesh& mesh, const std::string& source) {
  check_fatal(mesh, source);
  ValidationReport r;
  remove_degenerate_and_duplicates(mesh, r);
  if (mesh.faces.empty()) {
    throw Error(ErrorKind::BadInput, "mesh '" + source + "': all " + std::to_string(r.degenerate_faces) +
                                         " faces are degenerate; there is nothing to print");
  }
  MeshTopology topo(mesh);
  if (remove_zero_area(mesh, topo, r)) {
    if (mesh.faces.empty()) {
      throw Error(ErrorKind::BadInput, "mesh '" + source + "': all faces have zero area; there is nothing to print");
    }
    topo = MeshTopology(mesh);
  }
  orient_patches(mesh, topo, r);
  fix_shells(mesh, topo, r);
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
    m.push_back("repaired: turned " + n(inverted_shells) +
                " closed shells inside out (a shell inside an even number of others must face outwards, "
                "inside an odd number (a cavity) inwards)");
  if (cavities) m.push_back("note: " + n(cavities) + " closed shells lie inside another one: printed as cavities");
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
