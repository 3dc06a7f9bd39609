// Phase 2, stripes placement (stripes.hpp): the phase field of a layer and its level set.
#include "curvy/toolpath/curvy/stripes.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace curvy::curvy_phase {

geo::ExPolygons line_domain(const geo::ExPolygons& inner, double h) { return geo::offset_ex(inner, 1.01 * h); }

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// Inverse power iterations of each island's solve (towards its smallest eigenvector).
constexpr int kInverseIterations = 6;
// The level sets' density against d_sep. Where the field turns, the least-squares phase
// stretches a little (its gradient falls short of π/d_sep) and leaves gaps over d_max;
// denser stripes (1.06) kept most of them closed, at the cost of material everywhere.
// Since the gap teeth close them where the object needs it (gap_teeth.hpp), 1.0: against
// 1.03 and 1.06 on the shared models, less material and support time on most, more paths
// on a few (docs/benchmarks.md).
constexpr double kStripeDensity = 1.0;
// Shift of the connection Laplacian: makes it definite on islands with no carried node.
constexpr double kShift = 1e-6;

Vec2d across(float ang) { return {std::cos(double(ang)), std::sin(double(ang))}; }

float wrap_half_turn(double a) {
  a = std::fmod(a, std::numbers::pi);
  if (a < 0) a += std::numbers::pi;
  return float(a >= std::numbers::pi ? 0.0 : a);
}

// Whether two nodes' sheets are opposite (their across vectors more than a quarter turn
// apart): a value is read conjugated from one into the other.
bool opposite_sheets(float ang_a, float ang_b) { return dot(across(ang_a), across(ang_b)) < 0; }

// Calls f(x, y, m) for the 4-neighbours (x, y) = node m of node k on the lattice, in the
// order +x, -x, +y, -y.
template <class F>
void for_each_neighbour(const PhaseField& ph, size_t k, F f) {
  const int x = int(k % size_t(ph.nx)), y = int(k / size_t(ph.nx));
  const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
  for (const auto& q : nb)
    if (q[0] >= 0 && q[1] >= 0 && q[0] < ph.nx && q[1] < ph.ny) f(q[0], q[1], ph.index(q[0], q[1]));
}

// The 2x2 map from node a's value to node b's expected one along the edge a -> b
// (b - a = step): rotation by the phase gained, then a conjugation where b's sheet is the
// opposite of a's.
struct EdgeMap {
  double c = 1, s = 0;
  bool flip = false;
  // M·(x, y)
  Vec2d apply(double x, double y) const {
    const double rx = c * x - s * y, ry = s * x + c * y;
    return flip ? Vec2d{rx, -ry} : Vec2d{rx, ry};
  }
  // Mᵀ·(x, y)
  Vec2d apply_t(double x, double y) const {
    if (flip) y = -y;
    return {c * x + s * y, -s * x + c * y};
  }
};

EdgeMap edge_map(float ang_a, float ang_b, double freq_a, double freq_b, const Vec2d& step) {
  const Vec2d ua = across(ang_a), ub0 = across(ang_b);
  EdgeMap m;
  m.flip = opposite_sheets(ang_a, ang_b);
  Vec2d u = ua + (m.flip ? ub0 * -1.0 : ub0);
  const double n = norm(u);
  u = n > 1e-12 ? u * (1.0 / n) : ua;
  const double w = kTwoPi * 0.5 * (freq_a + freq_b) * dot(u, step);
  m.c = std::cos(w);
  m.s = std::sin(w);
  return m;
}

struct Lattice {
  PhaseField ph;
  std::vector<uint8_t> look;   // a lookahead node (add_lookahead): solved, then dropped
  std::vector<uint8_t> fixed;  // keeps the value of the layer above
  std::vector<float> freq;     // 1 / d_sep
};

// The raster whose cell centres are the lattice nodes (ix0 + x, iy0 + y)·h.
geo::RasterGrid node_grid(int ix0, int iy0, int nx, int ny, double h) {
  geo::RasterGrid g;
  g.cell = h;
  g.x0 = (ix0 - 0.5) * h;
  g.y0 = (iy0 - 0.5) * h;
  g.nx = nx;
  g.ny = ny;
  return g;
}

