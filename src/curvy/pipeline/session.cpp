#include "curvy/pipeline/session.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <sstream>

#include "curvy/core/assert.hpp"
#include "curvy/core/error.hpp"
#include "curvy/pipeline/curvy_work.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/orient_step.hpp"
#include "curvy/pipeline/slice_job.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/settings/schema.hpp"
#include "curvy/toolpath/zigzag.hpp"

#include <tbb/parallel_invoke.h>

namespace curvy {

namespace {

constexpr unsigned bit(Step s) { return 1u << unsigned(s); }

// What each step reads of the others' results (the DAG in session.hpp), but Q: who
// reads it depends on the settings (quality_readers).
constexpr unsigned kDeps[kSteps] = {
    0,                                                    // Place: the model
    bit(Step::Place),                                     // Quality: the placed mesh (and painted_)
    bit(Step::Place),                                     // Orient
    bit(Step::Orient),                                    // Slice
    bit(Step::Slice),                                     // ObjectToolpaths
    bit(Step::Slice),                                     // SupportRegions
    bit(Step::ObjectToolpaths) | bit(Step::SupportRegions) | bit(Step::Slice),  // SupportPattern (f, mesh)
    bit(Step::ObjectToolpaths) | bit(Step::SupportPattern),                     // GCode
};

// The steps whose result depends on Q: orientation with orient.mode=auto (Sec. 3.3),
// the curvy pattern's density (Sec. 3.4).
unsigned quality_readers(const Settings& s) {
  return (s.orient.mode == OrientMode::Auto ? bit(Step::Orient) : 0u) |
         (s.support.mode == SupportMode::Curvy ? bit(Step::SupportPattern) : 0u);
}
bool uses_quality(const Settings& s) { return quality_readers(s) != 0; }
bool quality_file_used(const Settings& s) { return s.quality.source == QualitySourceKind::Auto || s.quality.source == QualitySourceKind::File; }

unsigned deps_of(size_t t, const Settings& s) {
  return kDeps[t] | ((quality_readers(s) & (1u << t)) ? bit(Step::Quality) : 0u);
}

// `s` and every step that reads it, directly or not.
unsigned with_dependents(Step s, const Settings& settings) {
  unsigned m = bit(s);
  for (size_t t = 0; t < kSteps; ++t)  // steps are in topological order
    if (deps_of(t, settings) & m) m |= 1u << t;
  return m;
}

// `s` and every step it reads, directly or not. Q comes before orientation whatever
// reads it: the slice step's budget check reads it too, and unread it costs nothing.
unsigned with_dependencies(Step s, const Settings& settings) {
  unsigned m = bit(s);
  for (size_t t = kSteps; t-- > 0;)
    if (m & (1u << t)) m |= deps_of(t, settings) | (t >= size_t(Step::Orient) ? bit(Step::Quality) : 0u);
  return m;
}

}  // namespace

const char* step_name(Step s) {
  static const char* names[kSteps] = {"place",           "quality",         "orient",          "slice",
                                      "object_toolpaths", "support_regions", "support_pattern", "gcode"};
  return names[size_t(s)];
}

unsigned steps_reading(const Settings& a, const Settings& b) {
  unsigned steps = 0;
  auto stale_if = [&](bool changed, Step st) {
    if (changed) steps |= bit(st);
  };
  const bool orients = a.orient.mode == OrientMode::Auto || b.orient.mode == OrientMode::Auto;
  stale_if(place_step_options(a) != place_step_options(b), Step::Place);
  // Q: resolve_quality reads quality.source, and uniform_value only when the source is
  // uniform. A new Q stales its readers under `b` (with_dependents); a Q that was not
  // resolved because nothing read it is resolved once something does (the readers that
  // start reading it are stale by their own options).
  const bool same_q = a.quality.source == b.quality.source &&
                      (a.quality.source != QualitySourceKind::Uniform || a.quality.uniform_value == b.quality.uniform_value);
  stale_if(!same_q || (uses_quality(b) && !uses_quality(a)), Step::Quality);
  // Orient fits its optimum to the build volume (orient_placed_mesh).
  stale_if(orients && (orient_options(a) != orient_options(b) || a.printer.bed_x != b.printer.bed_x ||
                       a.printer.bed_y != b.printer.bed_y || a.printer.max_z != b.printer.max_z),
           Step::Orient);
  stale_if(slice_options(a) != slice_options(b), Step::Slice);
  stale_if(print_options(a) != print_options(b), Step::ObjectToolpaths);
  // Regions are the same for every pattern; they exist only when there is support.
  const bool had = a.support.mode != SupportMode::None, has = b.support.mode != SupportMode::None;
  stale_if(had != has || support_options(a) != support_options(b), Step::SupportRegions);
  // support.max_work is the curvy pattern's budget, checked before it runs (check_curvy_work).
  stale_if(a.support.mode != b.support.mode || zigzag_options(a) != zigzag_options(b) ||
               curvy_options(a) != curvy_options(b) || a.support.max_work != b.support.max_work,
           Step::SupportPattern);
  // The G-code: its options, and its footer lists every setting.
  stale_if(steps != 0 || gcode_options(a) != gcode_options(b) || settings_values(a) != settings_values(b), Step::GCode);
  return steps;
}

Session::Session(SessionModel model, const Settings& settings) : model_(std::move(model)), settings_(settings) {
  validate_settings(settings_);
}

void Session::set_settings(const Settings& s) {
  validate_settings(s);
  const unsigned stale = steps_reading(settings_, s);
  settings_ = s;
  // A new Q keeps the pattern's cache (as a stroke does); a stale pattern option clears it.
  for (size_t t = 0; t < kSteps; ++t)
    if (stale & (1u << t)) invalidate(Step(t), /*keep_curvy_cache=*/Step(t) == Step::Quality);
}

void Session::set_quality(std::vector<float> quality, bool reorient) {
  if (!quality.empty() && quality.size() != model_.mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "quality: " + std::to_string(quality.size()) + " values for a model of " +
                                         std::to_string(model_.mesh.vertices.size()) +
                                         " vertices; give one Q per vertex of the model");
  if (quality.empty()) painted_.reset();
  else painted_ = std::make_shared<const std::vector<float>>(std::move(quality));
  // A stroke re-orients only when asked (the model would turn under the brush); the
  // orientation keeps the Q it was found with until then. The pattern's cache makes its
  // next run incremental.
  const bool reorients = reorient && settings_.orient.mode == OrientMode::Auto;
  // Quality re-runs (a copy of the painted Q) even when nothing reads it, so that
  // quality() is always the Q the session holds.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    results_[size_t(Step::Quality)].reset();
  }
  if (reorients) invalidate(Step::Orient);
  if (settings_.support.mode == SupportMode::Curvy) invalidate(Step::SupportPattern, true);
}

