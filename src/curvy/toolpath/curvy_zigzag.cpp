#include "curvy/toolpath/curvy_zigzag.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iterator>
#include <memory>
#include <thread>

#include "curvy/core/assert.hpp"
#include "curvy/toolpath/curvy/incremental.hpp"
#include "curvy/toolpath/curvy/layer_state.hpp"
#include "curvy/toolpath/curvy/lone_stubs.hpp"
#include "curvy/toolpath/curvy/stripes.hpp"
#include "curvy/toolpath/density.hpp"

namespace curvy {

std::vector<geo::Path> object_fill_lines(const LayerToolpaths& layer) {
  std::vector<geo::Path> out;
  for (const auto& g : layer.groups)
    for (const auto& p : g.paths)
      if (p.role == ExtrusionRole::InternalInfill || p.role == ExtrusionRole::SolidInfill ||
          p.role == ExtrusionRole::BridgeInfill || p.role == ExtrusionRole::TopSolidInfill)
        out.push_back(p.points);
  return out;
}

CurvyLayerReport CurvyReport::total() const {
  CurvyLayerReport t;
  for (const auto& l : layers) {
    t.lines += l.lines; t.carried += l.carried; t.gap_fill_lines += l.gap_fill_lines;
    t.dropped_short += l.dropped_short; t.paths += l.paths;
    t.connectors_straight += l.connectors_straight; t.connectors_boundary += l.connectors_boundary;
    t.connectors_kept_clear += l.connectors_kept_clear;
    t.paths_joined += l.paths_joined; t.grazing_cut += l.grazing_cut;
    t.zigzag_islands += l.zigzag_islands;
    t.line_length_mm += l.line_length_mm; t.dropped_length_mm += l.dropped_length_mm;
    t.e_area_mm2 += l.e_area_mm2; t.uncovered_mm2 += l.uncovered_mm2;
    t.max_gap_mm = std::max(t.max_gap_mm, l.max_gap_mm);
    t.healed += l.healed;
    t.gap_teeth += l.gap_teeth;
    t.lone_stubs += l.lone_stubs;
    for (int k = 0; k < kStopReasons; ++k) t.stops[k] += l.stops[k];
  }
  return t;
}

double curvy_d_min(const CurvyOptions& opt) { return std::clamp(opt.d_min_ratio, 0.01, 1.0) * opt.print.d_max_mm; }

StreamlineOptions curvy_streamline_options(const CurvyOptions& opt) {
  StreamlineOptions o;
  o.d_max_mm = opt.print.d_max_mm;
  o.d_min_mm = curvy_d_min(opt);
  o.d_test_ratio = opt.d_test_ratio;
  o.step_mm = std::min(opt.step_mm, 0.25 * o.d_min_mm);
  o.min_length_mm = opt.min_length_mm;
  o.min_fill_length_mm = curvy_phase::kMinFillMm;
  o.gap_fill = opt.gap_fill;
  return o;
}

ConnectOptions curvy_connect_options(const CurvyOptions& opt) {
  ConnectOptions o;
  o.method = opt.join;
  o.straight_max_mm = 1.5 * opt.print.d_max_mm;
  o.boundary_max_mm = 3.0 * opt.print.d_max_mm;
  o.carry_only_max_ratio = opt.connector_max_ratio_outside;
  o.stub_connector_max_mm = o.straight_max_mm;
  return o;
}

namespace {

using namespace curvy_phase;
using Clock = std::chrono::steady_clock;

struct Timer {
  std::atomic<int64_t>& acc;
  Clock::time_point t0 = Clock::now();
  explicit Timer(std::atomic<int64_t>& a) : acc(a) {}
  ~Timer() { acc += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count(); }
};

// Whether the Q-independent fields of every layer are kept in the cache (memory for time:
// an incremental run then recomputes only D^i, the streamlines and the joining).
constexpr bool kKeepFields = true;
// Without a cache, prepare_stack keeps the fields of this many topmost layers for the pipeline.
constexpr size_t kKeptAhead = 16;

// One run of the pattern over the support layers (top down), as three stages of a TBB
// pipeline: `prepare` (fields and D^i, parallel), `place` (streamlines, serial in order:
// the carry-over), `join` (parallel). With an earlier run's state, a layer whose inputs did
// not change keeps its result, and the run stops once nothing further down can change.
class CurvyRun {
 public:
  CurvyRun(const std::vector<LayerToolpaths>& layers, const SupportResult& support, const TriangleMesh& mesh,
           const std::vector<float>& quality, const CurvyOptions& opt, const Progress& progress,
           const CurvyCache* cache, std::vector<size_t> order)
      : layers_(layers), support_(support), opt_(opt), progress_(progress), keep_(cache != nullptr),
        n_(std::min(layers.size(), support.layers.size())), order_(std::move(order)),
        qv_(quality.size() == mesh.vertices.size() ? quality : std::vector<float>(mesh.vertices.size(), 0.0f)),
        su_(make_setup(support, opt, qv_.empty() ? 0.0 : double(*std::max_element(qv_.begin(), qv_.end())))),
        qslabs_(mesh, qv_, slabs()) {
    slab_of_.assign(n_, 0);
    for (size_t k = 0; k < order_.size(); ++k) slab_of_[order_[k]] = k;
    want_debug_.assign(n_, 0);
    for (size_t i : opt.debug_layers)
      if (i < n_) want_debug_[i] = 1;
    old_ = cache && cache->state ? cache->state.get() : nullptr;
    if (old_ && !same_inputs(*old_, order_, mesh, qv_, n_, opt)) old_ = nullptr;  // not the same inputs: from scratch
    if (old_ && old_->phase_h != su_.phase_h) old_ = nullptr;  // another lattice: no phase carries over
    find_touched(mesh);
    start_state(mesh);
  }