// The layer's own lattice: its line domain's nodes set (grown by `margin_mm` for the
// lookahead), every value still zero.
Lattice layer_nodes(const geo::ExPolygons& dom, double h, double margin_mm = 0) {
  Lattice L;
  PhaseField& ph = L.ph;
  ph.h = h;
  const geo::BBox2 bb = geo::bbox(dom);
  const int m = int(std::ceil(margin_mm / h));
  ph.ix0 = int(std::floor(geo::unscaled(bb.min_x) / h)) - 1 - m;
  ph.iy0 = int(std::floor(geo::unscaled(bb.min_y) / h)) - 1 - m;
  ph.nx = int(std::ceil(geo::unscaled(bb.max_x) / h)) + 2 + m - ph.ix0;
  ph.ny = int(std::ceil(geo::unscaled(bb.max_y) / h)) + 2 + m - ph.iy0;
  ph.set = geo::rasterize(node_grid(ph.ix0, ph.iy0, ph.nx, ph.ny, h), dom);
  ph.psi.assign(ph.size(), {0.0f, 0.0f});
  ph.amp.assign(ph.size(), 0.0f);
  ph.ang.assign(ph.size(), 0.0f);
  L.fixed.assign(ph.size(), 0);
  L.freq.assign(ph.size(), 0.0f);
  return L;
}

// B's across angle at q, as the lattice stores it: [0, π).
float across_angle(const BidirectionalField& B, const Vec2d& q) {
  const Vec2d d = B.direction(q);
  return wrap_half_turn(std::atan2(d.y, d.x) + 0.5 * std::numbers::pi);
}

// Two lines per period (phase_lines): the phase turns by π per d_sep.
float stripe_freq(const SpacingField& sp, const Vec2d& q) { return float(0.5 * kStripeDensity / sp.d_sep(q)); }

// The lookahead (StackOwners): the nodes of the layers just below that they will own, within
// reach of this layer's domain, join the solve as free nodes with their owners' B and this
// layer's d_sep; they are dropped after it (L.look).
void add_lookahead(Lattice& L, const StackOwners& st, const SpacingField& spacing, size_t i) {
  PhaseField& ph = L.ph;
  L.look.assign(ph.size(), 0);
  std::vector<int> dist(ph.size(), -1);
  std::vector<size_t> queue;
  // From the free nodes: the lookahead serves their solve (a layer that carries all its
  // nodes solves nothing, and reads none).
  for (size_t k = 0; k < ph.size(); ++k)
    if (ph.set[k] && !L.fixed[k]) { dist[k] = 0; queue.push_back(k); }
  const int reach = int(std::ceil(st.reach_mm / ph.h));
  const int32_t lo = int32_t(i) - int32_t(st.layers);
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    const size_t k = queue[qi];
    if (dist[k] >= reach) continue;
    for_each_neighbour(ph, k, [&](int x, int y, size_t m) {
      if (dist[m] >= 0) return;
      const int sx = ph.ix0 + x - st.ix0, sy = ph.iy0 + y - st.iy0;
      if (sx < 0 || sy < 0 || sx >= st.nx || sy >= st.ny) return;
      const size_t a = size_t(sy) * size_t(st.nx) + size_t(sx);
      const int32_t ow = st.owner[a];
      if (ow < lo || ow >= int32_t(i)) return;
      dist[m] = dist[k] + 1;
      L.look[m] = 1;
      ph.set[m] = 1;
      ph.ang[m] = st.ang[a];
      L.freq[m] = stripe_freq(spacing, ph.at(x, y));
      queue.push_back(m);
    });
  }
}