void Session::set_model_mesh(TriangleMesh mesh, std::vector<float> quality) {
  if (quality.size() != mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "quality: " + std::to_string(quality.size()) + " values for a model of " +
                                         std::to_string(mesh.vertices.size()) +
                                         " vertices; give one Q per vertex of the new mesh");
  const std::vector<Vec3d>& old = model_.mesh.vertices;
  const size_t common = std::min(old.size(), mesh.vertices.size());
  bool same = common > 0;
  for (size_t v = 0; v < common && same; ++v) same = old[v] == mesh.vertices[v];
  // A step's mesh with the new faces: its own old vertices, the new ones mapped as it mapped the model.
  auto follow = [&](const TriangleMesh& step_mesh) -> std::optional<TriangleMesh> {
    if (!same || step_mesh.vertices.size() != old.size()) return std::nullopt;
    const auto map = fit_affine_map(old, step_mesh.vertices);
    if (!map) return std::nullopt;
    TriangleMesh m;
    m.faces = mesh.faces;
    m.vertices.assign(step_mesh.vertices.begin(), step_mesh.vertices.begin() + ptrdiff_t(common));
    for (size_t v = common; v < mesh.vertices.size(); ++v) m.vertices.push_back(map->apply(mesh.vertices[v]));
    return m;
  };
  const auto placed = get<PlacedModel>(Step::Place);
  const auto oriented = get<OrientedModel>(Step::Orient);
  const auto sliced = get<SlicedModel>(Step::Slice);
  std::shared_ptr<PlacedModel> p;
  std::shared_ptr<OrientedModel> o;
  std::shared_ptr<SlicedModel> s;
  bool ok = placed && oriented && sliced;
  if (ok) {
    // A mesh two steps share is followed once and stays shared.
    std::vector<std::pair<const TriangleMesh*, SharedMesh>> done;
    auto follow_shared = [&](const SharedMesh& m) -> SharedMesh {
      for (const auto& [from, to] : done)
        if (from == m.get()) return to;
      auto f = follow(*m);
      SharedMesh to = f ? std::make_shared<const TriangleMesh>(std::move(*f)) : nullptr;
      done.emplace_back(m.get(), to);
      return to;
    };
    auto pm = follow_shared(placed->mesh), om = follow_shared(oriented->mesh), sm = follow_shared(sliced->mesh);
    ok = pm && om && sm;
    if (ok) {
      p = std::make_shared<PlacedModel>(*placed);
      p->mesh = std::move(pm);
      o = std::make_shared<OrientedModel>(*oriented);
      o->mesh = std::move(om);
      s = std::make_shared<SlicedModel>(*sliced);
      s->mesh = std::move(sm);  // the same surface: the slices stand
    }
  }
  mesh.quality.clear();
  model_.mesh = std::move(mesh);
  painted_ = std::make_shared<const std::vector<float>>(std::move(quality));
  if (!ok) {
    invalidate(Step::Place);
    return;
  }
  invalidate(Step::SupportPattern);  // reads the mesh and Q; its cache knows the old mesh
  auto q = std::make_shared<ModelQuality>();
  q->values = *painted_;
  q->source = "painting";
  put(Step::Place, std::move(p));
  put(Step::Quality, std::move(q));
  put(Step::Orient, std::move(o));
  put(Step::Slice, std::move(s));
}

