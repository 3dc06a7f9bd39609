#include "app.hpp"

#include <epoxy/gl.h>
// GLFW after the GL loader's header.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/core/png_file.hpp"
#include "script.hpp"

namespace fs = std::filesystem;

namespace curvy::studio {

void drop_callback(GLFWwindow* w, int count, const char** paths) {
  auto* app = static_cast<App*>(glfwGetWindowUserPointer(w));
  app->mark_event();
  for (int i = 0; i < count; ++i) app->dropped_.emplace_back(paths[i]);
}

void close_callback(GLFWwindow* w) {
  // The window stays until the unsaved-changes question is answered (request_quit).
  glfwSetWindowShouldClose(w, GLFW_FALSE);
  static_cast<App*>(glfwGetWindowUserPointer(w))->request_quit();
}

namespace {
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void glfw_error(int code, const char* what) { std::fprintf(stderr, "curvy-studio: GLFW error %d: %s\n", code, what); }
}  // namespace

App::App() = default;
App::~App() = default;

void App::guarded(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    show_error(e.what());
  }
}

void App::show_error(const std::string& message) {
  std::fprintf(stderr, "curvy-studio: %s\n", message.c_str());
  error_ = message;
  error_popup_ = true;
}

int App::run(const StudioOptions& opt) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "curvy-studio: cannot open a window (no display?); set DISPLAY or run under xvfb-run\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(opt.width, opt.height, "Curvy Studio", nullptr, nullptr);
  if (!window_) {
    std::fprintf(stderr, "curvy-studio: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwSetWindowSizeLimits(window_, kMinWidth, kMinHeight, GLFW_DONT_CARE, GLFW_DONT_CARE);
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, drop_callback);
  glfwSetWindowCloseCallback(window_, close_callback);
  install_event_callbacks(window_);  // before ImGui's backend, which chains to them
  doc_.set_wake([this] {  // thread-safe: the worker ends the frame wait
    woken_ = true;
    glfwPostEmptyEvent();
  });
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; write no imgui.ini
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = reinterpret_cast<const char*>(glGetString(GL_RENDERER));

  int code = 0;
  try {
    viewer_.init();
    viewer_.set_bed(doc_.settings().printer.bed_x, doc_.settings().printer.bed_y, doc_.settings().printer.max_z);
    cam_.fit(BBox3d{{0, 0, 0}, {doc_.settings().printer.bed_x, doc_.settings().printer.bed_y, 40}});
    for (const auto& o : opt.overrides) {
      const auto eq = o.find('=');
      if (eq == std::string::npos)
        throw Error(ErrorKind::BadSettings, "--set " + o + ": expected section.key=value");
      set_setting(o.substr(0, eq), o.substr(eq + 1));
    }
    if (!opt.script.empty()) script_ = std::make_unique<ScriptRunner>(opt.script);
    // The desktop's file dialog, except in scripted runs (no user to answer it, and a
    // test must never wait on one) unless CURVY_STUDIO_FILE_DIALOG=native asks for it;
    // CURVY_STUDIO_FILE_DIALOG=builtin keeps the built-in one everywhere.
    const char* fd = std::getenv("CURVY_STUDIO_FILE_DIALOG");
    const std::string fd_mode = fd ? fd : "";
    dialog_.set_native(fd_mode == "native" || (fd_mode != "builtin" && !script_));
    if (!opt.model.empty()) open(opt.model);
  } catch (const std::exception& e) {
    if (!opt.script.empty()) {
      std::fprintf(stderr, "curvy-studio: %s\n", e.what());
      code = 2;
      quit_ = true;
    } else {
      show_error(e.what());
    }
  }
  // Autosave into the state folder; a file left there by a crash is offered back.
  {
    fs::path dir;
    if (const char* e = std::getenv("CURVY_STUDIO_STATE_DIR")) dir = e;
    else if (!script_ && std::getenv("XDG_STATE_HOME")) dir = fs::path(std::getenv("XDG_STATE_HOME")) / "curvy-studio";
    else if (!script_ && std::getenv("HOME")) dir = fs::path(std::getenv("HOME")) / ".local/state/curvy-studio";
    if (!dir.empty()) {
      std::error_code ec;
      fs::create_directories(dir, ec);
      autosave_ = dir / "autosave.json";
      recent_file_ = dir / "recent.txt";
      load_recent();
      save_recent();
      // Offered also when a model was given: until the answer, nothing overwrites it.
      offer_restore_ = fs::exists(autosave_, ec);
      autosaver_ = std::make_unique<AutosaveWriter>(autosave_);
    }
  }
  last_frame_time_ = glfwGetTime();
  while (!quit_ && !glfwWindowShouldClose(window_)) {
    const double start = glfwGetTime();
    frame();
    event_ = false;  // what came before this frame's poll, it answered
    // Without vsync (Xvfb, some drivers) the loop would spin at thousands of frames a
    // second and take the cores the worker generates on: full rate while the user drags
    // or a measurement runs, less while nothing moves, and least while a job runs: a
    // frame drawn by software OpenGL takes the worker's cores, and the progress bar needs
    // few. Input, and the worker's results (Document's wake), end the wait at once.
    const bool live = drag_ != Drag::None || fps_until_ >= 0 || pointer_.has_value() || !screenshot_path_.empty();
    const double fps = live ? kMaxFps : doc_.busy() ? kBusyFps : kIdleFps;
    const double deadline = start + 1.0 / fps;
    for (double left = deadline - glfwGetTime(); left > 0 && !event_ && !woken_; left = deadline - glfwGetTime())
      glfwWaitEventsTimeout(left);
    if (script_ && script_->finished()) {
      code = script_->exit_code();
      quit_ = true;
    }
  }
  doc_.stop();  // no worker may wake a window that is gone
  if (autosaver_ && !offer_restore_) autosaver_->remove();  // a clean exit leaves nothing to restore
  autosaver_.reset();
  release_layer_image();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  viewer_.release();  // GL objects go while the context lives
  glfwDestroyWindow(window_);
  glfwTerminate();
  return code;
}

