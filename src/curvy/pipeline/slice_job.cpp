#include "curvy/pipeline/slice_job.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <chrono>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/schema.hpp"

namespace curvy {

namespace {
// Before the G-code is written, what the session freed goes back to the system. glibc
// keeps freed pages in its per-thread arenas, and the writer's allocations came on top of
// them: the job's peak RSS was there (bunny x40 61 -> 54.5 MB, armadillo x80 101 -> 81 MB
// with this one trim, at no measurable cost; trims before the pattern lowered nothing and
// cost the bunny 4% to fault the pages in again; trimming on every free,
// MALLOC_TRIM_THRESHOLD_=0, cost 16-73% of the time: docs/benchmarks.md). A one-shot job's
// choice: the Studio keeps its freed memory on purpose (app/studio/main.cpp).
void return_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}
bool quality_file_used(const Settings& s) { return s.quality.source == QualitySourceKind::Auto || s.quality.source == QualitySourceKind::File; }

// Appends a step's stage timings to the job's.
void add_timings(StageTimings& to, const StageTimings& from) {
  to.stages.insert(to.stages.end(), from.stages.begin(), from.stages.end());
}
}  // namespace

SessionModel load_model(const SliceJobInput& in, const Settings& settings, SliceJobResult& r) {
  r.model = in.model;
  SessionModel m;
  {
    ScopedStage t(r.timings, "load");
    MeshReadOptions ro;
    ro.max_triangles = static_cast<size_t>(settings.model.max_triangles);
    ro.notes = &r.messages;
    m.mesh = load_mesh(in.model, ro);
    r.input_faces = m.mesh.faces.size();
  }
  {
    ScopedStage t(r.timings, "validate");
    r.validation = validate_and_repair(m.mesh, in.model.string());
    for (auto& msg : r.validation.messages()) r.messages.push_back(std::move(msg));
  }
  if (!in.quality.empty()) {
    if (quality_file_used(settings)) {
      ScopedStage t(r.timings, "quality_file");
      // In the model file's coordinates, so before placement; repair kept every vertex.
      m.mesh.quality = load_quality_for(m.mesh, in.quality, &r.messages);
      m.quality_file = in.quality.string();
    } else {
      r.messages.push_back("quality: " + in.quality.string() + " not used because quality.source=" +
                           setting_text(settings, "quality.source"));
    }
  }
  return m;
}

PlacementOptions place_step_options(const Settings& settings) {
  PlacementOptions place = placement_options(settings);
  // With orientation to come, the size is checked after it (the optimiser
  // takes the best orientation that fits): here only scale, turn and drop.
  if (settings.orient.mode == OrientMode::Auto) place.bed_x_mm = place.bed_y_mm = place.max_z_mm = 1e9;
  return place;
}

PlacementResult place_for_settings(TriangleMesh& mesh, const Settings& settings) {
  return place_on_bed(mesh, place_step_options(settings));
}

TriangleMesh load_placed_mesh(const SliceJobInput& in, const Settings& settings, SliceJobResult& r) {
  TriangleMesh mesh = load_model(in, settings, r).mesh;
  ScopedStage t(r.timings, "place");
  r.placement = place_for_settings(mesh, settings);
  return mesh;
}

TriangleMesh load_placed_mesh(const std::filesystem::path& model, const Settings& settings, SliceJobResult& r) {
  return load_placed_mesh(SliceJobInput{model, {}}, settings, r);
}

QualitySource placed_quality(const TriangleMesh& placed, const SliceJobInput& in, const Settings& settings) {
  QualitySource q = resolve_quality(placed, settings.quality);
  if (q.source == "file" && !in.quality.empty()) q.source = "file " + in.quality.string();
  return q;
}