void Session::set_rotation(const std::array<double, 3>& rotate_deg) {
  if (rotate_deg == rotation_) return;
  rotation_ = rotate_deg;
  invalidate(Step::Slice);
}

void Session::keep_incremental_state(bool keep) {
  incremental_ = keep;
  if (!keep) curvy_cache_.clear();
}

void Session::set_debug_layers(std::vector<size_t> layers) {
  if (layers == debug_layers_) return;
  debug_layers_ = std::move(layers);
  if (settings_.support.mode != SupportMode::Curvy) return;
  // Pictures change no path: the pattern runs again for the layers newly asked for
  // only (curvy_zigzag.hpp keeps the rest), and the G-code stays.
  std::shared_ptr<const void> gcode;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    gcode = results_[size_t(Step::GCode)];
  }
  invalidate(Step::SupportPattern, /*keep_curvy_cache=*/true);
  std::lock_guard<std::mutex> lock(mutex_);
  results_[size_t(Step::GCode)] = std::move(gcode);
}

void Session::invalidate(Step step, bool keep_curvy_cache) {
  const unsigned m = with_dependents(step, settings_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t t = 0; t < kSteps; ++t)
      if (m & (1u << t)) results_[t].reset();
  }
  // The cache holds the pattern's per-layer state: a change that leaves the pattern
  // standing (G-code only: printer.*, filament.*, travel) must not lose it, or the
  // next stroke recomputes every layer.
  // Kept only when nothing the pattern reads but Q is stale with it.
  const unsigned upstream = m & ~(bit(Step::Quality) | bit(Step::SupportPattern) | bit(Step::GCode));
  if ((m & bit(Step::SupportPattern)) && !(keep_curvy_cache && upstream == 0)) curvy_cache_.clear();
}

bool Session::valid(Step step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return results_[size_t(step)] != nullptr;
}

size_t Session::runs(Step step) const { return runs_[size_t(step)]; }