void App::frame() {
  woken_ = false;  // a result posted from here on wakes the next wait; poll_document takes the ones before
  glfwPollEvents();
  const double t = glfwGetTime();
  const double dt = t - last_frame_time_;
  last_frame_time_ = t;
  // The menu bar's rate: frames drawn in the last second (a first short frame gave a
  // running average seeded at thousands).
  frame_times_.push_back(t);
  while (t - frame_times_.front() > 1.0) frame_times_.pop_front();
  smoothed_fps_ = double(frame_times_.size()) / std::max(1.0 / kMaxFps, std::min(1.0, t - frame_times_.front() + dt));
  {
    int ww = 0, wh = 0;
    glfwGetWindowSize(window_, &ww, &wh);
    panel_w_ = std::min(kPanelMaxWidth, std::max(kPanelMinWidth, kPanelShare * ww));
  }

  if (!dropped_.empty()) {
    const std::string p = dropped_.front();
    dropped_.clear();
    guarded([&] { request_open(p); });
  }
  poll_document();
  guarded([&] { sync_viewer(); });
  // The ω preview once the slider has rested 0.3 s; the layer view's fields once the layer slider has.
  if (omega_changed_ >= 0 && t - omega_changed_ > 0.3 && doc_.has_model() && doc_.can_start()) {
    omega_changed_ = -1;
    guarded([&] { preview_omega(omega_ui_); });
  }
  if (layer_view_ && t - layer_changed_ > 0.25) guarded([&] { request_layer_view(); });

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  guarded([&] {
    draw_menu();
    draw_tools_panel();
    draw_legend();
    draw_layer_view();
    draw_job_window();
    handle_shortcuts();
    handle_input();
  });
  auto_regenerate(t);
  update_title();  // what a script reads this frame
  if (script_) script_->step(*this);
  fps_frame(dt);
  autosave(t);
  draw_dialogs();
  ImGui::Render();

  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  DrawOptions d;
  int win_w = 0, win_h = 0;
  glfwGetWindowSize(window_, &win_w, &win_h);
  d.viewport_x = int(std::lround(panel_w_ * (win_w > 0 ? double(w) / win_w : 1.0)));
  d.show_model = show_model_;
  d.show_paths = show_paths_;
  d.max_layer = layer_;
  const SupportPreview* p = doc_.preview();
  if (p && clip_to_layer_ && layer_ >= 0 && layer_ + 1 < int(p->layers.size())) d.clip_z = p->layers[size_t(layer_)].z_mm;
  if (cut_ > 0) {
    d.plane_on = true;
    clip_plane(d.plane_n, d.plane_d);
  }
  d.brush_visible = cursor_hit_ && (tool_ == Tool::Paint || tool_ == Tool::Erase || tool_ == Tool::Smooth);
  d.brush_center = cursor_;
  d.brush_radius = radius_mm_;
  d.brush_circle = doc_.brush_options().shape == BrushShape::Circle;
  d.brush_axis = cursor_ray_;
  // The ring tells the tools apart: the colour the paint brush moves Q towards,
  // light blue for erase (back to saliency), white for smooth.
  if (tool_ == Tool::Paint) {
    const Rgb c = ramp(value_);
    d.brush_color = {0.35f + 0.65f * float(c[0]) / 255, 0.35f + 0.65f * float(c[1]) / 255, 0.35f + 0.65f * float(c[2]) / 255};
  } else if (tool_ == Tool::Erase) {
    d.brush_color = {0.55f, 0.8f, 1.0f};
  }
  SceneKey key{cam_.target.x, cam_.target.y, cam_.target.z, cam_.yaw, cam_.pitch, cam_.distance,
                     d.brush_center.x, d.brush_center.y, d.brush_center.z, d.brush_visible ? d.brush_radius : 0.0,
                     d.clip_z, w, h, d.max_layer, d.viewport_x, colors_serial_, shown_geometry_, paths_serial_,
                     d.show_model, d.show_paths, d.brush_visible};
  key.cut = cut_;
  key.circle = d.brush_circle;
  key.brush_tool = int(tool_) * 1000 + int(std::lround(value_ * 100));
  d.show_ghost = ghost_on_ && orientation_open_ && shown_ghost_ != nullptr;
  key.ghost = d.show_ghost ? shown_ghost_ : nullptr;
  if (!(key == rendered_)) {
    viewer_.render(cam_, w, h, scene_radius_, d);
    rendered_ = key;
  }
  viewer_.present(w, h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (!screenshot_path_.empty() && --screenshot_wait_ <= 0) capture_screenshot();
  glfwSwapBuffers(window_);
  const uint64_t drawn = shown_preview_ ? shown_preview_->quality_version : 0;
  if (drawn != drawn_quality_) drawn_at_ = glfwGetTime();
  drawn_quality_ = drawn;
  update_title();
}

void App::auto_regenerate(double t) {
  // Regeneration after a change, when no stroke is open: on the worker (start_generate),
  // and after a stroke the Session re-runs only the support layers it reaches. A stroke
  // regenerates at once, in the frame of its mouse-up (the feedback a designer waits
  // for); typed settings after a short rest, so a run of edits costs one generation.
  if (doc_.quality_version() != seen_quality_) {
    seen_quality_ = doc_.quality_version();
    last_change_ = t;
  }
  const SupportPreview* p = doc_.preview();
  const double rest = p && p->quality_version != doc_.quality_version() ? 0.0 : 0.5;
  if (auto_generate_ && drag_ != Drag::Paint && !doc_.stroke_open() && doc_.has_model() &&
      doc_.can_start(JobKind::Generate) && (p == nullptr || doc_.preview_stale()) && t - last_change_ >= rest)
    guarded([&] { generate(); });
}

void App::poll_document() {
  if (restore_pending_ && !doc_.busy()) {
    restore_pending_ = false;
    fit_pending_ = true;
    project_path_.clear();  // Save asks where: the autosave is no project of the user's
    guarded([&] { doc_.start_open(autosave_, true); });
  }
  const std::string err = doc_.poll();
  const bool cancelled_by_user = user_cancelled_;
  if (!doc_.busy()) user_cancelled_ = false;
  if (err.empty()) return;
  if (cancelled_by_user && err.size() >= 9 && err.compare(err.size() - 9, 9, "cancelled") == 0) {
    if (!restore_pending_) notify(err);  // what the user asked for: a notice, not an error
    auto_generate_ = false;
    return;
  }
  job_error_ = err;
  auto_generate_ = false;  // no retry loop on a failing design; the dialog says why
  show_error(err);
}

double App::now() const { return glfwGetTime(); }

void App::cancel_job() {
  if (!doc_.busy()) return;
  user_cancelled_ = true;
  doc_.cancel();
}

void App::sync_viewer() {
  if (doc_.geometry_version() != shown_geometry_) {
    viewer_.set_mesh(doc_.placed_mesh(), doc_.placed_normals());
    shown_geometry_ = doc_.geometry_version();
    colors_dirty_ = true;
    const Settings& s = doc_.settings();
    viewer_.set_bed(s.printer.bed_x, s.printer.bed_y, s.printer.max_z);
    const BBox3d b = doc_.placed_mesh().bbox();
    scene_radius_ = std::max({b.empty() ? 0.0 : b.diagonal(), s.printer.bed_x, s.printer.bed_y, s.printer.max_z});
    if (fit_pending_ && doc_.has_model()) {
      fit_view();
      fit_pending_ = false;
    }
  }
  if (doc_.quality_version() != shown_quality_) {
    shown_quality_ = doc_.quality_version();
    if (view_ == ViewMode::Quality) colors_dirty_ = true;
  }
  if (colors_dirty_) update_colors();
  const auto& pv = doc_.orient_preview();
  const TriangleMesh* ghost = pv && pv->mesh ? pv->mesh.get() : nullptr;
  if (ghost != shown_ghost_) {
    if (ghost) viewer_.set_ghost(*ghost, pv->normals);
    else viewer_.set_ghost(TriangleMesh{}, {});
    shown_ghost_ = ghost;
  }
  if (doc_.preview() != shown_preview_ || shown_object_paths_ != show_object_paths_) {
    shown_preview_ = doc_.preview();
    shown_object_paths_ = show_object_paths_;
    ++paths_serial_;
    if (shown_preview_) {
      viewer_.set_paths(shown_preview_->layers,
                        show_object_paths_ && shown_preview_->object_layers ? shown_preview_->object_layers.get() : nullptr);
      if (layer_ >= int(shown_preview_->layers.size())) layer_ = -1;
    } else {
      viewer_.clear_paths();
    }
  }
}

void App::update_colors() {
  colors_dirty_ = false;
  const size_t n = doc_.placed_mesh().vertices.size();
  if (n == 0) return;
  std::vector<Rgb> c(n, Rgb{200, 200, 205});
  if (view_ == ViewMode::Quality && doc_.quality().size() == n) {
    for (size_t i = 0; i < n; ++i) c[i] = ramp(doc_.quality()[i]);
  } else if (view_ == ViewMode::Saliency && doc_.saliency().size() == n) {
    const std::vector<float> s = display_saliency(doc_.saliency(), sal_scale_, gamma_);
    for (size_t i = 0; i < n; ++i) c[i] = ramp(s[i]);
  } else if (view_ == ViewMode::NeedsSupport) {
    // Faces that need support in this orientation, orange: green is the supports' colour.
    const std::vector<char> need = doc_.faces_needing_support();
    const auto& faces = doc_.placed_mesh().faces;
    for (size_t f = 0; f < faces.size(); ++f)
      if (need[f])
        for (uint32_t v : faces[f]) c[v] = Rgb{240, 130, 40};
  }
  if (!fill_faces_.empty()) {  // the fill tools' preview: half way to the value's colour
    const Rgb v = ramp(value_);
    const auto& faces = doc_.placed_mesh().faces;
    for (uint32_t f : fill_faces_)
      if (f < faces.size())
        for (uint32_t i : faces[f])
          for (size_t k = 0; k < 3; ++k) c[i][k] = uint8_t((int(c[i][k]) + int(v[k]) + 255) / 3);
  }
  viewer_.set_colors(c);
  ++colors_serial_;
}

void App::clip_plane(Vec3d& n, double& d) const {
  // PrusaSlicer's paint clipping plane: facing the camera, swept through the model by Ctrl+wheel.
  const BBox3d b = doc_.placed_mesh().bbox();
  const double r = b.empty() ? 0 : b.diagonal() / 2;
  n = cam_.forward();
  d = dot(n, b.center()) - r + 2 * r * cut_;
}

void App::autosave(double now) {
  if (!autosaver_ || offer_restore_ || !doc_.has_model() || doc_.stroke_open()) return;
  if (doc_.quality_version() == autosaved_quality_ && doc_.geometry_version() == autosaved_geometry_) return;
  if (autosave_due_ < 0) autosave_due_ = now + 2.0;  // debounced: two seconds after a change
  if (now < autosave_due_) return;
  autosave_due_ = -1;
  autosaved_quality_ = doc_.quality_version();
  autosaved_geometry_ = doc_.geometry_version();
  // A copy now (the document changes on), written by the worker: the frame never waits for the disk.
  try {
    autosaver_->submit(doc_.project_snapshot());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvy-studio: autosave of %s failed: %s\n", autosave_.string().c_str(), e.what());
  }
}

void App::answer_restore(bool restore) {
  if (!offer_restore_) throw Error(ErrorKind::BadInput, "restore: no autosave is offered (the last run closed cleanly)");
  offer_restore_ = false;
  if (restore) {
    // The model given on the command line may still be loading: the autosave follows it.
    if (doc_.busy() && !doc_.can_start()) cancel_job();
    restore_pending_ = true;
  } else if (autosaver_) {
    autosaver_->remove();
  }
}

size_t App::flush_autosave() {
  if (!autosaver_) return 0;
  autosaver_->flush();
  return autosaver_->writes();
}

void App::fit_view() {
  const BBox3d b = doc_.placed_mesh().bbox();
  if (!b.empty()) cam_.fit(b);
}

void App::set_saliency_scale(SaliencyScale s, float gamma) {
  sal_scale_ = s;
  gamma_ = gamma;
  colors_dirty_ = true;
}

// ---------------------------------------------------------------- input

std::optional<RayHit> App::pick_at(double x, double y, Vec3d& dir) const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  if (!doc_.has_model() || w <= 0 || h <= 0 || x < panel_w_ || y < 0) return std::nullopt;
  Vec3d o;
  cam_.ray(x - panel_w_, y, w - panel_w_, h, o, dir);
  double t_min = 0;  // the brush reaches the surface behind the clipping plane only
  if (cut_ > 0) {
    Vec3d n;
    double pd = 0;
    clip_plane(n, pd);
    if (dot(n, dir) > 1e-9) t_min = std::max(0.0, (pd - dot(n, o)) / dot(n, dir));
  }
  return doc_.pick(o, dir, t_min);
}

