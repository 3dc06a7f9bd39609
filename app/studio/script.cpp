#include "script.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <csignal>

#include "app.hpp"
#include "measure.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/settings/schema.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy::studio {

namespace {
const char* kActions[] = {"open",   "set",    "paint", "undo",     "redo",         "reset_to_saliency",
                          "save_quality", "save_project", "optimize_orientation", "generate", "export_gcode", "inject_gcode",
                          "screenshot", "layer", "measure_fps", "view", "wait_frames", "input",
                          "stats", "rotate", "lay_flat", "orient_preview", "apply_orient_preview", "layer_view",
                          "restore", "wait_autosave", "crash", "expect_error",
                          "dismiss_error", "quit", "close_window", "unsaved", "ui_state", "cancel",
                          "measure_strokes", "wait_file", "wait_seconds", "wait_idle", "auto_generate", "scale_offer",
                          "brush", "pointer", "file_dialog",
                          // stable poses (script_orient.cpp)
                          "orient_candidates", "pick_candidate", "place_on_face"};

/// Relative paths are taken from the script's folder, so a script can travel with its files.
fs::path path_arg(const json& a, const std::string& name, const fs::path& base) {
  if (!a.is_string() || a.get<std::string>().empty())
    throw Error(ErrorKind::BadInput, name + " takes a file path (a non-empty string)");
  const fs::path p = a.get<std::string>();
  return p.is_relative() ? base / p : p;
}

Vec3d point_arg(const json& p) {
  if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
    throw Error(ErrorKind::BadInput, "each point is [x, y, z]");
  return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}

/// A JSON value in the settings' text form (as after --set key=).
std::string json_setting_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
}  // namespace

ScriptRunner::ScriptRunner(const fs::path& script) : file_(script) {
  std::ifstream in(script);
  if (!in) throw Error(ErrorKind::Io, "cannot read the script " + script.string());
  try {
    actions_ = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::BadInput, script.string() + ": not JSON: " + e.what());
  }
  if (!actions_.is_array()) throw Error(ErrorKind::BadInput, script.string() + ": expected a list of actions");
  for (size_t k = 0; k < actions_.size(); ++k) {
    const json& a = actions_[k];
    if (!a.is_object() || a.size() != 1)
      throw Error(ErrorKind::BadInput, script.string() + ": action " + std::to_string(k + 1) +
                                           " must be an object with one key, e.g. {\"open\": \"/path/model.stl\"}");
    bool known = false;
    for (const char* n : kActions) known = known || a.begin().key() == n;
    if (!known)
      throw Error(ErrorKind::BadInput, script.string() + ": action " + std::to_string(k + 1) + " '" +
                                           a.begin().key() + "' is unknown");
  }
}

ScriptRunner::~ScriptRunner() = default;

std::string ScriptRunner::current() const {
  return "action " + std::to_string(next_) + " (" + actions_[next_ - 1].begin().key() + ")";
}

void ScriptRunner::fail(const std::string& message) {
  std::fprintf(stderr, "curvy-studio: script %s: %s failed: %s\n", file_.string().c_str(), current().c_str(),
               message.c_str());
  finished_ = true;
  code_ = 1;
}

