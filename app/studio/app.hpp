#pragma once
// Curvy Studio's window: the GLFW + OpenGL 3.3 loop, the ImGui panels, mouse
// and keyboard input, and the actions that both the menus and scripts
// (--script) perform. Everything the library does goes through Document.
#include <algorithm>
#include <atomic>
#include <deque>
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autosave.hpp"
#include "camera.hpp"
#include "colormap.hpp"
#include "document.hpp"
#include "file_dialog.hpp"
#include "viewer.hpp"

struct GLFWwindow;
struct ImDrawList;
struct ImVec2;

namespace curvy::studio {

class ScriptRunner;
/// Installs the GLFW callbacks that mark input for the window's App (event_callbacks.cpp).
void install_event_callbacks(GLFWwindow* w);

/// Command-line start-up options.
struct StudioOptions {
  std::filesystem::path model;              ///< model or project to open (may be empty)
  std::filesystem::path script;             ///< --script: run these actions, then exit
  std::vector<std::string> overrides;       ///< --set key=value
  int width = 1280, height = 800;
};

enum class ViewMode { Quality, Saliency, NeedsSupport, Plain };
/// What the file dialog was opened for.
/// kInjectTheirs picks the other slicer's G-code, then kInjectOut the file to write.
enum DialogPurpose { kOpen = 1, kSaveQuality, kSaveProject, kExportGcode, kInjectTheirs, kInjectOut };
/// What waits for the answer to "save your changes?".
enum class PendingAction { None, Quit, Open };
enum class UnsavedAnswer { Save, Discard, Cancel };
enum class Tool { Orbit, Paint, Erase, Smooth, Fill, Planar, LayFlat };

/// What the 2D layer view overlays (the paper's Fig. 5, 8, 9: regions, fields, streamlines).
struct LayerOverlays {
  bool S = true, T = true, C = false, E = true, O = false;  ///< support regions (support_regions.hpp)
  bool D = true;           ///< the density field D^i (white 0 -> red 1)
  bool B = false;          ///< the bidirectional field B^i as line glyphs
  bool lines = true;       ///< the streamlines as placed (blue first -> yellow last)
  bool connectors = true;  ///< the connectors joining them (red)
  bool paths = true;       ///< the support's toolpaths (green) and the object's (grey)
  bool operator==(const LayerOverlays&) const = default;
};

/// A finished fps measurement.
struct FpsReport {
  double fps = 0, seconds = 0, frame_ms_max = 0;
  double cpu_ms_per_frame = 0;  ///< process CPU time (all threads, llvmpipe's too) per frame
  long frames = 0;
  bool layer_view = false;    ///< the 2D layer view was open
  long layer_view_draws = 0;  ///< times its picture was drawn into its texture meanwhile
};

class App {
 public:
  /// Width of the tools panel on the left at most; in a narrow window it takes at most
  /// kPanelShare of it (panel_width()). The 3D view is the rest of the window.
  static constexpr double kPanelMaxWidth = 340, kPanelMinWidth = 260, kPanelShare = 0.5;
  /// The smallest window the panel and the 3D view still fit in.
  static constexpr int kMinWidth = 560, kMinHeight = 360;
  double panel_width() const { return panel_w_; }
  /// The tools panel as drawn last frame: how far its content reaches past its width
  /// (0: nothing cut off on the right) and how far it scrolls down.
  struct PanelMetrics {
    double width = 0, overflow_x = 0, scroll_max_y = 0, scroll_y = 0;
  };
  const PanelMetrics& panel_metrics() const { return panel_metrics_; }
  /// Scrolls the tools panel to this fraction of its height (scripts; the wheel does it too).
  void scroll_panel(double fraction) { panel_scroll_to_ = std::clamp(fraction, 0.0, 1.0); }
  static constexpr double kMaxFps = 60, kIdleFps = 30, kBusyFps = 5;
  App();
  ~App();
  /// Opens the window and runs until it is closed; returns the exit code
  /// (with a script: 0 when every action succeeded).
  int run(const StudioOptions& opt);