  /// Runs the stages; returns the state the cache keeps.
  std::shared_ptr<CurvyCache::State> run() {
    if (top_ < order_.size()) run_pipeline();
    return state_;
  }

  size_t placed() const { return placed_.load(); }
  const Setup& setup() const { return su_; }
  bool wants_debug(size_t i) const { return want_debug_[i] != 0; }
  size_t joined() const { return joined_.load(); }
  double seconds(const std::atomic<int64_t>& t) const { return double(t.load()) * 1e-9; }
  std::atomic<int64_t> t_fields{0}, t_lines{0}, t_connect{0};

 private:
  // Q^i: one slab per support layer (ascending z), faces bucketed once.
  std::vector<std::pair<double, double>> slabs() const {
    std::vector<std::pair<double, double>> out;
    for (size_t i : order_) {
      const double z_lo = support_.layers[i].print_z;
      const size_t t = su_.t_layer(i);
      const double z_hi = t < layers_.size() ? layers_[t].print_z : z_lo + (1 + su_.gap) * support_.layers[i].height_mm;
      out.push_back({z_lo, z_hi});
    }
    return out;
  }

  // Which layers a change of Q reaches directly, and the topmost and lowest of them.
  void find_touched(const TriangleMesh& mesh) {
    touched_.assign(n_, 0);
    if (old_) {
      touched_ = layers_touched(mesh, old_->q, qv_, qslabs_, order_, n_, is_uniform(old_->q));
      // A layer newly asked for in pictures runs again to keep its fields and lines (the
      // carry-over from the cached layer above makes it the same as in a full run).
      for (size_t i : order_)
        if (want_debug_[i] && (!old_->layers[i] || !old_->layers[i]->debug)) touched_[i] = 1;
    } else {
      for (size_t i : order_) touched_[i] = 1;
    }
    top_ = lowest_ = order_.size();  // positions in order_
    for (size_t k = order_.size(); k-- > 0;)
      if (touched_[order_[k]]) {
        if (top_ == order_.size()) top_ = k;
        lowest_ = k;
      }
  }