namespace {
// The job's record of the steps up to orientation.
void report_prepared(const Session& session, SliceJobResult& r) {
  const auto placed = session.placed();
  const auto quality = session.quality();
  const auto oriented = session.oriented();
  add_timings(r.timings, placed->timings);
  add_timings(r.timings, quality->timings);
  add_timings(r.timings, oriented->timings);
  r.placement = placed->placement;
  r.quality_source = quality->source;
  if (oriented->optimised) {
    r.messages.push_back(oriented->message);
    r.placement.size_mm = oriented->mesh->bbox().size();  // the summary reports the oriented size
  }
}
}  // namespace

PreparedModel prepare_model(const SliceJobInput& in, const Settings& settings, SliceJobResult& r,
                            const Progress& progress) {
  Session session(load_model(in, settings, r), settings);
  session.ensure(Step::Orient, progress);
  report_prepared(session, r);
  PreparedModel p;
  p.mesh = *session.oriented()->mesh;
  p.quality = session.quality()->values;
  p.quality_source = session.quality()->source;
  return p;
}

namespace {
// Everything extruded (skirt and brim included, which lie outside the placed
// model) must be on the bed: a skirt 100 mm away runs off a 220 mm bed.
void check_on_bed(const GcodeStats& stats, const PrinterSettings& printer) {
  constexpr double kSlack_mm = 1e-3;  // G-code coordinates are rounded to 1 um
  for (const auto& [type, b] : stats.extent_by_type) {
    if (b.empty()) continue;
    if (b.min.x >= -kSlack_mm && b.min.y >= -kSlack_mm && b.max.x <= printer.bed_x + kSlack_mm &&
        b.max.y <= printer.bed_y + kSlack_mm)
      continue;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "the %s extrusions reach X %.1f..%.1f, Y %.1f..%.1f mm, beyond the %.0f x %.0f mm bed "
                  "(printer.bed_x, printer.bed_y); reduce print.skirt_distance or the brim, or scale the model down",
                  type.empty() ? "untyped" : type.c_str(), b.min.x, b.max.x, b.min.y, b.max.y, printer.bed_x,
                  printer.bed_y);
    throw Error(ErrorKind::BadSettings, buf);
  }
}
}  // namespace

SliceJobResult run_slice_job(const std::filesystem::path& model, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress,
                             const SliceJobOptions& job) {
  return run_slice_job(SliceJobInput{model, {}}, settings, out_gcode, progress, job);
}