void Session::ensure(Step step, const Progress& progress) {
  const unsigned need = with_dependencies(step, settings_);
  auto wanted = [&](Step t) { return (need & (1u << size_t(t))) && !valid(t); };
  for (size_t t = 0; t < kSteps; ++t) {
    if (!wanted(Step(t))) continue;
    // The object's toolpaths and the support regions both read only the slices: made
    // side by side, each fills the cores the other leaves idle (the regions' top-down
    // column chain is serial). Only the toolpaths report progress (two stages reporting
    // by turns would make a progress line flicker); both observe cancellation. An
    // exception is caught in its branch and thrown after both have stopped: let into
    // TBB, it would cancel the other branch's loops, which would then return early and
    // store a partial result as valid.
    if (Step(t) == Step::ObjectToolpaths && wanted(Step::SupportRegions)) {
      Progress silent;
      silent.cancel = progress.cancel;
      std::exception_ptr failed[2];
      auto guarded = [&](int k, Step s, const Progress& p) {
        try {
          run_step(s, p);
        } catch (...) {
          failed[k] = std::current_exception();
        }
      };
      tbb::parallel_invoke([&] { guarded(0, Step::ObjectToolpaths, progress); },
                           [&] { guarded(1, Step::SupportRegions, silent); });
      for (const auto& e : failed)
        if (e) std::rethrow_exception(e);
      ++runs_[size_t(Step::ObjectToolpaths)];
      ++runs_[size_t(Step::SupportRegions)];
      continue;
    }
    run_step(Step(t), progress);
    ++runs_[t];
  }
}

void Session::run_step(Step step, const Progress& progress) {
  switch (step) {
    case Step::Place: return run_place(progress);
    case Step::Quality: return run_quality(progress);
    case Step::Orient: return run_orient(progress);
    case Step::Slice: return run_slice(progress);
    case Step::ObjectToolpaths: return run_object_toolpaths(progress);
    case Step::SupportRegions: return run_support_regions(progress);
    case Step::SupportPattern: return run_support_pattern(progress);
    case Step::GCode: return run_gcode(progress);
  }
}

template <class T>
std::shared_ptr<const T> Session::get(Step s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::static_pointer_cast<const T>(results_[size_t(s)]);
}

void Session::put(Step s, std::shared_ptr<const void> result) {
  std::lock_guard<std::mutex> lock(mutex_);
  results_[size_t(s)] = std::move(result);
}

std::shared_ptr<const PlacedModel> Session::placed() const { return get<PlacedModel>(Step::Place); }
std::shared_ptr<const ModelQuality> Session::quality() const { return get<ModelQuality>(Step::Quality); }
std::shared_ptr<const OrientedModel> Session::oriented() const { return get<OrientedModel>(Step::Orient); }
std::shared_ptr<const SlicedModel> Session::sliced() const { return get<SlicedModel>(Step::Slice); }
std::shared_ptr<const ObjectPaths> Session::object_toolpaths() const { return get<ObjectPaths>(Step::ObjectToolpaths); }
std::shared_ptr<const SupportRegions> Session::support_regions() const {
  return get<SupportRegions>(Step::SupportRegions);
}
std::shared_ptr<const SupportPaths> Session::support_paths() const { return get<SupportPaths>(Step::SupportPattern); }
std::shared_ptr<const GcodeOutput> Session::gcode() const { return get<GcodeOutput>(Step::GCode); }
void Session::run_place(const Progress&) {
  auto r = std::make_shared<PlacedModel>();
  auto mesh = std::make_shared<TriangleMesh>(model_.mesh);
  {
    ScopedStage t(r->timings, "place");
    r->placement = place_for_settings(*mesh, settings_);
  }
  r->mesh = std::move(mesh);
  put(Step::Place, std::move(r));
}

void Session::run_quality(const Progress&) {
  const auto placed = get<PlacedModel>(Step::Place);
  auto r = std::make_shared<ModelQuality>();
  if (painted_) {
    r->values = *painted_;
    r->source = "painting";
  } else {
    // When a step reads Q, or whenever it is cheap; saliency is not computed for nothing.
    const TriangleMesh& mesh = *placed->mesh;
    const bool cheap = settings_.quality.source == QualitySourceKind::Uniform ||
                       (quality_file_used(settings_) && !mesh.quality.empty() && mesh.quality.size() == mesh.vertices.size());
    if (uses_quality(settings_) || cheap) {
      ScopedStage t(r->timings, "quality");
      QualitySource q = resolve_quality(mesh, settings_.quality);
      if (q.source == "file" && !model_.quality_file.empty()) q.source = "file " + model_.quality_file;
      r->values = std::move(q.values);
      r->source = std::move(q.source);
    }
  }
  put(Step::Quality, std::move(r));
}