void App::paint_along(double mx, double my) {
  if (!cursor_hit_) {
    last_paint_px_.reset();  // off the model: the stroke goes on where it comes back
    return;
  }
  // Dabs a quarter radius apart along the drag, whatever the frame rate: the segment
  // from the last dab's pointer position is sampled in the window and picked again,
  // so a fast drag paints a band on the surface as seen, not dots at the mouse events.
  const double spacing = 0.25 * radius_mm_;
  if (last_dab_ && norm(cursor_ - *last_dab_) <= spacing) return;
  const BrushMode mode = tool_ == Tool::Erase ? BrushMode::Erase
                         : tool_ == Tool::Smooth ? BrushMode::Smooth : BrushMode::Paint;
  if (last_dab_ && last_paint_px_) {
    constexpr int kMaxDabs = 160;  // a jump across the whole model stays one frame's work
    const int steps = std::min(kMaxDabs, int(std::ceil(norm(cursor_ - *last_dab_) / spacing)));
    const auto [x0, y0] = *last_paint_px_;
    for (int k = 1; k < steps; ++k) {
      const double t = double(k) / steps;
      Vec3d dir;
      if (const auto hit = pick_at(x0 + t * (mx - x0), y0 + t * (my - y0), dir)) {
        doc_.brush_options().view_dir = dir;
        doc_.dab(doc_.file_point(*hit), radius_mm_, value_, strength_, mode);
      }
    }
  }
  doc_.brush_options().view_dir = cursor_ray_;  // the circle brush looks along the pick ray
  doc_.dab(cursor_file_, radius_mm_, value_, strength_, mode);
  last_dab_ = cursor_;
  last_paint_px_ = {mx, my};
}

