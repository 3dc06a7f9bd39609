// The Document's generation: the session run on the worker (orient, slice, support, the
// G-code and the figures of curvy against the zigzag), shown as soon as the pattern is done;
// and the layer view's fields of one layer.
#include <algorithm>
#include <cstdio>

#include "curvy/core/error.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/support_figures.hpp"
#include "curvy/settings/schema.hpp"
#include "document.hpp"
#include "document_jobs.hpp"

namespace curvy::studio {

namespace {

// A generation's G-code and the figures read off it, into the preview (when the G-code is
// ready, and again with the baseline when the job is done).
void set_gcode(SupportPreview& v, const std::shared_ptr<const GcodeOutput>& gcode, const PatternStats& stats,
               double gcode_seconds) {
  v.gcode = gcode;
  v.stats = stats;
  v.filament_g = gcode->stats.filament_g;
  v.print_time_s = gcode->stats.print_time_s;
  v.support_filament_mm = stats.print.support_filament_mm;
  v.object_filament_mm = gcode->stats.filament_mm - stats.print.support_filament_mm;
  v.gcode_seconds = gcode_seconds;
}

}  // namespace

void Document::start_layer_view(size_t layer) {
  if (!preview_ || preview_->mode != SupportMode::Curvy || !engine_->session) return;
  const std::shared_ptr<Engine> engine = engine_;
  const uint64_t id = preview_->id;
  run_job(JobKind::LayerView, [engine, layer, id](const Progress& progress) -> Apply {
    // Only the layer newly asked for runs again (Session::set_debug_layers).
    engine->session->set_debug_layers({layer});
    engine->session->ensure(Step::SupportPattern, progress);
    std::shared_ptr<const CurvyLayerDebug> debug;
    for (const CurvyLayerDebug& l : engine->session->support_paths()->debug)
      if (l.index == layer) debug = std::make_shared<const CurvyLayerDebug>(l);
    return [debug, id](Document& d) {
      if (d.preview_ && d.preview_->id == id) d.layer_debug_ = debug;
    };
  });
}

void Document::start_generate() {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open one first (File > Open)");
  if (!can_start(JobKind::Generate)) throw Error(ErrorKind::BadInput, std::string("'") + job_name(status().kind) +
                                                   "' is still running; wait for it or press Cancel");
  Settings s = settings_;
  if (s.support.mode == SupportMode::None) s.support.mode = SupportMode::Curvy;
  s.quality.source = QualitySourceKind::File;  // the painted Q is the truth
  validate_settings(s);       // a bad combination is reported before any work
  // Q per vertex of the model file's mesh, which is the session's model (same indexing).
  auto q = std::make_shared<std::vector<float>>(field_->values());
  auto placed = std::make_shared<TriangleMesh>(placed_);
  std::shared_ptr<TriangleMesh> model;  // for a new session, or the refined mesh for the kept one
  const uint64_t mv = field_->mesh_version();
  const bool new_mesh = engine_->session && engine_->mesh_version != mv;
  if (!engine_->session || new_mesh) {
    model = std::make_shared<TriangleMesh>(file_);
    model->quality = *q;
  }
  const std::shared_ptr<Engine> engine = engine_;
  const uint64_t qv = quality_version_;
  const uint64_t id = ++preview_serial_;
  run_job(JobKind::Generate, [=, this](const Progress& progress) mutable -> Apply {
    const double t0 = now_s();
    std::optional<OrientOutcome> o;
    if (s.orient.mode == OrientMode::Auto) {  // orient here, so the view shows what is sliced
      o = orient_step(*placed, *q, s, progress);
      s.model.rotate_deg = o->rotate_deg;
    }
    s.orient.mode = OrientMode::None;  // the rotation is in model.rotate_deg
    if (!engine->session) {
      engine->session = std::make_unique<Session>(SessionModel{std::move(*model), ""}, s);
      engine->quality_version = qv;
      engine->mesh_version = mv;
    } else {
      engine->session->set_settings(s);  // stales only the steps reading a changed key
    }
    Session& session = *engine->session;
    if (new_mesh) {  // refined (or undone): the slices stay, the pattern re-runs
      session.set_model_mesh(std::move(*model), *q);
      engine->mesh_version = mv;
      engine->quality_version = qv;
    } else if (engine->quality_version != qv) {
      session.set_quality(*q);  // a stroke: the support pattern only
      engine->quality_version = qv;
    }
    // 1. The paths, shown as soon as the pattern is done: straight from the Session's
    //    snapshots, without writing the G-code and reading it back.
    session.ensure(Step::SupportPattern, progress);
    const double t_pattern = now_s();
    progress("preview", 0);
    const GcodeOptions go = gcode_options(s);
    const auto object = session.object_toolpaths();
    const auto pattern = session.support_paths();
    const auto regions = session.support_regions();
    if (engine->view_object != object) {  // the object's paths change with geometry and print settings only
      auto layers = std::make_shared<std::vector<LayerPaths>>(object->layers.size());
      for (size_t i = 0; i < object->layers.size(); ++i) {
        LayerPaths& l = (*layers)[i];
        l.layer = int(i);
        l.z_mm = object->layers[i].print_z;
        l.height_mm = object->layers[i].height_mm;
        append_layer_paths(l, object->layers[i].groups, go.filament_diameter_mm);
      }
      engine->object_layers = std::move(layers);
      engine->view_object = object;
    }
    auto p = std::make_shared<SupportPreview>();
    p->id = id;
    p->quality_version = qv;
    p->mode = s.support.mode;
    p->object_layers = engine->object_layers;
    p->regions = regions;
    p->layers.resize(object->layers.size());
    for (size_t i = 0; i < object->layers.size(); ++i) {
      LayerPaths& l = p->layers[i];
      l.layer = int(i);
      l.z_mm = object->layers[i].print_z;
      l.height_mm = object->layers[i].height_mm;
      if (i < pattern->groups.size() && pattern->groups[i]) append_layer_paths(l, *pattern->groups[i], go.filament_diameter_mm);
    }
    p->messages = session.sliced()->messages;
    p->view_seconds = now_s() - t0;
    const double t_view = now_s();
    post([p, o, qv](Document& d) {
      if (o) {
        d.settings_.model.rotate_deg = o->rotate_deg;
        d.orient_before_ = o->before;
        d.orient_after_ = o->after;
        d.log_.push_back(o->message);
        d.replace();
      }
      d.preview_ = std::make_unique<SupportPreview>(*p);
      d.preview_stale_ = d.quality_version_ != qv;
      d.layer_debug_.reset();
    });
    generate_yields_ = true;  // from here on only the G-code and figures run: a newer design preempts them

    // 2. The G-code (Export) and its figures.
    session.ensure(Step::GCode, progress);
    const double t_gcode = now_s();
    const auto gcode = session.gcode();
    const auto sliced = session.sliced();
    const TriangleMesh& mesh = *sliced->mesh;
    PatternStats stats;
    stats.print = print_figures(gcode->stats, go);
    stats.contact = support_contact(regions->support, pattern->groups, mesh, *q);
    stats.paths = support_path_figures(pattern->groups);
    stats.ready = true;
    const double gcode_seconds = now_s() - t0;
    // The G-code can be exported now, as `curvy slice` would have written it; the
    // baseline's figures follow.
    post([=](Document& d) {
      if (d.preview_ && d.preview_->id == id) set_gcode(*d.preview_, gcode, stats, gcode_seconds);
    });

    // 3. The baseline zigzag over the same regions (kept while they and the settings stay:
    //    after a stroke only its contact on the new Q is measured again).
    progress("baseline zigzag", 0);
    PatternStats baseline = stats;
    if (s.support.mode != SupportMode::Zigzag) {
      const auto values = settings_values(s);
      if (engine->baseline_regions != regions || engine->baseline_object != object ||
          engine->baseline_settings != values) {
        engine->baseline = zigzag_baseline(s, *object, *regions, progress);
        engine->baseline_regions = regions;
        engine->baseline_object = object;
        engine->baseline_settings = values;
      }
      baseline.print = print_figures(engine->baseline.stats, go);
      baseline.contact = support_contact(regions->support, engine->baseline.paths->groups, mesh, *q);
      baseline.paths = support_path_figures(engine->baseline.paths->groups);
    }
    std::array<size_t, kSteps> runs{};
    for (size_t k = 0; k < kSteps; ++k) runs[k] = session.runs(Step(k));
    char line[200];
    std::snprintf(line, sizeof line,
                  "support pattern: %zu layers placed; paths shown after %.2f s (pipeline %.2f s), G-code %.2f s, "
                  "figures and baseline %.2f s",
                  pattern->layers_placed, p->view_seconds, t_pattern - t0, t_gcode - t_view, now_s() - t_gcode);
    const std::string message = line;
    const double seconds = now_s() - t0;
    return [=](Document& d) {
      d.log_.push_back(message);
      char msg[160];
      std::snprintf(msg, sizeof msg, "generated %zu layers in %.2f s", p->layers.size(), seconds);
      d.log_.push_back(msg);
      if (!d.preview_ || d.preview_->id != id) return;  // replaced meanwhile (a new placement)
      SupportPreview& v = *d.preview_;
      set_gcode(v, gcode, stats, gcode_seconds);
      v.baseline = baseline;
      v.step_runs = runs;
      v.seconds = seconds;
      for (const auto& m : p->messages) d.log_.push_back(m);
    };
  });
}

}  // namespace curvy::studio
