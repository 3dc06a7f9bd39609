#include "curvy/pipeline/session.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <sstream>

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

// What each step reads of the others' results (the DAG in session.hpp).
constexpr unsigned kDeps[kSteps] = {
    0,                                                    // Place: the model
    bit(Step::Place),                                     // Orient
    bit(Step::Orient),                                    // Slice
    bit(Step::Slice),                                     // ObjectToolpaths
    bit(Step::Slice),                                     // SupportRegions
    bit(Step::ObjectToolpaths) | bit(Step::SupportRegions) | bit(Step::Slice),  // SupportPattern (f, mesh)
    bit(Step::ObjectToolpaths) | bit(Step::SupportPattern),                     // GCode
};

// `s` and every step that reads it, directly or not.
unsigned with_dependents(Step s) {
  unsigned m = bit(s);
  for (size_t t = 0; t < kSteps; ++t)  // steps are in topological order
    if (kDeps[t] & m) m |= 1u << t;
  return m;
}

// `s` and every step it reads, directly or not.
unsigned with_dependencies(Step s) {
  unsigned m = bit(s);
  for (size_t t = kSteps; t-- > 0;)
    if (m & (1u << t)) m |= kDeps[t];
  return m;
}

// Q drives orientation (Sec. 3.3) and the curvy density (Sec. 3.4).
bool uses_quality(const Settings& s) { return s.orient.mode == OrientMode::Auto || s.support.mode == SupportMode::Curvy; }
bool quality_file_used(const Settings& s) { return s.quality.source == QualitySourceKind::Auto || s.quality.source == QualitySourceKind::File; }

}  // namespace

const char* step_name(Step s) {
  static const char* names[kSteps] = {"place", "orient", "slice", "object_toolpaths", "support_regions",
                                      "support_pattern", "gcode"};
  return names[size_t(s)];
}

unsigned steps_reading(const Settings& a, const Settings& b) {
  unsigned steps = 0;
  auto stale_if = [&](bool changed, Step st) {
    if (changed) steps |= bit(st);
  };
  const bool orients = a.orient.mode == OrientMode::Auto || b.orient.mode == OrientMode::Auto;
  // Place resolves Q after placing (resolve_quality: quality.source, and uniform_value
  // only when the source is uniform).
  const bool same_q = a.quality.source == b.quality.source &&
                      (a.quality.source != QualitySourceKind::Uniform || a.quality.uniform_value == b.quality.uniform_value);
  stale_if(place_step_options(a) != place_step_options(b) || !same_q, Step::Place);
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
  for (size_t t = 0; t < kSteps; ++t)
    if (stale & (1u << t)) invalidate(Step(t));
}

void Session::set_quality(std::vector<float> quality, bool reorient) {
  if (!quality.empty() && quality.size() != model_.mesh.vertices.size())
    throw Error(ErrorKind::BadInput, "quality: " + std::to_string(quality.size()) + " values for a model of " +
                                         std::to_string(model_.mesh.vertices.size()) +
                                         " vertices; give one Q per vertex of the model");
  if (quality.empty()) painted_.reset();
  else painted_ = std::make_shared<const std::vector<float>>(std::move(quality));
  if (reorient && settings_.orient.mode == OrientMode::Auto) invalidate(Step::Orient);
  // Only the curvy pattern reads Q; its cache makes the next run incremental.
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
    auto pm = follow(placed->mesh), om = follow(oriented->mesh), sm = follow(sliced->mesh);
    ok = pm && om && sm;
    if (ok) {
      p = std::make_shared<PlacedModel>(*placed);
      p->mesh = std::move(*pm);
      if (!p->quality.empty()) p->quality = quality;
      o = std::make_shared<OrientedModel>(*oriented);
      o->mesh = std::move(*om);
      s = std::make_shared<SlicedModel>(*sliced);
      s->mesh = std::move(*sm);  // the same surface: the slices stand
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
  resolved_.reset();
  put(Step::Place, std::move(p));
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
  const unsigned m = with_dependents(step);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t t = 0; t < kSteps; ++t)
      if (m & (1u << t)) results_[t].reset();
  }
  // The cache holds the pattern's per-layer state: a change that leaves the pattern
  // standing (G-code only: printer.*, filament.*, travel) must not lose it, or the
  // next stroke recomputes every layer.
  if ((m & bit(Step::SupportPattern)) && !(keep_curvy_cache && step == Step::SupportPattern)) curvy_cache_.clear();
  if (m & bit(Step::Place)) resolved_.reset();
}

bool Session::valid(Step step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return results_[size_t(step)] != nullptr;
}

size_t Session::runs(Step step) const { return runs_[size_t(step)]; }