  // --- actions, shared by the menus and scripts; each throws curvy::Error on failure ---
  void open(const std::filesystem::path& path);
  /// File > Open, a recent file, a dropped file: asks first when there is unsaved work.
  void request_open(const std::filesystem::path& path);
  /// Ctrl+Q, File > Quit and the window's close button: ask first when there is unsaved work.
  void request_quit();
  /// The answer to the unsaved-changes dialog; Save writes the project to `path`
  /// (empty: the project it came from, else the save dialog asks).
  void answer_unsaved(UnsavedAnswer a, const std::filesystem::path& path = {});
  bool unsaved_dialog_open() const { return ask_unsaved_; }
  /// The window title: the file name, and "*" while there is unsaved work.
  const std::string& title() const { return title_; }
  /// The transient notice (saved, exported, cancelled), "" when none shows.
  std::string notice() const;
  /// A scale offer of the size hint (ModelAdvice::scale_offers), or Y up.
  void accept_scale_offer(double scale);
  void accept_y_up();
  /// A synthetic mouse for scripts: replaces the real pointer in handle_input, so a
  /// scripted stroke goes through the same picking, interpolation and stroke code.
  struct Pointer {
    double x = 0, y = 0;  ///< window pixels
    bool down = false;
  };
  void set_pointer(std::optional<Pointer> p) { pointer_ = p; }
  /// Regenerates by itself after each change ("regenerate after each change").
  void set_auto_generate(bool on) { auto_generate_ = on; }
  bool auto_generate() const { return auto_generate_; }
  /// The tools panel's brush: tool, radius, value, strength.
  void set_brush(Tool t, float radius_mm, float value, float strength) {
    tool_ = t;
    radius_mm_ = radius_mm;
    value_ = value;
    strength_ = strength;
  }
  /// The quality version of the support layers drawn now (0: none), and when they were first drawn.
  uint64_t drawn_quality() const { return drawn_quality_; }
  double drawn_at() const { return drawn_at_; }
  /// When the last painting drag ended (mouse-up), on the clock of now().
  double stroke_ended_at() const { return stroke_ended_; }
  double now() const;
  /// The model is under window pixel (x, y) (the 3D view, beyond the clipping plane).
  bool hits_model(double x, double y) const {
    Vec3d d;
    return pick_at(x, y, d).has_value();
  }
  /// The window's size in screen pixels.
  std::array<int, 2> window_size() const;
  void set_setting(const std::string& key, const std::string& value);
  /// One stroke through `points` (the model file's coordinates), radius in mm.
  void paint(const std::vector<Vec3d>& points, double radius_mm, float value, double strength, BrushMode mode);
  void undo();
  void redo();
  void reset_to_saliency();
  /// The brush's shape and filters (the tools panel; scripts set them per stroke).
  BrushOptions& brush_options() { return doc_.brush_options(); }
  /// paint() keeps the view direction a script gave (else the camera's).
  void keep_view_dir(bool keep) { script_view_dir_ = keep; }
  void save_quality(const std::filesystem::path& p);
  void save_project(const std::filesystem::path& p);
  void export_gcode(const std::filesystem::path& p);
  /// Adds the painted model's supports to another slicer's G-code (File > Inject into G-code).
  void inject_gcode(const std::filesystem::path& theirs, const std::filesystem::path& out) {
    doc_.start_inject(theirs, out);
  }
  void optimize_orientation();
  /// model.rotate_deg by hand (degrees about X, then Y, then Z); one undo step.
  void rotate(const std::array<double, 3>& deg) { doc_.set_rotation(deg); }
  /// The face at `file_point` (the model file's coordinates, on the surface) points down; one undo step.
  void lay_flat_at(const Vec3d& file_point);
  // --- stable poses (orient_panel.cpp) ---
  /// Lists the n best stable poses (the Orientation section's thumbnails); with
  /// `apply_best` the best one is set, as the Optimise button does.
  void orient_candidates(size_t n, bool apply_best) { doc_.start_orient_candidates(n, apply_best); }
  /// Puts the model into the listed pose of this rank (1 = best); one undo step.
  void pick_candidate(size_t rank);
  /// "Place on face" at a point of the model file (on its surface); true when it
  /// snapped onto the stable pose of the hull facet there.
  bool place_on_face_at(const Vec3d& file_point);
  /// The live preview of the optimum for ω (on the worker).
  void preview_omega(double omega);
  void apply_orient_preview() { doc_.apply_orient_preview(); }
  /// The stats panel's figures as JSON (this pattern and the baseline zigzag); throws before they exist.
  void write_stats(const std::filesystem::path& p) const;
  /// Opens or closes the 2D layer view; open, it asks for the current layer's fields.
  void show_layer_view(bool on, const LayerOverlays& overlays);
  bool layer_view_open() const { return layer_view_; }
  /// Opens these sections of the tools panel ("Display", "Brush", "Orientation", "Model",
  /// "Supports", "Layers and stats", "Log"; inside Supports "support settings" and
  /// "print settings") and closes the others.
  void open_panels(std::vector<std::string> names) { open_sections_ = std::move(names); }
  /// The layer view waits for the current layer's fields (asked for or being computed).
  bool layer_view_pending() const;
  void generate();
  /// The user's own Cancel: the job ends without an error dialog.
  void cancel_job();
  /// Layer index for the slider (clamped errors throw).
  void set_layer(int layer);
  void set_view(ViewMode mode) { view_ = mode; colors_dirty_ = true; }
  void set_saliency_scale(SaliencyScale s, float gamma);
  Camera& camera() { return cam_; }
  void fit_view();
  /// The clipping plane's position, 0 (off) .. 0.95 of the model's depth.
  void set_cut(double c) { cut_ = std::clamp(c, 0.0, 0.95); }
  double cut() const { return cut_; }
  /// Asks for a PNG of the next complete frame.
  void request_screenshot(const std::filesystem::path& p);
  bool screenshot_pending() const { return !screenshot_path_.empty(); }
  /// Starts counting frames for `seconds`; with `painting` a stroke is drawn over the model meanwhile.
  void start_fps(double seconds, bool painting);
  /// The finished measurement, once.
  std::optional<FpsReport> take_fps();
  bool job_running() const { return doc_.busy() || restore_pending_; }
  /// The restore offer after a crash (scripts answer it): restore opens the autosave, else it is discarded.
  void answer_restore(bool restore);
  bool restore_offered() const { return offer_restore_; }
  /// Waits for the autosave worker; the number of autosaves written (0 when off).
  size_t flush_autosave();
  bool autosave_on() const { return autosaver_ != nullptr; }
  /// The open model's current state has been handed to the autosave worker.
  bool autosave_current() const {
    return autosaver_ && !offer_restore_ && doc_.has_model() && !doc_.busy() &&
           autosaved_quality_ == doc_.quality_version() && autosaved_geometry_ == doc_.geometry_version();
  }
  /// The error of the last finished job ("" if it succeeded), cleared by the call.
  std::string take_job_error();
  const Document& document() const { return doc_; }
  std::string renderer() const { return renderer_; }
  void quit() { quit_ = true; }
  /// Help > Mouse and keys.
  void show_help(bool on) { help_open_ = on; }
  /// The error dialog, as a failed menu action opens it (scripts check what a user sees).
  void show_error_dialog(const std::string& message) { show_error(message); }
  bool error_dialog_open() const { return error_popup_ || error_shown_; }
  /// Closes it as its OK button does.
  void dismiss_error_dialog() { dismiss_error_ = true; }
  /// Opens the file dialog for `purpose`, with the folder and file name to offer (as the
  /// menus do: the folder last used, the model's name with the purpose's extension).
  void ask_file(DialogPurpose purpose);
  const FileDialog& file_dialog() const { return dialog_; }
  /// The line above the layer slider when the supports shown are older than the design.
  std::string supports_status() const;
  /// File > Open recent, newest first.
  const std::vector<std::filesystem::path>& recent_files() const { return recent_; }
  /// Input arrived (the GLFW callbacks): the frame wait ends.
  void mark_event() { event_ = true; }
  /// Lets mouse and keyboard act during a script (off by default: a script has no user).
  void allow_input(bool on) { script_input_ = on; }