void App::update_fill_preview() {
  const bool fill = (tool_ == Tool::Fill || tool_ == Tool::Planar) && cursor_hit_;
  if (!fill) {
    if (!fill_faces_.empty()) fill_faces_.clear(), colors_dirty_ = true;
    fill_key_ = FillKey{};
    return;
  }
  const FillKey key{cursor_face_, int(tool_), fill_angle_deg_, doc_.geometry_version()};
  const double now = glfwGetTime();
  // A flood over a large mesh takes a few ms: at most ten a second while the mouse moves.
  if (key == fill_key_ || now - fill_at_ < 0.1) return;
  fill_key_ = key;
  fill_at_ = now;
  fill_faces_ = doc_.fill_region(cursor_face_, tool_ == Tool::Planar, fill_angle_deg_);
  colors_dirty_ = true;
}

void App::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  // A script's synthetic pointer stands in for the mouse (measure_strokes, drags).
  const bool synthetic = pointer_.has_value();
  const double mx = synthetic ? pointer_->x : io.MousePos.x, my = synthetic ? pointer_->y : io.MousePos.y;
  const bool over_ui = synthetic ? mx < panel_w_ : io.WantCaptureMouse;
  const bool down0 = synthetic ? pointer_->down : ImGui::IsMouseDown(0);
  const bool clicked0 = synthetic ? pointer_->down && !pointer_was_down_ : ImGui::IsMouseClicked(0);
  const bool other_down = !synthetic && (ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2));
  pointer_was_down_ = synthetic && pointer_->down;

  cursor_hit_ = false;
  if (script_ && !script_input_ && !synthetic) {  // a scripted run has no user at the mouse
    update_fill_preview();  // nothing hovered: no preview
    return;
  }
  if (!over_ui) {
    Vec3d d;
    if (const auto hit = pick_at(mx, my, d)) {
      cursor_hit_ = true;
      cursor_ = hit->point;
      cursor_file_ = doc_.file_point(*hit);
      cursor_face_ = hit->face;
      cursor_ray_ = d;
    }
  }
  update_fill_preview();
  if (!over_ui && !synthetic && io.MouseWheel != 0) {
    if (io.KeyAlt) radius_mm_ = std::clamp(radius_mm_ * std::pow(1.1f, io.MouseWheel), 0.2f, 50.0f);
    else if (io.KeyCtrl) cut_ = std::clamp(cut_ + 0.025 * io.MouseWheel, 0.0, 0.95);
    else cam_.zoom(io.MouseWheel);
  }
  const bool painting_tool = tool_ == Tool::Paint || tool_ == Tool::Erase || tool_ == Tool::Smooth;
  if (drag_ == Drag::None && !over_ui) {
    if (clicked0) {
      if (io.KeyShift && !synthetic) drag_ = Drag::Pan;
      else if (tool_ == Tool::LayFlat && cursor_hit_) {
        const uint32_t face = cursor_face_;
        tool_ = Tool::Orbit;
        const Vec3d at = cursor_;
        guarded([&] { doc_.place_on_face(face, at); });
        fit_pending_ = true;
        drag_ = Drag::Orbit;
      } else if ((tool_ == Tool::Fill || tool_ == Tool::Planar) && cursor_hit_) {
        if (tool_ == Tool::Fill) doc_.fill_by_angle(cursor_face_, fill_angle_deg_, value_);
        else doc_.fill_planar(cursor_face_, value_);
        drag_ = Drag::Orbit;  // a click fills; dragging on turns the view
      } else if (painting_tool && cursor_hit_) {
        drag_ = Drag::Paint;
        doc_.begin_stroke();
        last_dab_.reset();
        last_paint_px_.reset();
      } else drag_ = Drag::Orbit;
    } else if (!synthetic && (ImGui::IsMouseClicked(1) || ImGui::IsMouseClicked(2))) {
      drag_ = ImGui::IsMouseClicked(2) && !io.KeyShift ? Drag::Orbit : Drag::Pan;
    }
    last_x_ = mx;
    last_y_ = my;
  }
  const double dx = mx - last_x_, dy = my - last_y_;
  last_x_ = mx;
  last_y_ = my;
  switch (drag_) {
    case Drag::Orbit: cam_.orbit(dx, dy); break;
    case Drag::Pan: cam_.pan(dx, dy, h); break;
    case Drag::Paint: paint_along(mx, my); break;
    case Drag::None: break;
  }
  if (drag_ != Drag::None && !down0 && !other_down) {
    if (drag_ == Drag::Paint) {
      doc_.end_stroke();
      stroke_ended_ = glfwGetTime();
    }
    drag_ = Drag::None;
  }
}