void Session::ensure(Step step, const Progress& progress) {
  const unsigned need = with_dependencies(step);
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
std::shared_ptr<const OrientedModel> Session::oriented() const { return get<OrientedModel>(Step::Orient); }
std::shared_ptr<const SlicedModel> Session::sliced() const { return get<SlicedModel>(Step::Slice); }
std::shared_ptr<const ObjectPaths> Session::object_toolpaths() const { return get<ObjectPaths>(Step::ObjectToolpaths); }
std::shared_ptr<const SupportRegions> Session::support_regions() const {
  return get<SupportRegions>(Step::SupportRegions);
}
std::shared_ptr<const SupportPaths> Session::support_paths() const { return get<SupportPaths>(Step::SupportPattern); }
std::shared_ptr<const GcodeOutput> Session::gcode() const { return get<GcodeOutput>(Step::GCode); }
std::shared_ptr<const std::vector<float>> Session::pattern_quality() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pattern_q_;
}

std::shared_ptr<const std::vector<float>> Session::quality_for_steps(StageTimings& timings) {
  if (painted_) return painted_;
  const auto placed = get<PlacedModel>(Step::Place);
  if (!placed->quality_source.empty()) return std::shared_ptr<const std::vector<float>>(placed, &placed->quality);
  if (!resolved_) {
    ScopedStage t(timings, "quality");
    resolved_ = std::make_shared<const std::vector<float>>(resolve_quality(placed->mesh, settings_.quality).values);
  }
  return resolved_;
}

void Session::run_place(const Progress&) {
  auto r = std::make_shared<PlacedModel>();
  r->mesh = model_.mesh;
  {
    ScopedStage t(r->timings, "place");
    r->placement = place_for_settings(r->mesh, settings_);
  }
  // Q when a step reads it, or whenever it is cheap; saliency is not computed for nothing.
  const bool cheap = settings_.quality.source == QualitySourceKind::Uniform ||
                     (quality_file_used(settings_) && !r->mesh.quality.empty() &&
                      r->mesh.quality.size() == r->mesh.vertices.size());
  if (uses_quality(settings_) || cheap) {
    ScopedStage t(r->timings, "quality");
    QualitySource q = resolve_quality(r->mesh, settings_.quality);
    if (q.source == "file" && !model_.quality_file.empty()) q.source = "file " + model_.quality_file;
    r->quality = std::move(q.values);
    r->quality_source = std::move(q.source);
  }
  put(Step::Place, std::move(r));
}

void Session::run_orient(const Progress& progress) {
  const auto placed = get<PlacedModel>(Step::Place);
  auto r = std::make_shared<OrientedModel>();
  r->mesh = placed->mesh;
  if (settings_.orient.mode == OrientMode::Auto) {  // paper Sec. 3.3: orient before slicing
    const auto q = quality_for_steps(r->timings);
    ScopedStage t(r->timings, "orient");
    // Rotates and re-places the vertices in place: Q stays aligned with them.
    r->orient = orient_placed_mesh(r->mesh, *q, settings_, progress);
    r->optimised = true;
    r->message = orient_message(r->orient) + ", quality from " +
                 (painted_ ? std::string("painting") : placed->quality_source.empty() ? setting_text(settings_, "quality.source")
                                                                                      : placed->quality_source);
  }
  put(Step::Orient, std::move(r));
}

void Session::run_slice(const Progress& progress) {
  const auto oriented = get<OrientedModel>(Step::Orient);
  auto r = std::make_shared<SlicedModel>();
  r->mesh = oriented->mesh;
  if (rotation_ != std::array<double, 3>{0, 0, 0}) {
    ScopedStage t(r->timings, "rotate");
    PlacementOptions p = placement_options(settings_);
    p.scale = 1;
    p.up = UpAxis::Z;
    p.rotate_deg = rotation_;
    place_on_bed(r->mesh, p);
  }
  if (settings_.support.mode == SupportMode::Curvy) {
    // Before slicing and the support regions, which at fine layers take minutes
    // themselves: a pattern beyond its budget is refused while that is quick.
    const auto q = quality_for_steps(r->timings);
    check_curvy_work(estimate_curvy_work(r->mesh, settings_, *q), settings_);
  }
  {
    ScopedStage t(r->timings, "slice");
    // One rule for too-thin models: lower than the first layer's slicing plane
    // (half its height), or no area in any slice; the message names the
    // dimension that is too small, not one that is fine.
    const Vec3d size = r->mesh.bbox().size();
    const bool too_low = size.z < settings_.print.first_layer_height / 2;
    if (!too_low) r->slices = slice_mesh(r->mesh, slice_options(settings_), progress);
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
  StageTimings qt;
  std::shared_ptr<const std::vector<float>> q;
  if (settings_.support.mode == SupportMode::Curvy) q = quality_for_steps(qt);
  static const std::vector<float> kNone;
  auto r = std::make_shared<SupportPaths>(make_support_paths(object->layers, regions->support, sliced->mesh,
                                                             q ? *q : kNone, settings_, progress, debug_layers_,
                                                             incremental_ ? &curvy_cache_ : nullptr));
  r->timings.stages.insert(r->timings.stages.begin(), qt.stages.begin(), qt.stages.end());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pattern_q_ = q;
  }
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