  void start_state(const TriangleMesh& mesh) {
    state_ = std::make_shared<CurvyCache::State>();
    state_->q = qv_;
    state_->order = order_;
    state_->vertices = mesh.vertices.size();
    state_->faces = mesh.faces.size();
    state_->debug_layers = opt_.debug_layers;
    state_->phase_h = su_.phase_h;
    state_->opt = cached_options(opt_);
    state_->layers.resize(n_);
    state_->fields.resize(n_);
    state_->density.resize(n_);
    if (!old_) return;
    state_->layers = old_->layers;
    state_->fields = old_->fields;
    state_->density = old_->density;
    state_->stack = old_->stack;
    for (size_t i : order_)  // pictures no longer asked for are not kept
      if (state_->layers[i] && state_->layers[i]->debug && !want_debug_[i]) {
        auto st = std::make_shared<LayerState>(*state_->layers[i]);
        st->debug.reset();
        state_->layers[i] = std::move(st);
      }
  }

  // f: the object's own lines on the layer support layer i carries.
  std::vector<geo::Path> fill_lines_of(size_t i) const {
    const size_t t = su_.t_layer(i);
    return t < layers_.size() ? object_fill_lines(layers_[t]) : std::vector<geo::Path>{};
  }

  // The layer's fields: cached, made by prepare_stack, or made now.
  std::shared_ptr<const LayerFields> fields(size_t i) {
    if (state_->fields[i]) return state_->fields[i];
    if (!pre_fields_.empty() && pre_fields_[i]) return std::move(pre_fields_[i]);
    return layer_fields(su_, i, fill_lines_of(i));
  }

  // The layer's fields and D^i.
  std::shared_ptr<Prep> fields_and_density(size_t i) {
    auto pr = std::make_shared<Prep>();
    pr->f = fields(i);
    if (!pr->f->inner.empty()) {
      // D^i reads only the layer's slab of Q: unchanged unless the layer is touched, and
      // the fields' grid is the cached one whenever D is.
      const auto& kept = state_->density[i];
      if (old_ && !touched_[i] && state_->fields[i] && kept && kept->size() == pr->f->g.size())
        pr->D = kept;
      else
        pr->D = std::make_shared<const std::vector<float>>(qslabs_.density(slab_of_[i], pr->f->g));
      if (keep_ && kKeepFields) density_[i] = pr->D;
    }
    return pr;
  }

  // The perimeters of the object layers the support layer carries.
  void add_perimeters(Prep& pr) {
    const size_t i = pr.f->i;
    // `layers` holds the object's paths only while the pattern is made (the support is
    // inserted afterwards).
    if (!pr.f->inner.empty() && (opt_.grazing_min_angle_deg > 0 || opt_.connectors_clear_perimeters)) {
      Lines perims;
      for (size_t t = i + 1; t <= su_.t_layer(i) && t < layers_.size(); ++t) {
        auto v = object_perimeters(layers_[t]);
        std::move(v.begin(), v.end(), std::back_inserter(perims));
      }
      pr.perimeters = geo::PolylineSegments(std::move(perims));
    }
  }

  // Stage 1 (parallel): the layer's fields, D^i and the perimeters above.
  std::shared_ptr<const Prep> prepare(size_t i) {
    if (stopping_.load()) {
      auto pr = std::make_shared<Prep>();
      pr->run = false;
      return pr;
    }
    progress_.check();
    Timer tm(t_fields);
    std::shared_ptr<Prep> pr = fields_and_density(i);
    add_perimeters(*pr);
    pr->stack = state_->stack;
    return pr;
  }

  // What the layer below carries: the layer's lines and the thin parts' one-line paths
  // (append_thin_support): the support below must hold them up as it holds the lines.
  static std::shared_ptr<const Lines> carry_of(const LayerFields& f, const std::shared_ptr<const Lines>& lines) {
    Lines thin = thin_centrelines(f);
    if (thin.empty()) return lines;
    Lines down = *lines;
    std::move(thin.begin(), thin.end(), std::back_inserter(down));
    return std::make_shared<const Lines>(std::move(down));
  }