// On the run's lattice, su.phase_h: the line domain the fields hold was made for it.
Lattice make_lattice(const Setup& su, const Prep& pr, const PhaseField* above, const StackOwners* stack) {
  const LayerFields& f = *pr.f;
  const double h = su.phase_h;
  Lattice L = layer_nodes(f.line_dom.empty() ? line_domain(f.inner, h) : f.line_dom, h, stack ? stack->reach_mm : 0.0);
  PhaseField& ph = L.ph;
  const SpacingField spacing{&f.g, pr.D.get(), su.d_min, su.d_max};
  const std::vector<uint8_t> in_e =
      geo::rasterize(node_grid(ph.ix0, ph.iy0, ph.nx, ph.ny, h), su.support.layers[f.i].E);
  for (int y = 0; y < ph.ny; ++y)
    for (int x = 0; x < ph.nx; ++x) {
      const size_t k = ph.index(x, y);
      if (!ph.set[k]) continue;
      L.freq[k] = stripe_freq(spacing, ph.at(x, y));
      if (above && !in_e[k]) {
        const int ax = ph.ix0 + x - above->ix0, ay = ph.iy0 + y - above->iy0;
        if (ax >= 0 && ay >= 0 && ax < above->nx && ay < above->ny && above->set[above->index(ax, ay)]) {
          const size_t a = above->index(ax, ay);
          L.fixed[k] = 1;
          ph.psi[k] = above->psi[a];
          ph.amp[k] = above->amp[a];
          ph.ang[k] = above->ang[a];
          continue;
        }
      }
      ph.ang[k] = across_angle(f.B, ph.at(x, y));
    }
  if (stack) add_lookahead(L, *stack, spacing, f.i);
  return L;
}

// The free nodes: their unknowns (var: node -> index, -1 for fixed or unset nodes) and their
// islands (4-neighbours), with whether each island touches a fixed node.
struct FreeNodes {
  std::vector<int> var, comp;
  std::vector<uint8_t> anchored;  // per island
  int n = 0;
};

FreeNodes free_nodes(const Lattice& L) {
  const PhaseField& ph = L.ph;
  FreeNodes fr;
  fr.var.assign(ph.size(), -1);
  for (size_t k = 0; k < ph.size(); ++k)
    if (ph.set[k] && !L.fixed[k]) fr.var[k] = fr.n++;
  fr.comp.assign(size_t(fr.n), -1);
  std::vector<size_t> stack;
  for (size_t k0 = 0; k0 < ph.size(); ++k0) {
    if (fr.var[k0] < 0 || fr.comp[size_t(fr.var[k0])] >= 0) continue;
    const int c = int(fr.anchored.size());
    fr.anchored.push_back(0);
    fr.comp[size_t(fr.var[k0])] = c;
    stack.push_back(k0);
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      for_each_neighbour(ph, k, [&](int, int, size_t m) {
        if (!ph.set[m]) return;
        if (L.fixed[m]) { fr.anchored[size_t(c)] = 1; return; }
        if (fr.comp[size_t(fr.var[m])] < 0) { fr.comp[size_t(fr.var[m])] = c; stack.push_back(m); }
      });
    }
  }
  return fr;
}

// The normal equations of min Σ_edges |psi_b - M_ab psi_a|² over the free nodes, the fixed
// ones as boundary values (their terms in b), shifted by kShift.
void assemble(const Lattice& L, const FreeNodes& fr, Eigen::SparseMatrix<double>& A, Eigen::VectorXd& b) {
  const PhaseField& ph = L.ph;
  const int n = fr.n;
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(size_t(n) * 20);
  b = Eigen::VectorXd::Zero(2 * n);
  auto block = [&](int r, int c, double m00, double m01, double m10, double m11) {
    T.emplace_back(2 * r, 2 * c, m00); T.emplace_back(2 * r, 2 * c + 1, m01);
    T.emplace_back(2 * r + 1, 2 * c, m10); T.emplace_back(2 * r + 1, 2 * c + 1, m11);
  };
  for (int i = 0; i < n; ++i) block(i, i, kShift, 0, 0, kShift);
  for (int y = 0; y < ph.ny; ++y)
    for (int x = 0; x < ph.nx; ++x) {
      const size_t a = ph.index(x, y);
      if (!ph.set[a]) continue;
      for (int dir = 0; dir < 2; ++dir) {
        const int bx = x + (dir == 0), by = y + (dir == 1);
        if (bx >= ph.nx || by >= ph.ny) continue;
        const size_t bn = ph.index(bx, by);
        const int va = fr.var[a], vb = fr.var[bn];
        if (!ph.set[bn] || (va < 0 && vb < 0)) continue;
        const Vec2d step{dir == 0 ? ph.h : 0.0, dir == 1 ? ph.h : 0.0};
        const EdgeMap M = edge_map(ph.ang[a], ph.ang[bn], L.freq[a], L.freq[bn], step);
        // M as a matrix: columns are M·e_x and M·e_y.
        const Vec2d m0 = M.apply(1, 0), m1 = M.apply(0, 1);
        if (va >= 0) block(va, va, 1, 0, 0, 1);
        if (vb >= 0) block(vb, vb, 1, 0, 0, 1);
        if (va >= 0 && vb >= 0) {
          block(vb, va, -m0.x, -m1.x, -m0.y, -m1.y);  // -M
          block(va, vb, -m0.x, -m0.y, -m1.x, -m1.y);  // -Mᵀ
        } else if (va >= 0) {  // b fixed: gradient term Mᵀ psi_b
          const Vec2d r = M.apply_t(ph.psi[bn].real(), ph.psi[bn].imag());
          b[2 * va] += r.x; b[2 * va + 1] += r.y;
        } else {  // a fixed: M psi_a
          const Vec2d r = M.apply(ph.psi[a].real(), ph.psi[a].imag());
          b[2 * vb] += r.x; b[2 * vb + 1] += r.y;
        }
      }
    }
  A.resize(2 * n, 2 * n);
  A.setFromTriplets(T.begin(), T.end());
}