 private:
  void frame();
  void sync_viewer();
  void update_colors();
  void handle_input();
  /// The surface under window pixel (x, y) beyond the clipping plane; `dir` gets the ray.
  std::optional<RayHit> pick_at(double x, double y, Vec3d& dir) const;
  /// A painting drag reached (mx, my): dabs from the last one to here.
  void paint_along(double mx, double my);
  /// The fill tools' hover preview: the region a click would fill, tinted.
  void update_fill_preview();
  void handle_shortcuts();
  void draw_menu();
  void draw_tools_panel();
  void draw_settings_section(const char* prefix);
  bool header(const char* name, bool default_open = false);
  bool tree(const char* name);
  void draw_layers_and_stats();
  void draw_stats_table(const SupportPreview& p);
  void draw_orientation_section();
  /// The stable poses as thumbnails with their figures; a click takes one.
  void draw_orient_candidates();
  /// The Optimise button: the stable-pose list (best applied) or, with
  /// orient.objective=paper, eq. 1-2's optimum alone.
  void optimise_from_ui();
  void upload_orient_thumbnails();
  void draw_layer_view();
  /// Draws the 2D layer view's picture into its texture (lv_tex_), `size` in ImGui pixels.
  void render_layer_image(const SupportPreview& p, int layer, const CurvyLayerDebug* d, const SupportLayer* regions,
                          ImVec2 size, ImVec2 fb_scale);
  void release_layer_image();
  void request_layer_view();
  void draw_legend();
  void draw_job_window();
  void draw_help();
  /// The layer slider one layer up (+1) or down (-1).
  void step_layer(int delta);
  void draw_dialogs();
  void show_error(const std::string& message);
  /// Runs `f`; an exception becomes the error dialog (never a crash).
  void guarded(const std::function<void()>& f);
  void fps_frame(double frame_s);
  void capture_screenshot();
  void autosave(double now);
  void draw_restore_dialog();
  void draw_unsaved_dialog();
  /// Open recent survives the run: recent.txt beside the autosave.
  void load_recent();
  void save_recent() const;
  void draw_notice();
  void draw_advice();
  void update_title();
  void notify(std::string message);
  /// Goes on with what the unsaved-changes dialog held back.
  void continue_pending();
  /// Once a frame: starts a deferred restore, applies a finished job's result or reports its error.
  void poll_document();
  /// "Regenerate after each change": starts a generation when the design changed.
  void auto_regenerate(double now);