SliceJobResult run_slice_job(const SliceJobInput& in, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress,
                             const SliceJobOptions& job) {
  const auto started = std::chrono::steady_clock::now();
  validate_settings(settings);
  check_output_folder(out_gcode);  // fail before minutes of work, not after
  SliceJobResult r;
  progress("load", 0);
  std::shared_ptr<const ObjectPaths> object;
  std::shared_ptr<const SupportPaths> support;
  {
    // The same steps as the Studio's: one session, every step once, up to the
    // paths. The session goes at the end of this block, and with it the meshes,
    // slices and support regions: the G-code needs only the paths.
    Session session(load_model(in, settings, r), settings);
    session.keep_incremental_state(false);  // one run: no memory for strokes to come
    session.set_debug_layers(job.debug_layers);
    session.ensure(Step::SupportPattern, progress);
    report_prepared(session, r);
    const auto sliced = session.sliced();
    add_timings(r.timings, sliced->timings);
    r.slicing = sliced->slices.report;
    for (const auto& m : sliced->messages) r.messages.push_back(m);
    object = session.object_toolpaths();
    add_timings(r.timings, object->timings);
    add_timings(r.timings, session.support_regions()->timings);
    support = session.support_paths();
  }
  return_free_memory();
  add_timings(r.timings, support->timings);
  if (support->mode == SupportMode::Curvy) {
    r.curvy = support->curvy;
    r.curvy_debug = support->debug;
    r.has_curvy = true;
  }
  {
    // Streamed into the temporary file (the text is never copied whole); the
    // rename waits until the extrusions are known to be on the bed.
    ScopedStage t(r.timings, "gcode");
    progress("gcode", 0);
    write_file_atomically(out_gcode, [&](std::ostream& out) {
      r.gcode = write_session_gcode(out, *object, *support, settings);
      check_on_bed(r.gcode, settings.printer);
    });
    progress("gcode", 1);
  }
  // The object's toolpaths and the support regions run side by side (Session::ensure):
  // the job's time is its wall clock, not the stages' sum.
  r.timings.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

std::string slice_stats_json(const SliceJobResult& r) {
  nlohmann::ordered_json j;
  j["model"] = r.model.string();
  j["input_faces"] = r.input_faces;
  j["layers"] = r.gcode.layers;
  j["filament_mm"] = r.gcode.filament_mm;
  j["filament_cm3"] = r.gcode.filament_cm3;
  j["filament_g"] = r.gcode.filament_g;
  j["print_time_s"] = r.gcode.print_time_s;
  j["travel_mm"] = r.gcode.travel_mm;
  j["retractions"] = r.gcode.retractions;
  j["extrusion_mm_by_type"] = r.gcode.extrusion_mm_by_type;
  j["filament_mm_by_type"] = r.gcode.filament_mm_by_type;
  j["time_s_by_type"] = r.gcode.time_s_by_type;
  j["size_mm"] = {r.placement.size_mm.x, r.placement.size_mm.y, r.placement.size_mm.z};
  j["mesh"] = {{"faces", r.validation.faces},
               {"shells", r.validation.shells},
               {"boundary_edges", r.validation.boundary_edges},
               {"non_manifold_edges", r.validation.non_manifold_edges},
               {"repaired_flipped_faces", r.validation.flipped_faces},
               {"removed_degenerate_faces", r.validation.degenerate_faces},
               {"removed_duplicate_faces", r.validation.duplicate_faces}};
  nlohmann::ordered_json stages;
  for (const auto& [name, secs] : r.timings.stages) stages[name] = secs;
  j["timings_s"] = stages;
  j["total_s"] = r.timings.total();
  if (r.has_curvy) {
    const CurvyLayerReport t = r.curvy.total();
    nlohmann::ordered_json c;
    c["layers"] = r.curvy.layers.size();
    c["streamlines"] = t.lines;
    c["carried"] = t.carried;
    c["gap_fill_lines"] = t.gap_fill_lines;
    c["gap_teeth"] = t.gap_teeth;
    c["lone_stubs"] = t.lone_stubs;
    c["dropped_short"] = t.dropped_short;
    c["dropped_length_mm"] = t.dropped_length_mm;
    c["paths"] = t.paths;
    c["connectors_straight"] = t.connectors_straight;
    c["connectors_boundary"] = t.connectors_boundary;
    c["connectors_kept_clear"] = t.connectors_kept_clear;
    c["paths_joined"] = t.paths_joined;
    c["grazing_cut"] = t.grazing_cut;
    c["zigzag_islands"] = t.zigzag_islands;
    c["line_length_mm"] = t.line_length_mm;
    c["under_object_mm2"] = t.e_area_mm2;
    c["uncovered_mm2"] = t.uncovered_mm2;
    c["max_gap_mm"] = t.max_gap_mm;
    c["healed"] = t.healed;
    static const char* names[kStopReasons] = {"boundary", "singular", "too_close", "sharp_turn", "max_length"};
    nlohmann::ordered_json stops;
    for (int k = 0; k < kStopReasons; ++k) stops[names[k]] = t.stops[k];
    c["stops"] = stops;
    c["cpu_s"] = {{"fields", r.curvy.fields_s}, {"streamlines", r.curvy.streamlines_s}, {"connect", r.curvy.connect_s}};
    nlohmann::ordered_json per;
    for (const auto& l : r.curvy.layers)
      per.push_back({{"layer", l.index}, {"streamlines", l.lines}, {"paths", l.paths}, {"max_gap_mm", l.max_gap_mm},
                     {"uncovered_mm2", l.uncovered_mm2}});
    c["per_layer"] = per;
    j["curvy"] = c;
  }
  if (!r.quality_source.empty()) j["quality_source"] = r.quality_source;
  j["messages"] = r.messages;
  return j.dump(2);
}

}  // namespace curvy