void ScriptRunner::step(App& app) {
  if (finished_) return;
  switch (wait_) {
    case Wait::Job:
      if (app.job_running()) return;
      if (const std::string e = app.take_job_error(); !e.empty()) return fail(e);
      break;
    case Wait::Autosave:
      if (!app.autosave_current()) {
        if (std::chrono::steady_clock::now() - wait_started_ > std::chrono::seconds(30))
          return fail("the autosave did not catch up within 30 s");
        return;
      }
      app.flush_autosave();
      break;
    case Wait::Screenshot:
      if (app.screenshot_pending()) return;
      if (const std::string e = app.take_job_error(); !e.empty()) return fail(e);
      break;
    case Wait::Fps: {
      const auto r = app.take_fps();
      if (!r) return;
      const Document& d = app.document();
      json j = {{"fps", r->fps},
                {"frames", r->frames},
                {"seconds", r->seconds},
                {"frame_ms_max", r->frame_ms_max},
                {"cpu_ms_per_frame", r->cpu_ms_per_frame},
                {"painting", fps_painting_},
                {"layer_view", r->layer_view},
                {"layer_view_draws", r->layer_view_draws},
                {"faces", d.placed_mesh().faces.size()},
                {"vertices", d.placed_mesh().vertices.size()},
                {"renderer", app.renderer()}};
      try {
        write_file_atomically(fps_out_, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
      } catch (const std::exception& e) {
        return fail(e.what());
      }
      std::fprintf(stderr, "curvy-studio: %.1f fps over %.1f s%s (%.1f ms CPU per frame)\n", r->fps, r->seconds,
                   fps_painting_ ? " while painting" : "", r->cpu_ms_per_frame);
      break;
    }
    case Wait::Frames:
      if (--frames_left_ > 0) return;
      break;
    case Wait::ExpectError: {
      if (app.job_running()) return;
      const std::string e = app.take_job_error();
      if (e.empty()) return fail("expected an error dialog, but the action succeeded");
      app.show_error_dialog(e);  // what the window shows a user
      if (e.find(expect_text_) == std::string::npos)
        return fail("the error dialog says \"" + e + "\", not \"" + expect_text_ + "\"");
      break;
    }
    case Wait::LayerView:
      if (app.layer_view_pending() || app.job_running()) return;
      if (const std::string e = app.take_job_error(); !e.empty()) return fail(e);
      break;
    case Wait::Strokes:
      try {
        if (!strokes_->step(app)) return;
      } catch (const std::exception& e) {
        return fail(e.what());
      }
      strokes_.reset();
      break;
    case Wait::File:
      if (!fs::exists(wait_file_)) {
        if (std::chrono::steady_clock::now() - wait_started_ > std::chrono::seconds(60))
          return fail("waited 60 s for " + wait_file_.string());
        return;
      }
      break;
    case Wait::Seconds:
      if (app.now() < wait_until_) return;
      break;
    case Wait::None: break;
  }
  wait_ = Wait::None;
  if (after_job_) {
    const auto then = std::move(after_job_);
    after_job_ = nullptr;
    try {
      then();
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  if (next_ >= actions_.size()) {
    finished_ = true;
    return;
  }
  const json& a = actions_[next_++];
  try {
    start(app, a.begin().key(), a.begin().value());
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void ScriptRunner::start(App& app, const std::string& name, const json& arg) {
  const fs::path base = fs::absolute(file_).parent_path();
  if (start_orient_action(app, name, arg, base)) return;
  if (start_window_action(app, name, arg, base)) return;
  if (name == "open") {
    // As File > Open: with unsaved work the question comes first (answered by "unsaved").
    app.request_open(path_arg(arg, name, base));
    wait_ = app.unsaved_dialog_open() ? Wait::None : Wait::Job;
  } else if (name == "set") {
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "set takes {\"section.key\": value, ...}");
    for (const auto& [key, value] : arg.items()) app.set_setting(key, json_setting_text(value));
  } else if (name == "paint") {
    if (!arg.is_object() || !arg.contains("points") || !arg["points"].is_array())
      throw Error(ErrorKind::BadInput, "paint takes {\"points\": [[x, y, z], ...], \"radius\": R, \"value\": V}");
    std::vector<Vec3d> pts;
    for (const json& p : arg["points"]) pts.push_back(point_arg(p));
    const std::string mode = arg.value("mode", std::string("paint"));
    const BrushMode m = mode == "erase" ? BrushMode::Erase : mode == "smooth" ? BrushMode::Smooth : BrushMode::Paint;
    if (mode != "paint" && mode != "erase" && mode != "smooth")
      throw Error(ErrorKind::BadInput, "paint: mode is paint, erase or smooth");
    // Brush options for this stroke only: shape, overhangs_only, visible_only, refine, falloff, view_dir (build coordinates).
    BrushOptions& b = app.brush_options();
    const BrushOptions saved = b;
    const std::string shape = arg.value("shape", std::string("sphere"));
    if (shape != "sphere" && shape != "circle") throw Error(ErrorKind::BadInput, "paint: shape is sphere or circle");
    b.shape = shape == "circle" ? BrushShape::Circle : BrushShape::Sphere;
    b.overhangs_only = arg.value("overhangs_only", saved.overhangs_only);
    b.visible_only = arg.value("visible_only", saved.visible_only);
    b.refine = arg.value("refine", saved.refine);
    const std::string falloff = arg.value("falloff", std::string("smooth"));
    if (falloff != "smooth" && falloff != "linear" && falloff != "constant")
      throw Error(ErrorKind::BadInput, "paint: falloff is smooth, linear or constant");
    b.falloff = falloff == "constant" ? BrushFalloff::Constant
                : falloff == "linear" ? BrushFalloff::Linear : BrushFalloff::Smooth;
    if (arg.contains("view_dir")) b.view_dir = normalized(point_arg(arg["view_dir"]));
    app.keep_view_dir(arg.contains("view_dir"));
    try {
      app.paint(pts, arg.value("radius", 3.0), arg.value("value", 1.0f), arg.value("strength", 1.0), m);
    } catch (...) {
      b = saved;
      app.keep_view_dir(false);
      throw;
    }
    b = saved;
    app.keep_view_dir(false);
  } else if (name == "undo") {
    app.undo();
  } else if (name == "redo") {
    app.redo();
  } else if (name == "reset_to_saliency") {
    app.reset_to_saliency();
  } else if (name == "save_quality") {
    app.save_quality(path_arg(arg, name, base));
  } else if (name == "save_project") {
    app.save_project(path_arg(arg, name, base));
  } else if (name == "optimize_orientation") {
    app.optimize_orientation();
    wait_ = Wait::Job;
  } else if (name == "generate") {
    app.generate();
    // {"wait": false}: goes on at once (to cancel it, or paint meanwhile).
    wait_ = arg.is_object() && !arg.value("wait", true) ? Wait::None : Wait::Job;
  } else if (name == "export_gcode") {
    app.export_gcode(path_arg(arg, name, base));
  } else if (name == "inject_gcode") {
    // {"gcode": THEIRS, "out": OUT}: File > Inject into another slicer's G-code.
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "inject_gcode takes {\"gcode\": their G-code, \"out\": the file to write}");
    app.inject_gcode(path_arg(arg.value("gcode", json()), "inject_gcode's gcode", base),
                     path_arg(arg.value("out", json()), "inject_gcode's out", base));
    wait_ = Wait::Job;
  } else if (name == "screenshot") {
    app.request_screenshot(path_arg(arg, name, base));
    wait_ = Wait::Screenshot;
  } else if (name == "layer") {
    if (!arg.is_number_integer()) throw Error(ErrorKind::BadInput, "layer takes a layer index");
    app.set_layer(arg.get<int>());
    if (app.layer_view_open()) wait_ = Wait::LayerView;
  } else if (name == "measure_fps") {
    if (!arg.is_object() || !arg.contains("out"))
      throw Error(ErrorKind::BadInput, "measure_fps takes {\"seconds\": S, \"out\": PATH.json}");
    fps_out_ = path_arg(arg["out"], "measure_fps.out", base);
    fps_painting_ = arg.value("painting", false);
    app.start_fps(arg.value("seconds", 3.0), fps_painting_);
    wait_ = Wait::Fps;
  } else if (name == "view") {
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "view takes {\"mode\": ..., \"yaw_deg\": ..., ...}");
    if (arg.contains("mode")) {
      const std::string m = arg["mode"].get<std::string>();
      if (m == "quality") app.set_view(ViewMode::Quality);
      else if (m == "saliency") app.set_view(ViewMode::Saliency);
      else if (m == "needs_support") app.set_view(ViewMode::NeedsSupport);
      else if (m == "plain") app.set_view(ViewMode::Plain);
      else throw Error(ErrorKind::BadInput, "view: mode is quality, saliency, needs_support or plain");
    }
    if (arg.contains("scale")) {
      const std::string s = arg["scale"].get<std::string>();
      const SaliencyScale sc = s == "linear" ? SaliencyScale::Linear : s == "gamma" ? SaliencyScale::Gamma
                                                                                    : SaliencyScale::Percentile;
      app.set_saliency_scale(sc, arg.value("gamma", 0.5f));
    }
    if (arg.value("fit", false)) app.fit_view();
    if (arg.contains("help")) app.show_help(arg["help"].get<bool>());
    if (arg.contains("panel")) {
      std::vector<std::string> names;
      for (const json& n : arg["panel"]) names.push_back(n.get<std::string>());
      app.open_panels(std::move(names));
    }
    Camera& c = app.camera();
    if (arg.contains("yaw_deg")) c.yaw = deg_to_rad(arg["yaw_deg"].get<double>());
    if (arg.contains("pitch_deg")) c.pitch = deg_to_rad(arg["pitch_deg"].get<double>());
    if (arg.contains("zoom")) c.zoom(arg["zoom"].get<double>());
    if (arg.contains("cut")) app.set_cut(arg["cut"].get<double>());
    if (arg.contains("panel_scroll")) app.scroll_panel(arg["panel_scroll"].get<double>());
  } else if (name == "stats") {
    if (!arg.is_object() || !arg.contains("out")) throw Error(ErrorKind::BadInput, "stats takes {\"out\": PATH.json}");
    app.write_stats(path_arg(arg["out"], "stats.out", base));
  } else if (name == "rotate") {
    // [x, y, z] or {"x": .., "y": .., "z": ..}: model.rotate_deg, degrees about X, then Y, then Z.
    std::array<double, 3> deg{0, 0, 0};
    if (arg.is_array() && arg.size() == 3 && arg[0].is_number() && arg[1].is_number() && arg[2].is_number()) {
      for (size_t k = 0; k < 3; ++k) deg[k] = arg[k].get<double>();
    } else if (arg.is_object()) {
      deg = {arg.value("x", 0.0), arg.value("y", 0.0), arg.value("z", 0.0)};
    } else {
      throw Error(ErrorKind::BadInput, "rotate takes [x, y, z] or {\"x\": deg, \"y\": deg, \"z\": deg}");
    }
    app.rotate(deg);
  } else if (name == "lay_flat") {
    if (!arg.is_object() || !arg.contains("point"))
      throw Error(ErrorKind::BadInput, "lay_flat takes {\"point\": [x, y, z]} (a point on the face)");
    app.lay_flat_at(point_arg(arg["point"]));
  } else if (name == "orient_preview") {
    if (!arg.is_object() || !arg.contains("omega") || !arg["omega"].is_number())
      throw Error(ErrorKind::BadInput, "orient_preview takes {\"omega\": W}");
    app.preview_omega(arg["omega"].get<double>());
    wait_ = Wait::Job;
  } else if (name == "apply_orient_preview") {
    app.apply_orient_preview();
  } else if (name == "layer_view") {
    // {"open": true, "S": true, ..., "connectors": true}: the 2D layer view and its overlays.
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "layer_view takes {\"open\": true, \"D\": true, ...}");
    LayerOverlays o;
    o.S = arg.value("S", o.S);
    o.T = arg.value("T", o.T);
    o.C = arg.value("C", o.C);
    o.E = arg.value("E", o.E);
    o.O = arg.value("O", o.O);
    o.D = arg.value("D", o.D);
    o.B = arg.value("B", o.B);
    o.lines = arg.value("lines", o.lines);
    o.connectors = arg.value("connectors", o.connectors);
    o.paths = arg.value("paths", o.paths);
    app.show_layer_view(arg.value("open", true), o);
    wait_ = Wait::LayerView;
  } else if (name == "input") {
    app.allow_input(arg.is_boolean() ? arg.get<bool>() : true);
  } else if (name == "restore") {
    // The crash-recovery offer: true restores the autosave, false discards it.
    app.answer_restore(arg.is_boolean() ? arg.get<bool>() : true);
    wait_ = Wait::Job;
  } else if (name == "wait_autosave") {
    if (!app.autosave_on())
      throw Error(ErrorKind::BadInput, "wait_autosave: autosave is off in scripted runs unless CURVY_STUDIO_STATE_DIR is set");
    wait_started_ = std::chrono::steady_clock::now();
    wait_ = Wait::Autosave;
  } else if (name == "crash") {
    // Dies as a crash does (SIGABRT, no clean-up): for tests of the crash recovery.
    std::fprintf(stderr, "curvy-studio: script %s: crashing on purpose\n", file_.string().c_str());
    std::fflush(stderr);
    if (arg == "kill") std::raise(SIGKILL);  // as `kill -9`: not even a signal handler runs
    std::abort();
  } else if (name == "expect_error") {
    // {"action": {NAME: ARG}, "contains": TEXT}: the action fails the way the window reports it
    // (an error dialog saying TEXT), and the script goes on: the window survives a bad file or setting.
    if (!arg.is_object() || !arg.contains("action") || !arg["action"].is_object() || arg["action"].size() != 1)
      throw Error(ErrorKind::BadInput, "expect_error takes {\"action\": {\"open\": PATH}, \"contains\": TEXT}");
    const std::string inner = arg["action"].begin().key();
    bool known = false;
    for (const char* n : kActions) known = known || (inner == n && inner != "expect_error" && inner != "crash");
    if (!known) throw Error(ErrorKind::BadInput, "expect_error: '" + inner + "' is not an action it can check");
    expect_text_ = arg.value("contains", std::string());
    std::string error;
    try {
      start(app, inner, arg["action"].begin().value());
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (!error.empty()) {
      wait_ = Wait::None;
      app.show_error_dialog(error);
      if (error.find(expect_text_) == std::string::npos)
        throw Error(ErrorKind::BadInput, "the error dialog says \"" + error + "\", not \"" + expect_text_ + "\"");
    } else if (wait_ == Wait::Job) {
      wait_ = Wait::ExpectError;  // the job's error, once it ends
    } else {
      throw Error(ErrorKind::BadInput, "expected an error dialog, but '" + inner + "' succeeded");
    }
  } else if (name == "dismiss_error") {
    if (!app.error_dialog_open()) throw Error(ErrorKind::BadInput, "dismiss_error: no error dialog is open");
    app.dismiss_error_dialog();
    frames_left_ = 2;
    wait_ = Wait::Frames;
  } else if (name == "wait_frames") {
    frames_left_ = arg.is_number_integer() ? arg.get<int>() : 1;
    wait_ = Wait::Frames;
  }
}

}  // namespace curvy::studio

namespace curvy::studio {

bool ScriptRunner::start_window_action(App& app, const std::string& name, const json& arg, const fs::path& base) {
  if (name == "quit") {
    app.request_quit();  // as Ctrl+Q: with unsaved work the question comes first
  } else if (name == "close_window") {
    app.request_quit();  // what the window's close button calls (close_callback)
  } else if (name == "unsaved") {
    // {"answer": "save" | "discard" | "cancel", "path": PROJECT.json}: the unsaved-changes question.
    if (!app.unsaved_dialog_open()) throw Error(ErrorKind::BadInput, "unsaved: no unsaved-changes question is open");
    const std::string a = arg.is_object() ? arg.value("answer", std::string()) : std::string();
    if (a != "save" && a != "discard" && a != "cancel")
      throw Error(ErrorKind::BadInput, "unsaved takes {\"answer\": \"save\" | \"discard\" | \"cancel\"}");
    const fs::path p = arg.contains("path") ? path_arg(arg["path"], "unsaved.path", base) : fs::path();
    app.answer_unsaved(a == "save" ? UnsavedAnswer::Save : a == "discard" ? UnsavedAnswer::Discard
                                                                          : UnsavedAnswer::Cancel, p);
    wait_ = Wait::Job;
  } else if (name == "ui_state") {
    // What the window shows besides the 3D view: title, notice, dialogs, advice.
    if (!arg.is_object() || !arg.contains("out")) throw Error(ErrorKind::BadInput, "ui_state takes {\"out\": PATH.json}");
    const Document& d = app.document();
    const auto [w, h] = app.window_size();
    json offers = json::array();
    for (const auto& [label, scale] : d.advice().scale_offers) offers.push_back({{"label", label}, {"scale", scale}});
    json recent = json::array();
    for (const fs::path& r : app.recent_files()) recent.push_back(r.string());
    const json j = {{"title", app.title()},
                    {"modified", d.modified()},
                    {"notice", app.notice()},
                    {"unsaved_dialog", app.unsaved_dialog_open()},
                    {"error_dialog", app.error_dialog_open()},
                    {"restore_offered", app.restore_offered()},
                    {"fit_warning", d.advice().fit_warning},
                    {"scale_hint", d.advice().scale_hint},
                    {"scale_offers", offers},
                    {"offer_y_up", d.advice().offer_y_up},
                    {"window", {w, h}},
                    {"cut", app.cut()},
                    {"stroke_open", d.stroke_open()},
                    {"model", d.model_path().string()},
                    {"scale", d.settings().model.scale},
                    {"up", setting_text(d.settings(), "model.up")},
                    {"rotate_deg", d.settings().model.rotate_deg},
                    {"file_dialog", {{"visible", app.file_dialog().visible()},
                                     {"native", app.file_dialog().native()},
                                     {"title", app.file_dialog().title()},
                                     {"folder", app.file_dialog().folder().string()},
                                     {"path", app.file_dialog().path_text()}}},
                    {"recent", recent},
                    {"supports_status", app.supports_status()},
                    {"job_running", app.job_running()},
                    {"quality_version", d.quality_version()},
                    {"drawn_quality", app.drawn_quality()},
                    {"panel", {{"width", app.panel_metrics().width},
                               {"overflow_x", app.panel_metrics().overflow_x},
                               {"scroll_max_y", app.panel_metrics().scroll_max_y},
                               {"scroll_y", app.panel_metrics().scroll_y}}}};
    write_file_atomically(path_arg(arg["out"], "ui_state.out", base), [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  } else if (name == "wait_idle") {
    wait_ = Wait::Job;  // until a job the user started (an Open from a dialog) has ended
  } else if (name == "file_dialog") {
    // {"for": "open" | "save_quality" | "save_project" | "export_gcode"}: the file dialog
    // as the File menu opens it (then driven with the keyboard and mouse, e.g. xdotool).
    const std::string f = arg.is_object() ? arg.value("for", std::string()) : std::string();
    if (f == "open") app.ask_file(kOpen);
    else if (f == "save_quality") app.ask_file(kSaveQuality);
    else if (f == "save_project") app.ask_file(kSaveProject);
    else if (f == "export_gcode") app.ask_file(kExportGcode);
    else if (f == "inject") app.ask_file(kInjectTheirs);
    else throw Error(ErrorKind::BadInput, "file_dialog takes {\"for\": \"open\" | \"save_quality\" | \"save_project\" | \"export_gcode\" | \"inject\"}");
  } else if (name == "cancel") {
    app.cancel_job();  // the Working window's Cancel button
    wait_ = Wait::Job;
  } else if (name == "measure_strokes") {
    if (!arg.is_object() || !arg.contains("out"))
      throw Error(ErrorKind::BadInput, "measure_strokes takes {\"n\": 20, \"out\": PATH.json}");
    strokes_ = std::make_unique<StrokeMeasure>(app, arg.value("n", 20), path_arg(arg["out"], "measure_strokes.out", base),
                                               arg.value("timeout_s", 30.0));
    wait_ = Wait::Strokes;
  } else if (name == "wait_file") {
    wait_file_ = path_arg(arg, name, base);  // another process (a test driving xdotool) says go
    wait_started_ = std::chrono::steady_clock::now();
    wait_ = Wait::File;
  } else if (name == "wait_seconds") {
    wait_until_ = app.now() + (arg.is_number() ? arg.get<double>() : 1.0);
    wait_ = Wait::Seconds;
  } else if (name == "pointer") {
    // {"x": PX, "y": PX, "down": true}: the synthetic mouse (window pixels), as the real one
    // moves and presses; {"release": true} gives the mouse back.
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "pointer takes {\"x\": PX, \"y\": PX, \"down\": true}");
    if (arg.value("release", false)) app.set_pointer(std::nullopt);
    else app.set_pointer(App::Pointer{arg.value("x", 0.0), arg.value("y", 0.0), arg.value("down", false)});
  } else if (name == "brush") {
    // {"tool": "paint", "radius": MM, "value": Q, "strength": S}: the tools panel's brush
    // (tool: orbit, paint, erase, smooth, fill, planar), for the pointer to use.
    if (!arg.is_object())
      throw Error(ErrorKind::BadInput, "brush takes {\"tool\": \"paint\", \"radius\": MM, \"value\": Q, \"strength\": S}");
    const std::string tool = arg.value("tool", std::string("paint"));
    const char* names[] = {"orbit", "paint", "erase", "smooth", "fill", "planar"};
    const auto it = std::find(std::begin(names), std::end(names), tool);
    if (it == std::end(names))
      throw Error(ErrorKind::BadInput, "brush: tool is orbit, paint, erase, smooth, fill or planar, not '" + tool + "'");
    app.set_brush(Tool(it - std::begin(names)), arg.value("radius", 3.0f), arg.value("value", 1.0f),
                  arg.value("strength", 0.6f));
  } else if (name == "auto_generate") {
    app.set_auto_generate(arg.is_boolean() ? arg.get<bool>() : true);
  } else if (name == "scale_offer") {
    // An index into the size hint's offers, or "y_up": the buttons under the model's name.
    if (arg == "y_up") return app.accept_y_up(), true;
    const auto& offers = app.document().advice().scale_offers;
    if (!arg.is_number_integer() || arg.get<int>() < 0 || size_t(arg.get<int>()) >= offers.size())
      throw Error(ErrorKind::BadInput, "scale_offer: no such offer (" + std::to_string(offers.size()) + " shown)");
    app.accept_scale_offer(offers[size_t(arg.get<int>())].second);
  } else {
    return false;
  }
  return true;
}

}  // namespace curvy::studio
