#include "curvy/pipeline/slice_job.hpp"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/quality/quality_io.hpp"
#include "curvy/pipeline/options.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/schema.hpp"

namespace curvy {

namespace {
/// Whether a step of the job reads Q: orientation (paper Sec. 3.3) for now.
// Q drives orientation (Sec. 3.3) and the curvy density (Sec. 3.4).
bool job_uses_quality(const Settings& s) {
  return s.orient.mode == "auto" || s.support.mode == SupportMode::Curvy;
}

bool quality_file_used(const Settings& s) { return s.quality.source == "auto" || s.quality.source == "file"; }
}  // namespace

TriangleMesh load_placed_mesh(const SliceJobInput& in, const Settings& settings, SliceJobResult& r) {
  r.model = in.model;
  TriangleMesh mesh;
  {
    ScopedStage t(r.timings, "load");
    MeshReadOptions ro;
    ro.max_triangles = static_cast<size_t>(settings.model.max_triangles);
    mesh = load_mesh(in.model, ro);
    r.input_faces = mesh.faces.size();
  }
  {
    ScopedStage t(r.timings, "validate");
    r.validation = validate_and_repair(mesh, in.model.string());
    for (auto& m : r.validation.messages()) r.messages.push_back(std::move(m));
  }
  if (!in.quality.empty()) {
    if (quality_file_used(settings)) {
      ScopedStage t(r.timings, "quality_file");
      // In the model file's coordinates, so before placement; repair kept every vertex.
      mesh.quality = load_quality_for(mesh, in.quality);
    } else {
      r.messages.push_back("quality: " + in.quality.string() + " not used because quality.source=" +
                           settings.quality.source);
    }
  }
  {
    ScopedStage t(r.timings, "place");
    PlacementOptions place = placement_options(settings);
    // With orientation to come, the size is checked after it (the optimiser
    // takes the best orientation that fits): here only scale, turn and drop.
    if (settings.orient.mode == "auto") place.bed_x_mm = place.bed_y_mm = place.max_z_mm = 1e9;
    r.placement = place_on_bed(mesh, place);
  }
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

PreparedModel prepare_model(const SliceJobInput& in, const Settings& settings, SliceJobResult& r,
                            const Progress& progress) {
  PreparedModel p;
  p.mesh = load_placed_mesh(in, settings, r);
  const bool cheap = settings.quality.source == "uniform" ||
                     (quality_file_used(settings) && p.mesh.quality.size() == p.mesh.vertices.size() &&
                      !p.mesh.quality.empty());
  if (job_uses_quality(settings) || cheap) {
    ScopedStage t(r.timings, "quality");
    QualitySource q = placed_quality(p.mesh, in, settings);
    p.quality = std::move(q.values);
    p.quality_source = std::move(q.source);
    r.quality_source = p.quality_source;
  }
  if (settings.orient.mode == "auto") {  // paper Sec. 3.3: orient before slicing
    ScopedStage t(r.timings, "orient");
    // Rotates and re-places the vertices in place: p.quality stays aligned with them.
    r.messages.push_back(orient_message(orient_placed_mesh(p.mesh, p.quality, settings, progress)) +
                         ", quality from " + p.quality_source);
    r.placement.size_mm = p.mesh.bbox().size();  // the summary reports the oriented size
  }
  return p;
}

SliceJobResult run_slice_job(const std::filesystem::path& model, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress,
                             const SliceJobOptions& job) {
  return run_slice_job(SliceJobInput{model, {}}, settings, out_gcode, progress, job);
}

SliceJobResult run_slice_job(const SliceJobInput& in, const Settings& settings,
                             const std::filesystem::path& out_gcode, const Progress& progress,
                             const SliceJobOptions& job) {
  validate_settings(settings);
  check_output_folder(out_gcode);  // fail before minutes of work, not after
  SliceJobResult r;
  progress("load", 0);
  PreparedModel prepared = prepare_model(in, settings, r, progress);
  const TriangleMesh& mesh = prepared.mesh;
  // Q per vertex of `mesh`, the mesh that is sliced (same indexing), for the steps below.
  const std::vector<float> quality = std::move(prepared.quality);
  SliceResult sliced;
  {
    ScopedStage t(r.timings, "slice");
    sliced = slice_mesh(mesh, slice_options(settings), progress);
    r.slicing = sliced.report;
    bool any = false;
    for (const auto& l : sliced.layers) any = any || !l.regions.empty();
    if (!any) {
      char h[160];
      std::snprintf(h, sizeof h, "the model is thinner than one layer (height %.4g mm, first layer %.3g mm)",
                    mesh.bbox().size().z, settings.print.first_layer_height);
      throw Error(ErrorKind::BadInput, std::string(h) + ": nothing to print; check model.scale and the file's units "
                                                        "(and model.up for +Y-up files)");
    }
    if (sliced.report.open_chains_closed > 0)
      r.messages.push_back("slicing: closed " + std::to_string(sliced.report.open_chains_closed) +
                           " open contours (holes in the mesh)");
  }
  std::vector<LayerToolpaths> toolpaths;
  {
    ScopedStage t(r.timings, "toolpaths");
    toolpaths = generate_object_toolpaths(sliced.layers, print_options(settings), progress);
  }
  if (settings.support.mode != SupportMode::None) {
    SupportResult support;
    {
      ScopedStage t(r.timings, "support_regions");
      support = generate_support_regions(sliced.layers, support_options(settings), progress);
    }
    ScopedStage t(r.timings, "support_pattern");
    if (settings.support.mode == SupportMode::Zigzag) {
      add_zigzag_support(toolpaths, support, zigzag_options(settings), progress);
    } else {
      CurvyOptions copt = curvy_options(settings);
      copt.debug_layers = job.debug_layers;
      r.curvy = add_curvy_support(toolpaths, support, mesh, quality, copt, progress,
                                  job.debug_layers.empty() ? nullptr : &r.curvy_debug);
      r.has_curvy = true;
    }
  }
  {
    ScopedStage t(r.timings, "gcode");
    progress("gcode", 0);
    const auto dump = settings_values(settings);
    const GcodeOptions gopt = gcode_options(settings);
    write_file_atomically(out_gcode, [&](std::ostream& out) { r.gcode = write_gcode(out, toolpaths, gopt, dump); });
    progress("gcode", 1);
  }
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
    c["dropped_short"] = t.dropped_short;
    c["dropped_length_mm"] = t.dropped_length_mm;
    c["paths"] = t.paths;
    c["connectors_straight"] = t.connectors_straight;
    c["connectors_boundary"] = t.connectors_boundary;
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