// ---------------------------------------------------------------- actions

void App::open(const fs::path& path) {
  doc_.start_open(path);
  fit_pending_ = true;
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  project_path_ = ext == ".json" ? path : fs::path();
  const fs::path abs = fs::absolute(path);
  std::erase(recent_, abs);
  recent_.insert(recent_.begin(), abs);
  if (recent_.size() > 8) recent_.resize(8);
  save_recent();
}

void App::set_setting(const std::string& key, const std::string& value) { doc_.set_setting(key, value); }

void App::paint(const std::vector<Vec3d>& points, double radius_mm, float value, double strength, BrushMode mode) {
  if (!doc_.has_model()) throw Error(ErrorKind::BadInput, "no model is open");
  if (!(radius_mm > 0)) throw Error(ErrorKind::BadInput, "the brush radius must be > 0 mm");
  doc_.begin_stroke();
  if (!script_view_dir_) doc_.brush_options().view_dir = cam_.forward();  // as seen in the window
  for (const Vec3d& p : points) doc_.dab(p, radius_mm, value, strength, mode);
  doc_.end_stroke();
}

void App::undo() {
  if (!doc_.undo()) throw Error(ErrorKind::BadInput, "nothing to undo");
}
void App::redo() {
  if (!doc_.redo()) throw Error(ErrorKind::BadInput, "nothing to redo");
}
void App::reset_to_saliency() { doc_.reset_to_saliency(); }
void App::save_quality(const fs::path& p) {
  doc_.save_quality(p);
  notify("saved the quality field to " + p.filename().string());
}
void App::save_project(const fs::path& p) {
  doc_.save_project(p);
  doc_.mark_saved();
  project_path_ = p;
  notify("saved the project " + p.filename().string());
}
void App::export_gcode(const fs::path& p) {
  doc_.export_gcode(p);
  const SupportPreview* v = doc_.preview();
  char line[300];
  std::snprintf(line, sizeof line, "exported %s: %zu layers, %.1f g, %.0f min", p.filename().string().c_str(),
                v ? v->gcode->stats.layers : 0, v ? v->filament_g : 0.0, v ? v->print_time_s / 60 : 0.0);
  exported_ = line;
  notify(line);
}
void App::optimize_orientation() { doc_.start_orient(); }
void App::generate() { doc_.start_generate(); }