// The start of the inverse iterations on the islands with no fixed node: the phase
// integrated along a breadth-first tree of each (exact where the field allows lines d_sep
// apart). A random start converges slowly where an island is two halves joined by a narrow
// neck (two nearly equal eigenvalues), and leaves a seam of mismatched phase between them.
void tree_start(const Lattice& L, const FreeNodes& fr, Eigen::VectorXd& rhs) {
  const PhaseField& ph = L.ph;
  std::vector<uint8_t> seen(size_t(fr.n), 0);
  std::vector<size_t> queue;
  for (size_t k0 = 0; k0 < ph.size(); ++k0) {
    if (fr.var[k0] < 0 || fr.anchored[size_t(fr.comp[size_t(fr.var[k0])])] || seen[size_t(fr.var[k0])]) continue;
    seen[size_t(fr.var[k0])] = 1;
    rhs[2 * fr.var[k0]] = 1;
    rhs[2 * fr.var[k0] + 1] = 0;
    queue.assign(1, k0);
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const size_t a = queue[qi];
      const Vec2d pa = ph.at(int(a % size_t(ph.nx)), int(a / size_t(ph.nx)));
      for_each_neighbour(ph, a, [&](int mx, int my, size_t m) {
        if (fr.var[m] < 0 || seen[size_t(fr.var[m])]) return;
        seen[size_t(fr.var[m])] = 1;
        const EdgeMap M = edge_map(ph.ang[a], ph.ang[m], L.freq[a], L.freq[m], ph.at(mx, my) - pa);
        const Vec2d v = M.apply(rhs[2 * fr.var[a]], rhs[2 * fr.var[a] + 1]);
        rhs[2 * fr.var[m]] = v.x;
        rhs[2 * fr.var[m] + 1] = v.y;
        queue.push_back(m);
      });
    }
  }
}

// The RMS |psi| per island of the solution.
std::vector<double> island_rms(const FreeNodes& fr, const Eigen::VectorXd& sol) {
  std::vector<double> rms(fr.anchored.size(), 0.0);
  std::vector<size_t> cnt(fr.anchored.size(), 0);
  for (int i = 0; i < fr.n; ++i) {
    const size_t c = size_t(fr.comp[size_t(i)]);
    rms[c] += sol[2 * i] * sol[2 * i] + sol[2 * i + 1] * sol[2 * i + 1];
    cnt[c]++;
  }
  for (size_t c = 0; c < rms.size(); ++c)
    rms[c] = std::sqrt(rms[c] / double(std::max<size_t>(1, cnt[c])));
  return rms;
}