  // The same lines make the same paths: keep the cached ones, with this run's figures of the lines.
  static std::shared_ptr<const LayerState> kept_paths(const LayerState& cached, const CurvyLayerReport& now) {
    auto st = std::make_shared<LayerState>(cached);
    const CurvyLayerReport was = st->rep;
    st->rep = now;
    st->rep.paths = was.paths;
    st->rep.connectors_straight = was.connectors_straight;
    st->rep.connectors_boundary = was.connectors_boundary;
    st->rep.connectors_kept_clear = was.connectors_kept_clear;
    st->rep.paths_joined = was.paths_joined;
    st->rep.grazing_cut = was.grazing_cut;
    st->rep.e_area_mm2 = was.e_area_mm2;
    st->rep.uncovered_mm2 = was.uncovered_mm2;
    st->rep.max_gap_mm = was.max_gap_mm;
    return st;
  }

  // Stage 2 (serial, top down): the streamlines, carried from the layer above as of this run.
  std::shared_ptr<Placed> place(const std::shared_ptr<const Prep>& p) {
    if (!p->run || stopping_.load()) return nullptr;
    progress_.check();
    Timer tm(t_lines);
    const size_t i = p->f->i;
    const std::shared_ptr<const LayerState> cached = state_->layers[i];
    const bool above = i + 1 < n_ && !support_.layers[i + 1].S.empty();
    if (cached && !touched_[i] && !(carry_changed_ && above)) {
      // Nothing this layer reads changed: it keeps its result, and so does everything
      // below unless a lower layer's D changed.
      carry_changed_ = false;
      if (i < order_[lowest_]) stopping_.store(true);
      return nullptr;
    }
    auto out = std::make_shared<Placed>();
    out->i = i;
    out->prep = p;
    out->cached = cached;
    if (above) out->above = lines_now_[i + 1];
    // Without a cache nothing reads the carry of layer i+1 again once layer i has it.
    const std::shared_ptr<const PhaseField> above_phase = above ? phase_now_[i + 1] : nullptr;
    if (!keep_ && i + 1 < n_) {
      lines_now_[i + 1].reset();
      phase_now_[i + 1].reset();
    }
    place_layer(su_, *p, out->above.get(), above_phase.get(), want_debug_[i] != 0, *out);
    phase_now_[i] = out->phase;
    ++placed_;
    if (keep_ && kKeepFields) fields_[i] = p->f;  // else freed once the layer is joined
    out->shared = std::make_shared<const Lines>(std::move(out->lines));
    out->carry = carry_of(*p->f, out->shared);
    carry_changed_ = !cached || !cached->lines || *cached->lines != *out->shared ||
                     !(cached->phase ? out->phase && *cached->phase == *out->phase : !out->phase);
    // The same lines make the same paths only if the layer above's carry, which the
    // grazing cut after joining leaves alone, is the one they were cut against (lines_now_
    // holds a new pointer whenever a layer's carry changes).
    out->join = carry_changed_ || want_debug_[i] || (cached && cached->above != out->above);
    if (carry_changed_)
      lines_now_[i] = out->carry;
    else if (!out->join)
      made_[i] = kept_paths(*cached, out->rep);
    ++done_;
    if (std::this_thread::get_id() == caller_)
      progress_("support", 0.2 + 0.7 * double(done_) / double(std::max<size_t>(1, to_run_)));
    return out;
  }

  // Stage 3 (parallel): the joining.
  void join(const std::shared_ptr<Placed>& r) {
    if (!r || !r->join) return;
    progress_.check();
    Timer tm(t_connect);
    made_[r->i] = join_layer(su_, *r, want_debug_[r->i] != 0, keep_);
    ++joined_;
  }

