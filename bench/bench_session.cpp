// Regenerating after a paint stroke (issue 8): the bunny (x40, up y, 0.2 mm
// layers, curvy supports, Q from saliency) through a pipeline session once,
// then strokes that raise Q to 1 within a 5 mm sphere around a vertex on an
// overhang; each stroke is timed for the support pattern (what the Studio
// shows) and for the G-code after it. Wall seconds, median of the strokes.
// The Studio's view after a stroke: before, it waited for the G-code and read it
// back (pattern + G-code + parse); now it builds the paths from the pattern's
// snapshot (pattern + conversion) and writes the G-code afterwards. Both are timed.
//   build/bin/bench_session [STROKES] [MODEL:SCALE:UP] [stripes|streamlines]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/gcode/reader.hpp"
#include "curvy/settings/schema.hpp"
#include "curvy/pipeline/session.hpp"
#include "curvy/pipeline/slice_job.hpp"

#ifndef CURVY_SHARED_MODELS_DIR
#define CURVY_SHARED_MODELS_DIR "../shared/models"
#endif

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Process CPU seconds (all threads).
double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace curvy;
  const int strokes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  std::stringstream spec(argc > 2 ? argv[2] : "bunny.obj:40:y");
  std::string file, scale = "40", up = "y";
  std::getline(spec, file, ':');
  std::getline(spec, scale, ':');
  std::getline(spec, up, ':');
  Settings s;
  s.model.scale = std::stod(scale);
  apply_setting(s, "model.up", up);
  s.print.layer_height = 0.2;
  s.support.mode = SupportMode::Curvy;
  if (argc > 3) apply_setting(s, "support.placement", argv[3]);  // stripes (default) or streamlines
  try {
    SliceJobResult job;
    Session session(load_model(SliceJobInput{fs::path(CURVY_SHARED_MODELS_DIR) / file, {}}, s, job), s);
    auto t0 = std::chrono::steady_clock::now();
    const double c_start = cpu_now();
    session.ensure(Step::GCode);
    const double full = seconds_since(t0), full_cpu = cpu_now() - c_start;
    const auto sliced = session.sliced();
    const TriangleMesh& mesh = *sliced->mesh;
    const auto first = session.support_paths();
    double pattern_full = 0;
    for (const auto& [name, secs] : first->timings.stages) pattern_full += secs;
    std::printf("%s x%s up %s: %zu faces, %zu layers, %zu support layers; full session %.2f s wall, %.2f s CPU "
                "(pattern %.2f s, G-code %.2f s wall), Q from %s\n",
                file.c_str(), scale.c_str(), up.c_str(), mesh.faces.size(), sliced->slices.layers.size(),
                first->curvy.layers.size(), full, full_cpu, pattern_full, session.gcode()->timings.total(),
                session.quality()->source.c_str());
    // Vertices on overhangs (faces that need support), spread over the height.
    std::vector<size_t> cands;
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const Vec3d n = mesh.face_normal(f);
      if (n.z < -0.7 * norm(n) && mesh.vertices[mesh.faces[f][0]].z > 3) cands.push_back(mesh.faces[f][0]);
    }
    std::sort(cands.begin(), cands.end(), [&](size_t a, size_t b) { return mesh.vertices[a].z < mesh.vertices[b].z; });
    if (cands.empty()) {
      std::fprintf(stderr, "%s: no overhang to paint\n", file.c_str());
      return 1;
    }
    std::vector<float> q = session.quality()->values;
    std::vector<double> t_pattern, t_gcode, c_pattern, c_gcode, t_convert, t_parse, t_old, t_new;
    std::printf("| stroke | centre z (mm) | vertices painted | layers recomputed | pattern wall / CPU (s) | "
                "G-code after it wall / CPU (s) | view paths from snapshot / from G-code read back (s) | "
                "view shown after, new / old (s) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < strokes; ++k) {
      const size_t c = cands[(size_t(k) * 2 + 1) * cands.size() / (2 * size_t(strokes))];
      size_t painted = 0;
      for (size_t v = 0; v < mesh.vertices.size(); ++v)
        if (norm(mesh.vertices[v] - mesh.vertices[c]) <= 5.0) q[v] = 1.0f, ++painted;
      t0 = std::chrono::steady_clock::now();
      double c0 = cpu_now();
      session.set_quality(q);
      session.ensure(Step::SupportPattern);
      t_pattern.push_back(seconds_since(t0));
      c_pattern.push_back(cpu_now() - c0);
      // The Studio's view: the support's paths per layer from the pattern's snapshot
      // (the object's are converted once per object toolpaths and kept).
      t0 = std::chrono::steady_clock::now();
      {
        const auto pattern = session.support_paths();
        std::vector<LayerPaths> view(pattern->groups.size());
        for (size_t i = 0; i < view.size(); ++i)
          if (pattern->groups[i]) append_layer_paths(view[i], *pattern->groups[i]);
      }
      t_convert.push_back(seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      c0 = cpu_now();
      session.ensure(Step::GCode);
      t_gcode.push_back(seconds_since(t0));
      c_gcode.push_back(cpu_now() - c0);
      t0 = std::chrono::steady_clock::now();
      const std::vector<LayerPaths> parsed = extract_layer_paths(parse_gcode_text(session.gcode()->text));
      t_parse.push_back(seconds_since(t0));
      t_new.push_back(t_pattern.back() + t_convert.back());
      t_old.push_back(t_pattern.back() + t_gcode.back() + t_parse.back());
      std::printf("| %d | %.1f | %zu | %zu of %zu | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |\n", k + 1,
                  mesh.vertices[c].z, painted, session.support_paths()->layers_placed, first->curvy.layers.size(),
                  t_pattern.back(), c_pattern.back(), t_gcode.back(), c_gcode.back(), t_convert.back(),
                  t_parse.back(), t_new.back(), t_old.back());
    }
    std::printf("median over %d strokes, wall / CPU seconds: support pattern %.3f / %.3f, G-code after it "
                "%.3f / %.3f\n",
                strokes, median(t_pattern), median(c_pattern), median(t_gcode), median(c_gcode));
    std::printf("median view shown after a stroke (wall s): %.3f from the snapshot (paths %.3f), %.3f through the "
                "G-code (read back %.3f)\n",
                median(t_new), median(t_convert), median(t_old), median(t_parse));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
    return 1;
  }
  return 0;
}