// The free nodes solved: the least-squares values with the fixed nodes as boundary values;
// islands of free nodes that touch no fixed node take the smallest eigenvector (inverse
// iterations, each island scaled to unit RMS).
void solve_free(Lattice& L) {
  PhaseField& ph = L.ph;
  const FreeNodes fr = free_nodes(L);
  if (fr.n == 0) return;
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
  assemble(L, fr, A, b);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return;  // left unset below: no lines there
  const bool any_free_island = std::any_of(fr.anchored.begin(), fr.anchored.end(), [](uint8_t v) { return !v; });
  Eigen::VectorXd rhs = b, sol;
  if (any_free_island) tree_start(L, fr, rhs);
  std::vector<double> rms(fr.anchored.size(), 1.0);
  for (int it = 0; it < kInverseIterations; ++it) {
    sol = ldlt.solve(rhs);
    rms = island_rms(fr, sol);
    if (it + 1 == kInverseIterations) break;
    // Anchored islands: the boundary term plus the last solution at unit RMS, weighted by
    // its Rayleigh quotient (for an eigenvector v, A⁻¹(λ v) = v: the iteration keeps the
    // smallest eigenvector's full amplitude, which the solve A x = b alone does not).
    std::vector<double> lam(fr.anchored.size(), 0.0), den(fr.anchored.size(), 0.0);
    const Eigen::VectorXd Ax = A * sol;
    for (int i = 0; i < 2 * fr.n; ++i) {
      const size_t c = size_t(fr.comp[size_t(i / 2)]);
      lam[c] += sol[i] * Ax[i];
      den[c] += sol[i] * sol[i];
    }
    for (size_t c = 0; c < lam.size(); ++c) lam[c] = den[c] > 0 ? lam[c] / den[c] : 0.0;
    for (int i = 0; i < fr.n; ++i) {
      const size_t c = size_t(fr.comp[size_t(i)]);
      const double s = rms[c] > 0 ? 1.0 / rms[c] : 0.0;
      if (fr.anchored[c]) {
        rhs[2 * i] = b[2 * i] + lam[c] * sol[2 * i] * s;
        rhs[2 * i + 1] = b[2 * i + 1] + lam[c] * sol[2 * i + 1] * s;
      } else {
        rhs[2 * i] = sol[2 * i] * s;
        rhs[2 * i + 1] = sol[2 * i + 1] * s;
      }
    }
  }
  for (size_t k = 0; k < ph.size(); ++k) {
    if (fr.var[k] < 0) continue;
    const int i = fr.var[k];
    const double rc = rms[size_t(fr.comp[size_t(i)])];
    const double s = rc > 0 ? 1.0 / rc : 0.0;
    const double re = sol[2 * i] * s, im = sol[2 * i + 1] * s, a = std::hypot(re, im);
    ph.amp[k] = float(std::min(a, 1.0));
    ph.psi[k] = a > 1e-12 ? std::complex<float>(float(re / a), float(im / a)) : std::complex<float>(0.0f, 0.0f);
  }
}

}  // namespace

double phase_lattice_mm(double d_sep_min) { return std::clamp(d_sep_min / 3.0, 0.1, 0.4); }

StackOwners::StackOwners(const geo::BBox2& bb, double h, size_t n_below, double reach)
    : layers(n_below), reach_mm(reach) {
  const int m = 3;  // the line domains reach past S by a node
  ix0 = int(std::floor(geo::unscaled(bb.min_x) / h)) - m;
  iy0 = int(std::floor(geo::unscaled(bb.min_y) / h)) - m;
  nx = int(std::ceil(geo::unscaled(bb.max_x) / h)) + m + 1 - ix0;
  ny = int(std::ceil(geo::unscaled(bb.max_y) / h)) + m + 1 - iy0;
  owner.assign(size_t(nx) * size_t(ny), -1);
  ang.assign(owner.size(), 0.0f);
  h_ = h;
}

geo::RasterGrid StackOwners::grid() const { return node_grid(ix0, iy0, nx, ny, h_); }