  // The stripes placement's lookahead (StackOwners), made first (in parallel): which layer
  // owns each node of the stack, from every layer's S, then B at the nodes each owns.
  void prepare_stack() {
    if (opt_.placement != CurvyPlacement::Stripes) return;
    // The stack reads the layers' geometry and B only, which a cache keeps as they were.
    if (old_ && old_->stack) {
      state_->stack = old_->stack;
      return;
    }
    geo::BBox2 bb;
    for (size_t i : order_) {
      const geo::BBox2 b = geo::bbox(support_.layers[i].S);
      if (b.empty()) continue;
      bb.add({b.min_x, b.min_y});
      bb.add({b.max_x, b.max_y});
    }
    auto stack = std::make_shared<StackOwners>(bb, su_.phase_h, kLookaheadLayers, lookahead_mm(su_));
    Timer tm(t_fields);
    // Each layer's inner region and line domain, once: the owners read them here, the
    // fields in the pipeline.
    domains_.inner.assign(n_, {});
    domains_.line.assign(n_, {});
    tbb::parallel_for(size_t(0), order_.size(), [&](size_t k) {
      progress_.check();
      const size_t i = order_[k];
      const geo::ExPolygons& S = support_.layers[i].S;
      if (S.empty()) return;
      domains_.inner[i] = geo::offset_ex(S, -su_.w / 2);
      if (!domains_.inner[i].empty()) domains_.line[i] = line_domain(domains_.inner[i], su_.phase_h);
      stack->add_domain(domains_.line[i], i);
    });
    su_.domains = &domains_;
    stack->index_owners(n_);
    // The fields of the layers that own a node: whole, and kept for the pipeline, where a
    // cache will hold them anyway (and for the topmost layers, which it places first); else
    // B^i alone, and the pipeline makes the whole fields again (holding every layer's fields
    // at once cost 0.5 GB on the armadillo x80).
    pre_fields_.assign(n_, nullptr);
    tbb::parallel_for(size_t(0), order_.size(), [&](size_t k) {
      progress_.check();
      const size_t i = order_[k];
      if (!stack->owns_any(i)) return;
      if (keep_ || k + kKeptAhead > top_ || state_->fields[i]) {
        std::shared_ptr<const LayerFields> f = fields(i);
        stack->add_field(*f);
        pre_fields_[i] = std::move(f);
      } else {
        stack->add_field(i, layer_field_only(su_, i, fill_lines_of(i)));
      }
    });
    state_->stack = stack;
  }

  void run_pipeline() {
    // Serial state of the carry-over: the lines each layer leaves for the one below, as of this run.
    lines_now_.assign(n_, nullptr);
    phase_now_.assign(n_, nullptr);
    for (size_t i : order_)
      if (state_->layers[i]) {
        lines_now_[i] = state_->layers[i]->carry ? state_->layers[i]->carry : state_->layers[i]->lines;
        phase_now_[i] = state_->layers[i]->phase;
      }
    made_.assign(n_, nullptr);
    fields_.assign(n_, nullptr);
    density_.assign(n_, nullptr);
    prepare_stack();
    size_t next = top_ + 1;  // input: top down
    to_run_ = top_ + 1 - (old_ ? lowest_ : 0);
    caller_ = std::this_thread::get_id();
    const size_t tokens = 2 * std::max<size_t>(1, std::thread::hardware_concurrency()) + 2;
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                       [&](tbb::flow_control& fc) -> size_t {
                                         if (next == 0 || stopping_.load()) { fc.stop(); return 0; }
                                         return order_[--next];
                                       }) &
            tbb::make_filter<size_t, std::shared_ptr<const Prep>>(tbb::filter_mode::parallel,
                                                                  [&](size_t i) { return prepare(i); }) &
            tbb::make_filter<std::shared_ptr<const Prep>, std::shared_ptr<Placed>>(
                tbb::filter_mode::serial_in_order, [&](std::shared_ptr<const Prep> p) { return place(p); }) &
            tbb::make_filter<std::shared_ptr<Placed>, void>(tbb::filter_mode::parallel,
                                                            [&](std::shared_ptr<Placed> r) { join(r); }));
    // The run completed: its layers replace the cached ones.
    for (size_t i : order_) {
      if (made_[i]) state_->layers[i] = made_[i];
      if (fields_[i]) state_->fields[i] = kKeepFields ? fields_[i] : nullptr;
      if (density_[i]) state_->density[i] = density_[i];
    }
  }