void App::lay_flat_at(const Vec3d& file_point) {
  if (!doc_.has_model()) throw Error(ErrorKind::BadInput, "no model is open");
  const auto face = doc_.face_near(file_point, 1.0);
  if (!face)
    throw Error(ErrorKind::BadInput, "lay_flat: no face of the model within 1 mm of the point (the model file's "
                                     "coordinates, on its surface)");
  doc_.lay_flat(*face);
}

void App::preview_omega(double omega) {
  omega_ui_ = float(omega);
  omega_changed_ = -1;
  doc_.start_orient_preview(omega);
}

void App::write_stats(const fs::path& path) const {
  const SupportPreview* p = doc_.preview();
  if (!p || !p->stats.ready) throw Error(ErrorKind::BadInput, "stats: nothing generated yet; generate first");
  auto figures = [](const PatternStats& s) {
    return nlohmann::json{{"support_filament_mm", s.print.support_filament_mm},
                          {"support_filament_g", s.print.support_filament_g},
                          {"total_filament_mm", s.print.total_filament_mm},
                          {"total_filament_g", s.print.total_filament_g},
                          {"print_time_s", s.print.print_time_s},
                          {"support_length_mm", s.contact.support_length_mm},
                          {"contact_length_mm", s.contact.contact_length_mm},
                          {"contact_area_mm2", s.contact.contact_area_mm2},
                          {"contact_high_q_mm2", s.contact.high_q_area_mm2},
                          {"contact_layers", s.contact.contact_layers},
                          {"support_time_s", s.print.support_time_s},
                          {"support_paths_per_layer", s.paths.paths_per_layer()},
                          {"support_mean_path_mm", s.paths.mean_path_mm()},
                          {"support_short_length_fraction", s.paths.short_fraction()}};
  };
  const std::string mode = p->mode == SupportMode::Zigzag ? "zigzag" : "curvy";
  nlohmann::json j = {{"mode", mode},
                      {"layers", p->layers.size()},
                      {"q_threshold", SupportContactOptions{}.q_threshold},
                      {mode, figures(p->stats)},
                      {"zigzag", figures(p->baseline)},
                      {"view_seconds", p->view_seconds},
                      {"gcode_seconds", p->gcode_seconds},
                      {"seconds", p->seconds}};
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

void App::set_layer(int layer) {
  const SupportPreview* p = doc_.preview();
  if (!p) throw Error(ErrorKind::BadInput, "no layers yet; generate first");
  if (layer == -1) layer = int(p->layers.size()) - 1;  // -1: the top layer
  if (layer < 0 || layer >= int(p->layers.size()))
    throw Error(ErrorKind::BadInput, "layer " + std::to_string(layer) + " out of range 0.." +
                                         std::to_string(p->layers.size() - 1));
  layer_ = layer;
  layer_changed_ = 0;  // a scripted layer asks for its fields at once
}

std::string App::take_job_error() { return std::exchange(job_error_, std::string()); }

void App::request_screenshot(const fs::path& p) {
  if (p.empty()) throw Error(ErrorKind::BadInput, "screenshot: the file name is empty");
  screenshot_path_ = p;
  screenshot_wait_ = 2;  // let the panels settle (ImGui sizes windows on their first frame)
}

void App::capture_screenshot() {
  const fs::path p = std::exchange(screenshot_path_, fs::path());
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3), flipped(rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  const size_t row = size_t(w) * 3;
  for (int y = 0; y < h; ++y)
    std::copy_n(rgb.begin() + long(size_t(h - 1 - y) * row), row, flipped.begin() + long(size_t(y) * row));
  try {
    write_png_rgb(p, w, h, flipped);
  } catch (const std::exception& e) {
    job_error_ = std::string("screenshot: ") + e.what();
    if (!script_) show_error(job_error_);
  }
}

void App::start_fps(double seconds, bool painting) {
  if (!(seconds > 0)) throw Error(ErrorKind::BadInput, "measure_fps: seconds must be > 0");
  if (painting && !doc_.has_model()) throw Error(ErrorKind::BadInput, "measure_fps: painting needs a model");
  fps_start_ = glfwGetTime();
  fps_until_ = fps_start_ + seconds;
  fps_frames_ = 0;
  fps_max_frame_ = 0;
  fps_cpu_start_ = cpu_seconds();
  fps_painting_ = painting;
  fps_lv_renders_ = lv_renders_;
  fps_done_.reset();
  if (painting) doc_.begin_stroke();
}

void App::fps_frame(double frame_s) {
  if (fps_until_ < 0) return;
  const double t = glfwGetTime();
  if (fps_frames_ > 0) fps_max_frame_ = std::max(fps_max_frame_, frame_s);
  ++fps_frames_;
  if (fps_painting_) {
    autosave_due_ = -1;  // the measurement's stroke is undone; nothing to keep
    // A real drag: a ray through a point circling the view centre, a dab where it hits.
    int w = 0, h = 0;
    glfwGetWindowSize(window_, &w, &h);
    const double a = (t - fps_start_) * 3.0, r = 0.12 * std::min(w, h);
    const double vw = w - panel_w_;
    const double x = 0.5 * vw + r * std::cos(a), y = 0.5 * h + r * std::sin(a);
    Vec3d o, d;
    cam_.ray(x, y, vw, h, o, d);
    if (const auto hit = doc_.pick(o, d)) {
      cursor_hit_ = true;
      cursor_ = hit->point;
      doc_.dab(doc_.file_point(*hit), radius_mm_, value_, strength_, BrushMode::Paint);
    }
  }
  if (t >= fps_until_) {
    FpsReport r;
    r.frames = fps_frames_ - 1;  // intervals between the counted frames
    r.seconds = t - fps_start_;
    r.fps = r.seconds > 0 ? double(r.frames) / r.seconds : 0;
    r.frame_ms_max = fps_max_frame_ * 1e3;
    r.layer_view = layer_view_;
    r.layer_view_draws = lv_renders_ - fps_lv_renders_;
    r.cpu_ms_per_frame = r.frames > 0 ? (cpu_seconds() - fps_cpu_start_) * 1e3 / double(r.frames) : 0;
    fps_done_ = r;
    fps_until_ = -1;
    if (fps_painting_) {
      doc_.end_stroke();
      doc_.undo();  // the measurement's stroke is not the user's work
    }
  }
}

std::optional<FpsReport> App::take_fps() { return std::exchange(fps_done_, std::nullopt); }

}  // namespace curvy::studio