  GLFWwindow* window_ = nullptr;
  Document doc_;
  Viewer viewer_;
  Camera cam_;
  FileDialog dialog_;
  std::unique_ptr<ScriptRunner> script_;
  std::string renderer_;
  bool quit_ = false;
  bool script_input_ = false;
  std::atomic<bool> event_{false};  ///< input since the last frame (mark_event)
  std::atomic<bool> woken_{false};  ///< the worker posted since this frame began

  // what the viewer holds
  uint64_t shown_geometry_ = ~uint64_t(0), shown_quality_ = ~uint64_t(0);
  const SupportPreview* shown_preview_ = nullptr;
  bool shown_object_paths_ = false;
  bool colors_dirty_ = true, fit_pending_ = false;
  double scene_radius_ = 200;
  /// Everything the cached 3D image depends on; a change re-renders it.
  struct SceneKey {
    double tx = 0, ty = 0, tz = 0, yaw = 0, pitch = 0, distance = 0, bx = 0, by = 0, bz = 0, br = 0, clip = 0;
    int w = 0, h = 0, layer = 0, viewport_x = 0;
    uint64_t colors = 0, geometry = 0, paths = 0;
    bool model = false, paths_on = false, brush = false;
    double cut = 0;
    const void* ghost = nullptr;
    bool circle = false;
    int brush_tool = 0;  ///< tool and value: the ring's colour
    bool operator==(const SceneKey&) const = default;
  };
  SceneKey rendered_;
  uint64_t colors_serial_ = 0, paths_serial_ = 0;