void Session::run_orient(const Progress& progress) {
  const auto placed = get<PlacedModel>(Step::Place);
  auto r = std::make_shared<OrientedModel>();
  r->mesh = placed->mesh;  // shared unless it turns
  if (settings_.orient.mode == OrientMode::Auto) {  // paper Sec. 3.3: orient before slicing
    const auto q = get<ModelQuality>(Step::Quality);
    CURVY_ASSERT(q && q->values.size() == r->mesh->vertices.size(), "orientation reads a resolved Q");
    ScopedStage t(r->timings, "orient");
    // Rotates and re-places the vertices of its own copy: Q stays aligned with them.
    auto mesh = std::make_shared<TriangleMesh>(*placed->mesh);
    r->orient = orient_placed_mesh(*mesh, q->values, settings_, progress);
    r->mesh = std::move(mesh);
    r->optimised = true;
    r->message = orient_message(r->orient) + ", quality from " + q->source;
  }
  put(Step::Orient, std::move(r));
}

void Session::run_slice(const Progress& progress) {
  const auto oriented = get<OrientedModel>(Step::Orient);
  auto r = std::make_shared<SlicedModel>();
  r->mesh = oriented->mesh;  // shared unless it turns
  if (rotation_ != std::array<double, 3>{0, 0, 0}) {
    ScopedStage t(r->timings, "rotate");
    PlacementOptions p = placement_options(settings_);
    p.scale = 1;
    p.up = UpAxis::Z;
    p.rotate_deg = rotation_;
    auto mesh = std::make_shared<TriangleMesh>(*oriented->mesh);
    place_on_bed(*mesh, p);
    r->mesh = std::move(mesh);
  }
  const TriangleMesh& mesh = *r->mesh;
  if (settings_.support.mode == SupportMode::Curvy) {
    // Before slicing and the support regions, which at fine layers take minutes
    // themselves: a pattern beyond its budget is refused while that is quick.
    const auto q = get<ModelQuality>(Step::Quality);
    CURVY_ASSERT(q && q->values.size() == mesh.vertices.size(), "the curvy budget reads a resolved Q");
    check_curvy_work(estimate_curvy_work(mesh, settings_, q->values), settings_);
  }
  {
    ScopedStage t(r->timings, "slice");
    // One rule for too-thin models: lower than the first layer's slicing plane
    // (half its height), or no area in any slice; the message names the
    // dimension that is too small, not one that is fine.
    const Vec3d size = mesh.bbox().size();
    const bool too_low = size.z < settings_.print.first_layer_height / 2;
    if (!too_low) r->slices = slice_mesh(mesh, slice_options(settings_), progress);
    bool any = false;
    for (const auto& l : r->slices.layers) any = any || !l.regions.empty();
    if (too_low || !any) {
      char h[200];
      if (too_low)
        std::snprintf(h, sizeof h, "the model has no volume to print: its height is %.4g mm, less than half the "
                      "first layer (%.3g mm)", size.z, settings_.print.first_layer_height);
      else
        std::snprintf(h, sizeof h, "the model has no volume to print: its footprint is %.4g x %.4g mm (height %.4g "
                      "mm), too thin for any slice", size.x, size.y, size.z);
      throw Error(ErrorKind::BadInput, std::string(h) + "; check model.scale and the file's units "
                                                        "(and model.up for +Y-up files)");
    }
    if (r->slices.report.open_chains_closed > 0)
      r->messages.push_back("slicing: closed " + std::to_string(r->slices.report.open_chains_closed) +
                            " open contours (holes in the mesh)");
  }
  put(Step::Slice, std::move(r));
}

void Session::run_object_toolpaths(const Progress& progress) {
  const auto sliced = get<SlicedModel>(Step::Slice);
  auto r = std::make_shared<ObjectPaths>();
  {
    ScopedStage t(r->timings, "toolpaths");
    r->layers = generate_object_toolpaths(sliced->slices.layers, print_options(settings_), progress);
  }
  put(Step::ObjectToolpaths, std::move(r));
}