  const std::vector<LayerToolpaths>& layers_;
  const SupportResult& support_;
  const CurvyOptions& opt_;
  const Progress& progress_;
  const bool keep_;  // a cache will keep this run's state
  const size_t n_;
  const std::vector<size_t> order_;  // the support layers, bottom up
  const std::vector<float> qv_;
  Setup su_;  // its domains: domains_, once prepare_stack made them
  curvy_phase::LayerDomains domains_;
  const QualitySlabs qslabs_;
  std::vector<size_t> slab_of_;
  std::vector<uint8_t> want_debug_, touched_;
  const CurvyCache::State* old_ = nullptr;
  size_t top_ = 0, lowest_ = 0;
  std::shared_ptr<CurvyCache::State> state_;
  // The pipeline's state: each entry is written once per layer, by one stage.
  std::vector<std::shared_ptr<const Lines>> lines_now_;
  std::vector<std::shared_ptr<const PhaseField>> phase_now_;  // the same, the stripes placement's phase fields
  std::vector<std::shared_ptr<const LayerState>> made_;
  std::vector<std::shared_ptr<const LayerFields>> pre_fields_;  // prepare_stack's, taken by fields()
  std::vector<std::shared_ptr<const LayerFields>> fields_;
  std::vector<std::shared_ptr<const std::vector<float>>> density_;
  bool carry_changed_ = false;         // the lines of the layer above came out different from the cache's
  std::atomic<bool> stopping_{false};  // nothing further down changes
  size_t done_ = 0, to_run_ = 0;
  std::thread::id caller_;
  std::atomic<size_t> placed_{0}, joined_{0};
};

}  // namespace

CurvySupport generate_curvy_support(const std::vector<LayerToolpaths>& layers, const SupportResult& support,
                                    const TriangleMesh& mesh, const std::vector<float>& quality,
                                    const CurvyOptions& opt, const Progress& progress, CurvyCache* cache) {
  CurvySupport result;
  const size_t n = std::min(layers.size(), support.layers.size());
  result.groups.resize(n);
  std::vector<size_t> order;  // bottom up
  for (size_t i = 0; i < n; ++i)
    if (!support.layers[i].S.empty()) order.push_back(i);
  if (order.empty()) {
    if (cache) cache->clear();
    return result;
  }
  CurvyRun run(layers, support, mesh, quality, opt, progress, cache, order);
  std::shared_ptr<CurvyCache::State> state = run.run();
  for (size_t i : order) {
    const auto& ls = state->layers[i];
    CURVY_ASSERT(ls && ls->groups, "every support layer has a result after a completed run (made or cached)");
    result.groups[i] = ls->groups;
  }
  // Last, top down over the final paths: the stubs that carry nothing (lone_stubs.hpp).
  std::vector<size_t> lone(n, 0);
  if (opt.drop_lone_stubs)
    lone = curvy_phase::drop_lone_stubs(support, {run.setup().copt.stub_mm, run.setup().w}, result.groups);
  for (size_t i : order) {
    const auto& ls = state->layers[i];
    result.report.layers.push_back(ls->rep);
    result.report.layers.back().lone_stubs = lone[i];
    result.report.layers.back().paths -= std::min(lone[i], ls->rep.paths);
    if (ls->debug && run.wants_debug(i)) result.debug.push_back(*ls->debug);
  }
  result.layers_placed = run.placed();
  result.layers_joined = run.joined();
  result.report.fields_s = run.seconds(run.t_fields);
  result.report.streamlines_s = run.seconds(run.t_lines);
  result.report.connect_s = run.seconds(run.t_connect);
  if (cache) cache->state = std::move(state);
  progress("support", 1.0);
  return result;
}

CurvyReport add_curvy_support(std::vector<LayerToolpaths>& layers, const SupportResult& support,
                              const TriangleMesh& mesh, const std::vector<float>& quality, const CurvyOptions& opt,
                              const Progress& progress, std::vector<CurvyLayerDebug>* debug) {
  CurvySupport s = generate_curvy_support(layers, support, mesh, quality, opt, progress);
  for (size_t i = 0; i < s.groups.size(); ++i)
    if (s.groups[i]) insert_support_groups(layers[i], *s.groups[i]);
  if (debug)
    for (auto& d : s.debug) debug->push_back(std::move(d));
  return s.report;
}

}  // namespace curvy