  // display
  ViewMode view_ = ViewMode::Quality;
  SaliencyScale sal_scale_ = SaliencyScale::Percentile;
  float gamma_ = 0.5f;
  bool show_model_ = true, show_paths_ = true, show_object_paths_ = false, clip_to_layer_ = true;
  int layer_ = -1;  ///< -1: the top layer
  // 2D layer view
  bool layer_view_ = false;
  LayerOverlays overlays_;
  uint64_t layer_view_preview_ = 0;  ///< the generation and layer whose fields were asked for
  int layer_view_layer_ = -1;
  double layer_changed_ = 0;
  /// D's blocks and B's glyphs of the shown layer in mm, rebuilt when the fields or the
  /// block size change (testing cells against S every frame halved the frame rate).
  struct LayerViewCache {
    const void* debug = nullptr;
    int d_step = 0, b_step = 0;
    std::vector<std::pair<Vec2d, uint32_t>> cells;    ///< block centre, colour
    std::vector<std::pair<Vec2d, Vec2d>> glyphs;      ///< line ends
  } lv_cache_;
  /// The 2D layer view's picture: drawn into lv_tex_ (an FBO) when this key changes.
  struct LayerImageKey {
    const void* preview = nullptr;
    uint64_t id = 0;
    int layer = -1;
    LayerOverlays overlays;
    const void* debug = nullptr;
    const void* regions = nullptr;
    int w = 0, h = 0, tex_w = 0, tex_h = 0;
    double zoom = 1, pan_x = 0, pan_y = 0;
    bool operator==(const LayerImageKey&) const = default;
  } lv_key_;
  unsigned lv_fbo_ = 0, lv_tex_ = 0;
  int lv_tex_w_ = 0, lv_tex_h_ = 0;
  std::unique_ptr<ImDrawList> lv_list_;
  double lv_zoom_ = 1;     ///< the layer view's zoom (1: the layer fitted)
  Vec2d lv_pan_{0, 0};     ///< and pan, in pixels
  long lv_renders_ = 0;    ///< times the picture was drawn (fps figures)
  // orientation: manual rotation and the ω live preview
  std::array<float, 3> rot_edit_{};  ///< the rotation sliders while one is dragged
  bool rot_editing_ = false;
  // the stable poses' thumbnails as textures, for the list of this version
  std::vector<unsigned> orient_tex_;
  uint64_t orient_tex_version_ = 0;
  int orient_n_ = 4;  ///< poses listed
  std::vector<std::string> open_sections_;  ///< to open on the next frame (scripts)
  double panel_w_ = kPanelMaxWidth;
  PanelMetrics panel_metrics_;
  double panel_scroll_to_ = -1;  ///< a script's scroll_panel, for the next frame
  std::string exported_;                     ///< "exported NAME ..." after Export
  std::filesystem::path inject_theirs_;      ///< the G-code kInjectTheirs chose, for kInjectOut
  const TriangleMesh* shown_ghost_ = nullptr;   ///< the ω preview's mesh the viewer holds
  bool ghost_on_ = true;
  bool help_open_ = false;  ///< Help > Mouse and keys
  bool orientation_open_ = false;  ///< the Orientation section is open (last frame)
  float omega_ui_ = 1.0f;
  double omega_changed_ = -1;  ///< when the ω slider last moved (-1: preview asked for)
  double cut_ = 0;  ///< clipping plane facing the camera, as a fraction of the model's depth (0: off)
  void clip_plane(Vec3d& n, double& d) const;