void Session::run_support_regions(const Progress& progress) {
  const auto sliced = get<SlicedModel>(Step::Slice);
  auto r = std::make_shared<SupportRegions>();
  if (settings_.support.mode != SupportMode::None) {
    ScopedStage t(r->timings, "support_regions");
    r->support = generate_support_regions(sliced->slices.layers, support_options(settings_), progress);
  }
  put(Step::SupportRegions, std::move(r));
}

SupportPaths make_support_paths(const std::vector<LayerToolpaths>& object, const SupportResult& regions,
                                const TriangleMesh& mesh, const std::vector<float>& quality, const Settings& settings,
                                const Progress& progress, const std::vector<size_t>& debug_layers, CurvyCache* cache) {
  SupportPaths r;
  r.mode = settings.support.mode;
  r.groups.resize(object.size());
  if (r.mode == SupportMode::Zigzag) {
    ScopedStage t(r.timings, "support_pattern");
    auto groups = zigzag_support(regions, zigzag_options(settings), progress);
    for (size_t i = 0; i < groups.size() && i < r.groups.size(); ++i)
      if (!groups[i].empty()) r.groups[i] = std::make_shared<const std::vector<PathGroup>>(std::move(groups[i]));
  } else if (r.mode == SupportMode::Curvy) {
    // Exact areas now; the estimate from the mesh (run_slice) saw them before slicing.
    check_curvy_work(estimate_curvy_work(regions, settings, quality), settings);
    ScopedStage t(r.timings, "support_pattern");
    CurvyOptions copt = curvy_options(settings);
    copt.debug_layers = debug_layers;
    CurvySupport c = generate_curvy_support(object, regions, mesh, quality, copt, progress, cache);
    for (size_t i = 0; i < c.groups.size() && i < r.groups.size(); ++i) r.groups[i] = std::move(c.groups[i]);
    r.curvy = std::move(c.report);
    r.debug = std::move(c.debug);
    r.layers_placed = c.layers_placed;
  }
  return r;
}

void Session::run_support_pattern(const Progress& progress) {
  const auto sliced = get<SlicedModel>(Step::Slice);
  const auto object = get<ObjectPaths>(Step::ObjectToolpaths);
  const auto regions = get<SupportRegions>(Step::SupportRegions);
  const auto q = get<ModelQuality>(Step::Quality);
  CURVY_ASSERT(q && (settings_.support.mode != SupportMode::Curvy || q->values.size() == sliced->mesh->vertices.size()),
               "the curvy pattern reads a resolved Q");
  auto r = std::make_shared<SupportPaths>(make_support_paths(object->layers, regions->support, *sliced->mesh, q->values,
                                                             settings_, progress, debug_layers_,
                                                             incremental_ ? &curvy_cache_ : nullptr));
  put(Step::SupportPattern, std::move(r));
}

namespace {
// Support first on each layer (after a skirt, which opens it), then the object: the
// writer reads both in that order, neither merged nor copied.
LayerSource session_layers(const ObjectPaths& object, const SupportPaths& paths) {
  return [&object, &paths](size_t i) {
    const std::vector<PathGroup>* support = i < paths.groups.size() && paths.groups[i] ? paths.groups[i].get() : nullptr;
    return LayerView{&object.layers[i], support};
  };
}
}  // namespace

GcodeStats write_session_gcode(std::string& text, const ObjectPaths& object, const SupportPaths& paths,
                               const Settings& settings) {
  return write_gcode(text, object.layers.size(), session_layers(object, paths), gcode_options(settings),
                     settings_values(settings));
}

GcodeStats write_session_gcode(std::ostream& out, const ObjectPaths& object, const SupportPaths& paths,
                               const Settings& settings) {
  return write_gcode(out, object.layers.size(), session_layers(object, paths), gcode_options(settings),
                     settings_values(settings));
}

void Session::run_gcode(const Progress& progress) {
  const auto object = get<ObjectPaths>(Step::ObjectToolpaths);
  const auto paths = get<SupportPaths>(Step::SupportPattern);
  auto r = std::make_shared<GcodeOutput>();
  {
    ScopedStage t(r->timings, "gcode");
    progress("gcode", 0);
    r->stats = write_session_gcode(r->text, *object, *paths, settings_);
    progress("gcode", 1);
  }
  put(Step::GCode, std::move(r));
}

}  // namespace curvy
