// The Studio's "Inject into G-code": the painted model's supports added to another
// slicer's G-code (sliced there with supports off), as `curvy inject` adds them
// (inject/inject.hpp), so a user keeps the slicer profile they trust.
#include <cstdio>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/inject/inject.hpp"
#include "curvy/settings/schema.hpp"
#include "document.hpp"

namespace curvy::studio {

void Document::start_inject(const std::filesystem::path& theirs, const std::filesystem::path& out) {
  if (!field_) throw Error(ErrorKind::BadInput, "no model is open; open the model their G-code prints first (File > Open)");
  if (theirs.empty() || out.empty()) throw Error(ErrorKind::BadInput, "inject: choose their G-code and the file to write");
  check_output_path(out, "the injected G-code");  // before the work, not after it
  std::error_code ec;
  if (std::filesystem::equivalent(theirs, out, ec))
    throw Error(ErrorKind::BadInput, "inject: the output would overwrite their G-code '" + theirs.string() +
                                         "'; choose another file name");
  // The model as placed here, with the painted Q: inject moves it onto the object their
  // G-code prints (XY centre, bottom on the bed) and says so when the sizes differ.
  auto model = std::make_shared<TriangleMesh>(placed_);
  model->quality = field_->values();
  Settings s = settings_;
  if (s.support.mode == SupportMode::None) s.support.mode = SupportMode::Curvy;
  validate_settings(s);
  run_job(JobKind::Inject, [s, model, theirs, out](const Progress& progress) -> Apply {
    // Their config over the Studio's settings, as `curvy inject` applies it: what their
    // slicer prints with wins (layer heights, widths and speeds, the support's line width
    // and speeds too, retraction, travel, filament); the pattern's own settings (mode,
    // d_max, density, gaps, angles) stay the Studio's. Checked as the CLI checks them.
    auto settings_for = [&](const TheirGcode& g) {
      Settings t = s;
      for (const std::string& o : their_settings(g)) apply_override(t, o);
      validate_settings(t);
      return t;
    };
    InjectInput in;
    in.mesh = model.get();
    in.mesh_name = "the painted model";
    const InjectReport r = inject_gcode_file(theirs, out, false, settings_for, in, progress);
    char line[400];
    std::snprintf(line, sizeof line, "injected into %s (%s G-code): support on %zu of %zu layers, %zu paths, %.2f m of "
                  "filament; wrote %s",
                  theirs.filename().string().c_str(), their_slicer_name(r.slicer), r.support_layers, r.layers,
                  r.support_paths, r.support_filament_mm / 1000, out.string().c_str());
    std::vector<std::string> lines = r.messages;
    lines.push_back(line);
    return [lines = std::move(lines)](Document& d) {
      for (const auto& m : lines) d.log_.push_back(m);
    };
  });
}

}  // namespace curvy::studio