  // brush
  Tool tool_ = Tool::Paint;
  float radius_mm_ = 3.0f, value_ = 1.0f, strength_ = 0.6f, fill_angle_deg_ = 30.0f;
  uint32_t cursor_face_ = 0;
  bool auto_generate_ = false;  ///< regenerate by itself once the design rests (debounced)
  double last_change_ = 0;
  uint64_t seen_quality_ = 0;
  bool cursor_hit_ = false;
  Vec3d cursor_;          ///< build coordinates
  Vec3d cursor_file_;     ///< the model file's coordinates
  Vec3d cursor_ray_{0, 0, -1};  ///< direction of the pick ray (build coordinates)
  bool script_view_dir_ = false;  ///< paint(): the brush's view_dir was set by the script
  enum class Drag { None, Paint, Orbit, Pan } drag_ = Drag::None;
  double last_x_ = 0, last_y_ = 0;
  std::optional<Vec3d> last_dab_;  ///< build coordinates

  // unsaved work, the title and notices
  PendingAction pending_ = PendingAction::None;
  std::filesystem::path pending_path_;
  bool ask_unsaved_ = false;       ///< the unsaved-changes dialog is to show
  bool save_then_continue_ = false;  ///< the save dialog is open for the pending action
  std::filesystem::path project_path_;  ///< the project the work was opened from or saved to
  std::string title_;
  std::string notice_;
  double notice_until_ = 0;
  bool user_cancelled_ = false;
  bool restore_pending_ = false;   ///< restore once the running job (the model argument's open) ends
  std::optional<Pointer> pointer_;
  bool pointer_was_down_ = false;
  uint64_t drawn_quality_ = 0;
  double stroke_ended_ = -1;
  double drawn_at_ = -1;  ///< when the last stroke's mouse-up came (glfwGetTime)
  std::optional<std::pair<double, double>> last_paint_px_;  ///< last dab's pointer position
  std::vector<uint32_t> fill_faces_;  ///< the hover preview's faces
  struct FillKey {
    uint32_t face = ~0u;
    int tool = -1;
    float angle = 0;
    uint64_t geometry = 0;
    bool operator==(const FillKey&) const = default;
  } fill_key_;
  double fill_at_ = 0;  ///< when the preview was last computed

  // dialogs and errors
  std::string error_;
  bool error_popup_ = false;
  bool error_shown_ = false;   ///< the error dialog is on screen
  bool dismiss_error_ = false; ///< close it on the next frame (scripts)
  std::string job_error_;
  std::vector<std::string> dropped_;
  std::vector<std::filesystem::path> recent_;
  std::filesystem::path recent_file_;  ///< empty: not kept (no state folder)

  // autosave: painted work survives a crash or a forced quit
  std::filesystem::path autosave_;   ///< empty: off (scripted runs, unless CURVY_STUDIO_STATE_DIR is set)
  uint64_t autosaved_quality_ = 0, autosaved_geometry_ = 0;
  double autosave_due_ = -1;
  bool offer_restore_ = false;
  std::unique_ptr<AutosaveWriter> autosaver_;  ///< writes autosave_ on its own thread

  // screenshot and fps
  std::filesystem::path screenshot_path_;
  int screenshot_wait_ = 0;
  double fps_until_ = -1, fps_start_ = 0, fps_max_frame_ = 0, fps_cpu_start_ = 0;
  long fps_frames_ = 0, fps_lv_renders_ = 0;
  bool fps_painting_ = false;
  std::optional<FpsReport> fps_done_;
  double last_frame_time_ = 0, smoothed_fps_ = 0;
  std::deque<double> frame_times_;  ///< when the frames of the last second began

  friend void drop_callback(GLFWwindow*, int, const char**);
  friend void close_callback(GLFWwindow*);
};

}  // namespace curvy::studio