void StackOwners::add_domain(const geo::ExPolygons& dom, size_t i) {
  if (dom.empty()) return;
  // Rasterized over the window of nodes around the domain's box only (the stack's grid
  // spans every layer's box: a whole-grid raster per layer cost layers x grid).
  const geo::BBox2 bb = geo::bbox(dom);
  const int x0 = std::max(0, int(std::floor(geo::unscaled(bb.min_x) / h_)) - 1 - ix0);
  const int y0 = std::max(0, int(std::floor(geo::unscaled(bb.min_y) / h_)) - 1 - iy0);
  const int x1 = std::min(nx - 1, int(std::ceil(geo::unscaled(bb.max_x) / h_)) + 1 - ix0);
  const int y1 = std::min(ny - 1, int(std::ceil(geo::unscaled(bb.max_y) / h_)) + 1 - iy0);
  if (x1 < x0 || y1 < y0) return;
  const int wx = x1 - x0 + 1, wy = y1 - y0 + 1;
  const std::vector<uint8_t> set = geo::rasterize(node_grid(ix0 + x0, iy0 + y0, wx, wy, h_), dom);
  const std::lock_guard<std::mutex> lock(m_);
  for (int y = 0; y < wy; ++y)
    for (int x = 0; x < wx; ++x) {
      if (!set[size_t(y) * size_t(wx) + size_t(x)]) continue;
      int32_t& o = owner[size_t(y0 + y) * size_t(nx) + size_t(x0 + x)];
      if (o < int32_t(i)) o = int32_t(i);
    }
}

void StackOwners::index_owners(size_t n_layers) {
  first_.assign(n_layers + 1, 0);
  for (int32_t o : owner)
    if (o >= 0 && size_t(o) < n_layers) ++first_[size_t(o) + 1];
  for (size_t i = 0; i < n_layers; ++i) first_[i + 1] += first_[i];
  nodes_.assign(first_.back(), 0);
  std::vector<uint32_t> at(first_.begin(), first_.end() - 1);
  for (size_t k = 0; k < owner.size(); ++k)
    if (owner[k] >= 0 && size_t(owner[k]) < n_layers) nodes_[at[size_t(owner[k])]++] = uint32_t(k);
}

bool StackOwners::owns_any(size_t i) const { return i + 1 < first_.size() && first_[i] != first_[i + 1]; }

void StackOwners::add_field(size_t i, const BidirectionalField& B) {
  if (i + 1 >= first_.size()) return;
  for (uint32_t j = first_[i]; j < first_[i + 1]; ++j) {
    const uint32_t k = nodes_[j];
    const int x = int(k % uint32_t(nx)), y = int(k / uint32_t(nx));
    ang[k] = across_angle(B, Vec2d{(ix0 + x) * h_, (iy0 + y) * h_});
  }
}

std::shared_ptr<PhaseField> solve_phase(const Setup& su, const Prep& pr, const PhaseField* above,
                                        const StackOwners* stack) {
  Lattice L = make_lattice(su, pr, above, stack);
  solve_free(L);
  if (!L.look.empty())
    for (size_t k = 0; k < L.ph.size(); ++k)
      if (L.look[k]) { L.ph.set[k] = 0; L.ph.psi[k] = {0.0f, 0.0f}; L.ph.amp[k] = 0; }
  return std::make_shared<PhaseField>(std::move(L.ph));
}

namespace {

// Where Re psi changes sign along the lattice edge a -> b, as t in [0, 1), or -1. Re psi is
// the same on both sheets (a conjugation keeps it), so the sign test is consistent across
// the field's seams, and the zero set of a function on the lattice has no end inside its
// domain: marching squares join every crossing of a cell to another. Where the phase turns
// by less than a half turn along the edge, the crossing lies where it passes ±π/2 (exact for
// a plane wave); elsewhere (near a zero of psi) where Re psi, interpolated, is 0.
double edge_crossing(const PhaseField& ph, size_t a, size_t b) {
  if (!ph.set[a] || !ph.set[b]) return -1;
  const double fa = ph.psi[a].real(), fb = ph.psi[b].real();
  if ((fa >= 0) == (fb >= 0)) return -1;
  std::complex<float> zb = ph.psi[b];
  if (opposite_sheets(ph.ang[a], ph.ang[b])) zb = std::conj(zb);
  const double ta = std::arg(std::complex<double>(ph.psi[a]));
  const double dt = std::arg(std::complex<double>(zb) * std::conj(std::complex<double>(ph.psi[a])));
  int n = 0;
  double hit = -1;
  if (dt != 0)
    for (int k = -2; k <= 2; ++k) {
      const double t = (std::numbers::pi * (k + 0.5) - ta) / dt;
      if (t >= 0 && t < 1) { ++n; hit = t; }
    }
  if (n == 1) return hit;
  return std::clamp(fa / (fa - fb), 0.0, 0.999999);
}

}  // namespace

Lines phase_lines(const PhaseField& ph) {
  // Edge ids: 2·node for the edge to the right, 2·node + 1 for the edge up.
  const size_t ne = 2 * ph.size();
  std::vector<float> t(ne, -1.0f);
  for (int y = 0; y < ph.ny; ++y)
    for (int x = 0; x < ph.nx; ++x) {
      const size_t a = ph.index(x, y);
      if (x + 1 < ph.nx) t[2 * a] = float(edge_crossing(ph, a, ph.index(x + 1, y)));
      if (y + 1 < ph.ny) t[2 * a + 1] = float(edge_crossing(ph, a, ph.index(x, y + 1)));
    }
  auto point = [&](size_t e) {
    const size_t a = e / 2;
    const int x = int(a % size_t(ph.nx)), y = int(a / size_t(ph.nx));
    const Vec2d p = ph.at(x, y), q = (e % 2 == 0) ? ph.at(x + 1, y) : ph.at(x, y + 1);
    return p + (q - p) * double(t[e]);
  };
  // Per cell, its crossings joined in pairs: segments between edge ids.
  std::vector<std::array<int64_t, 2>> link(ne, {-1, -1});
  auto add_link = [&](size_t e, size_t f) {
    auto& le = link[e];
    (le[0] < 0 ? le[0] : le[1]) = int64_t(f);
    auto& lf = link[f];
    (lf[0] < 0 ? lf[0] : lf[1]) = int64_t(e);
  };
  for (int y = 0; y + 1 < ph.ny; ++y)
    for (int x = 0; x + 1 < ph.nx; ++x) {
      const size_t c0 = ph.index(x, y);
      // Counter-clockwise: bottom, right, top, left.
      const size_t es[4] = {2 * c0, 2 * ph.index(x + 1, y) + 1, 2 * ph.index(x, y + 1), 2 * c0 + 1};
      size_t hit[4];
      int nh = 0;
      for (size_t e : es)
        if (t[e] >= 0) hit[nh++] = e;
      if (nh == 2) {
        add_link(hit[0], hit[1]);
      } else if (nh == 4) {  // a saddle: the pairing with the shorter segments
        const double d01 = norm(point(hit[0]) - point(hit[1])) + norm(point(hit[2]) - point(hit[3]));
        const double d12 = norm(point(hit[1]) - point(hit[2])) + norm(point(hit[3]) - point(hit[0]));
        if (d01 <= d12) { add_link(hit[0], hit[1]); add_link(hit[2], hit[3]); }
        else { add_link(hit[1], hit[2]); add_link(hit[3], hit[0]); }
      }
    }
  // Chains: open ones from their ends first, then the loops.
  Lines out;
  std::vector<uint8_t> used(ne, 0);
  auto walk = [&](size_t e0) {
    std::vector<Vec2d> l{point(e0)};
    used[e0] = 1;
    int64_t prev = -1, cur = int64_t(e0);
    for (;;) {
      const auto& lk = link[size_t(cur)];
      int64_t nxt = lk[0] != prev ? lk[0] : lk[1];
      if (lk[0] == lk[1]) nxt = prev == lk[0] ? -1 : lk[0];
      if (nxt < 0) break;
      if (used[size_t(nxt)]) {
        if (size_t(nxt) == e0) l.push_back(l.front());
        break;
      }
      used[size_t(nxt)] = 1;
      l.push_back(point(size_t(nxt)));
      prev = cur;
      cur = nxt;
    }
    if (l.size() >= 2) out.push_back(std::move(l));
  };
  for (size_t e = 0; e < ne; ++e)
    if (t[e] >= 0 && !used[e] && (link[e][0] < 0) != (link[e][1] < 0)) walk(e);
  for (size_t e = 0; e < ne; ++e)
    if (t[e] >= 0 && !used[e] && link[e][0] >= 0) walk(e);
  return out;
}

}  // namespace curvy::curvy_phase
