// The Studio's menus and panels (ImGui 1.86: plain windows and a main menu bar).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app.hpp"
#include "curvy/settings/schema.hpp"

namespace fs = std::filesystem;

namespace curvy::studio {

namespace {

const std::vector<std::string> kModelExt = {".stl", ".obj", ".ply", ".3mf", ".json"};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// SameLine when an item `w` wide still fits on the line, else the item starts a new line:
/// a narrow panel wraps its rows of buttons instead of cutting them off.
void same_line_fits(float w) {
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + w <= right) ImGui::SameLine();
}
/// Widths of a checkbox or radio button and of a button with this label.
float toggle_w(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label, nullptr, true).x;
}
float button_w(const char* label) {
  return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
}

void tooltip(const SettingInfo& i) {
  if (!ImGui::IsItemHovered()) return;
  std::string t = i.key + "\n" + i.doc;
  if (!i.unit.empty()) t += "\nunit: " + i.unit;
  if (i.min <= i.max) t += "\nrange: " + fmt("%g", i.min) + " .. " + fmt("%g", i.max);
  ImGui::SetTooltip("%s", t.c_str());
}

/// A setting's name in the panel: the key without its section, and its unit.
std::string label_of(const SettingInfo& i) {
  std::string name = i.key.substr(i.key.find('.') + 1);
  std::replace(name.begin(), name.end(), '_', ' ');  // words a narrow column can wrap
  if (i.unit.empty()) return name;
  const std::string suffix = " " + i.unit;  // "overhang angle deg" -> "overhang angle (deg)"
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    name.resize(name.size() - suffix.size());
  name += " (" + i.unit + ")";
  return name;
}
}  // namespace

void App::handle_shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || dialog_.visible()) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) ask_file(kOpen);
  if (ctrl && !shift && ImGui::IsKeyPressed(GLFW_KEY_S, false))
    ask_file(kSaveQuality);
  if (ctrl && shift && ImGui::IsKeyPressed(GLFW_KEY_S, false))
    ask_file(kSaveProject);
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_E, false))
    ask_file(kExportGcode);
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) request_quit();
  if (ctrl && !shift && ImGui::IsKeyPressed(GLFW_KEY_Z, true)) doc_.undo();
  if (ctrl && (ImGui::IsKeyPressed(GLFW_KEY_Y, true) || (shift && ImGui::IsKeyPressed(GLFW_KEY_Z, true)))) doc_.redo();
  if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_F, false)) fit_view();
  if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_G, false) && doc_.has_model() && doc_.can_start(JobKind::Generate)) generate();
  if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_L, false)) show_layer_view(!layer_view_, overlays_);
  if (tool_ == Tool::LayFlat && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) tool_ = Tool::Orbit;
  if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_LEFT_BRACKET, true)) radius_mm_ = std::max(0.2f, radius_mm_ / 1.15f);
  if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_RIGHT_BRACKET, true)) radius_mm_ = std::min(50.0f, radius_mm_ * 1.15f);
  if (ImGui::IsKeyPressed(GLFW_KEY_UP, true)) step_layer(+1);
  if (ImGui::IsKeyPressed(GLFW_KEY_DOWN, true)) step_layer(-1);
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) help_open_ = !help_open_;
}

void App::ask_file(DialogPurpose purpose) {
  // Save dialogs offer the model's name with the right extension, in the folder last
  // used (else the model's own), as desktop slicers do.
  const fs::path model = project_path_.empty() ? doc_.model_path() : project_path_;
  const fs::path dir = !dialog_.last_dir().empty() ? dialog_.last_dir() : model.parent_path();
  auto offer = [&](const char* ext) { return model.empty() ? fs::path() : dir / (model.stem().string() + ext); };
  switch (purpose) {
    case kOpen: dialog_.open("Open model or project", kModelExt, false, dialog_.last_dir().empty() ? dir : fs::path()); break;
    case kSaveQuality: dialog_.open("Save quality PLY", {".ply"}, true, offer("_quality.ply")); break;
    case kSaveProject:
      dialog_.open("Save project", {".json"}, true, project_path_.empty() ? offer(".json") : project_path_);
      break;
    case kExportGcode: dialog_.open("Export G-code", {".gcode"}, true, offer(".gcode")); break;
    case kInjectTheirs: dialog_.open("Inject: their G-code (sliced with supports off)", {".gcode"}, false, dir); break;
    case kInjectOut: {
      const fs::path t = inject_theirs_;
      dialog_.open("Inject: write the G-code with Curvy's supports", {".gcode"}, true,
                   t.parent_path() / (t.stem().string() + "_curvy.gcode"));
      break;
    }
  }
  dialog_.purpose = purpose;
}

void App::step_layer(int delta) {
  const SupportPreview* p = doc_.preview();
  if (!p || p->layers.empty()) return;
  const int top = int(p->layers.size()) - 1;
  const int l = std::clamp((layer_ < 0 ? top : layer_) + delta, 0, top);
  layer_ = l == top ? -1 : l;
  layer_changed_ = glfwGetTime();
}

void App::draw_help() {
  if (!help_open_) return;
  ImGui::SetNextWindowSize(ImVec2(430, 0), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(float(panel_w_) + 20, 40), ImGuiCond_Appearing);
  if (ImGui::Begin("Mouse and keys", &help_open_, ImGuiWindowFlags_AlwaysAutoResize)) {
    const char* rows[][2] = {
        {"left drag", "paint / erase / smooth (Brush tool), else orbit"},
        {"orbit tool + left drag", "orbit the view"},
        {"right drag, Shift + left drag", "pan"},
        {"middle drag", "orbit"},
        {"wheel", "zoom"},
        {"Alt + wheel, [ and ]", "brush radius"},
        {"Ctrl + wheel", "clipping plane through the model"},
        {"F", "fit the view to the model"},
        {"G", "generate supports"},
        {"Up / Down", "layer up / down (after generating)"},
        {"L", "2D layer view (wheel zooms, drag pans, double-click fits)"},
        {"Ctrl+Z / Ctrl+Y", "undo / redo a stroke or a rotation"},
        {"Ctrl+O, Ctrl+S, Ctrl+Shift+S, Ctrl+E", "open, save Q (PLY), save project, export G-code"},
        {"Esc", "leave lay-flat picking"},
    };
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
      for (const auto& r : rows) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r[1]);
      }
      ImGui::EndTable();
    }
    ImGui::TextWrapped("Steps: open a model, paint the faces that must print cleanly (Q = 1, red), optimise the "
                       "orientation, generate supports, scrub the layers, export G-code.");
  }
  ImGui::End();
}

void App::draw_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  const bool model = doc_.has_model();
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) ask_file(kOpen);
    if (ImGui::BeginMenu("Open recent", !recent_.empty())) {
      for (const auto& r : recent_)
        if (ImGui::MenuItem(r.string().c_str())) guarded([&, r] { request_open(r); });
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save quality PLY...", "Ctrl+S", false, model))
      ask_file(kSaveQuality);
    if (ImGui::MenuItem("Save project...", "Ctrl+Shift+S", false, model))
      ask_file(kSaveProject);
    if (ImGui::MenuItem("Export G-code...", "Ctrl+E", false, doc_.preview() != nullptr))
      ask_file(kExportGcode);
    if (ImGui::MenuItem("Inject into another slicer's G-code...", nullptr, false, model))
      ask_file(kInjectTheirs);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request_quit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo stroke", "Ctrl+Z", false, doc_.can_undo())) doc_.undo();
    if (ImGui::MenuItem("Redo stroke", "Ctrl+Y", false, doc_.can_redo())) doc_.redo();
    if (ImGui::MenuItem("Reset to saliency", nullptr, false, model)) reset_to_saliency();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Supports")) {
    const bool idle = model && doc_.can_start();
    if (ImGui::MenuItem("Optimise orientation", nullptr, false, idle)) guarded([&] { optimise_from_ui(); });
    if (ImGui::MenuItem("Place on face...", nullptr, false, model)) tool_ = Tool::LayFlat;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("click the face of the model that should rest on the bed");
    ImGui::Separator();
    if (ImGui::MenuItem("Generate supports", "G", false, idle)) guarded([&] { generate(); });
    if (ImGui::MenuItem("Regenerate after each change", nullptr, auto_generate_)) auto_generate_ = !auto_generate_;
    if (ImGui::MenuItem("Cancel", nullptr, false, doc_.busy())) cancel_job();
    ImGui::Separator();
    if (ImGui::MenuItem("Layer up", "Up", false, doc_.preview() != nullptr)) step_layer(+1);
    if (ImGui::MenuItem("Layer down", "Down", false, doc_.preview() != nullptr)) step_layer(-1);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Fit view", "F")) fit_view();
    if (ImGui::MenuItem("2D layer view", "L", layer_view_)) show_layer_view(!layer_view_, overlays_);
    if (ImGui::MenuItem("Quality Q", nullptr, view_ == ViewMode::Quality)) set_view(ViewMode::Quality);
    if (ImGui::MenuItem("Saliency", nullptr, view_ == ViewMode::Saliency)) set_view(ViewMode::Saliency);
    if (ImGui::MenuItem("Needs support", nullptr, view_ == ViewMode::NeedsSupport)) set_view(ViewMode::NeedsSupport);
    if (ImGui::MenuItem("Plain", nullptr, view_ == ViewMode::Plain)) set_view(ViewMode::Plain);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Mouse and keys", "F1", help_open_)) help_open_ = !help_open_;
    ImGui::EndMenu();
  }
  const std::string right = fmt("%.0f fps", smoothed_fps_);
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16);
  ImGui::TextUnformatted(right.c_str());
  ImGui::EndMainMenuBar();
}

void App::draw_settings_section(const char* prefix) {
  Settings s = doc_.settings();
  // Two columns: the field, then the setting's name wrapped in what is left, so a long
  // name takes two lines in a narrow panel instead of running off its edge.
  if (!ImGui::BeginTable(prefix, 2, ImGuiTableFlags_SizingFixedFit)) return;
  ImGui::TableSetupColumn("field", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("0000000000000").x);
  ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch);
  for (const SettingInfo& i : settings_schema()) {
    if (i.key.rfind(prefix, 0) != 0) continue;
    const std::string label = "##" + i.key, text = i.get(s);
    std::string next;
    bool changed = false;
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::SetNextItemWidth(-FLT_MIN);
    switch (i.type) {
      case SettingType::Number: {
        double v = std::atof(text.c_str());
        ImGui::InputDouble(label.c_str(), &v, 0, 0, "%.4g");
        if (ImGui::IsItemDeactivatedAfterEdit()) next = fmt("%.10g", v), changed = true;
        break;
      }
      case SettingType::Integer: {
        int v = std::atoi(text.c_str());
        ImGui::InputInt(label.c_str(), &v, 0);
        if (ImGui::IsItemDeactivatedAfterEdit()) next = std::to_string(v), changed = true;
        break;
      }
      case SettingType::Boolean: {
        bool v = text == "true";
        if (ImGui::Checkbox(label.c_str(), &v)) next = v ? "true" : "false", changed = true;
        break;
      }
      case SettingType::Choice: {
        if (ImGui::BeginCombo(label.c_str(), text.c_str())) {
          for (const auto& c : i.choices)
            if (ImGui::Selectable(c.c_str(), c == text)) next = c, changed = true;
          ImGui::EndCombo();
        }
        break;
      }
      case SettingType::String: {
        std::string v = text;
        ImGui::InputText(label.c_str(), &v);
        if (ImGui::IsItemDeactivatedAfterEdit()) next = v, changed = true;
        break;
      }
      case SettingType::Vec3: {
        double v[3] = {0, 0, 0};
        std::sscanf(text.c_str(), "[%lf, %lf, %lf]", &v[0], &v[1], &v[2]);
        ImGui::InputScalarN(label.c_str(), ImGuiDataType_Double, v, 3, nullptr, nullptr, "%.3g");
        if (ImGui::IsItemDeactivatedAfterEdit())
          next = "[" + fmt("%.10g", v[0]) + "," + fmt("%.10g", v[1]) + "," + fmt("%.10g", v[2]) + "]", changed = true;
        break;
      }
    }
    tooltip(i);
    ImGui::TableSetColumnIndex(1);
    ImGui::TextWrapped("%s", label_of(i).c_str());
    tooltip(i);
    if (changed) guarded([&] { set_setting(i.key, next); });
  }
  ImGui::EndTable();
}

bool App::header(const char* name, bool default_open) {
  // A script's {"view": {"panel": [...]}} opens those sections and closes the others, once.
  if (!open_sections_.empty())
    ImGui::SetNextItemOpen(std::find(open_sections_.begin(), open_sections_.end(), name) != open_sections_.end());
  return ImGui::CollapsingHeader(name, default_open ? ImGuiTreeNodeFlags_DefaultOpen : 0);
}

bool App::tree(const char* name) {
  if (!open_sections_.empty())  // as header(): "support settings", "print settings"
    ImGui::SetNextItemOpen(std::find(open_sections_.begin(), open_sections_.end(), name) != open_sections_.end());
  return ImGui::TreeNode(name);
}

void App::draw_tools_panel() {
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(panel_w_), ImGui::GetIO().DisplaySize.y - top), ImGuiCond_Always);
  ImGui::Begin("Curvy Studio", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (panel_scroll_to_ >= 0) {
    ImGui::SetScrollY(float(panel_scroll_to_) * ImGui::GetScrollMaxY());
    panel_scroll_to_ = -1;
  }
  // Sliders and fields leave room for the longest short label beside them, whatever the
  // panel's width (and with the scrollbar a small window gives it).
  ImGui::PushItemWidth(-(ImGui::CalcTextSize("clipping plane").x + ImGui::GetStyle().ItemInnerSpacing.x + 2));
  if (!doc_.has_model()) {
    ImGui::TextWrapped("Open a model (File > Open, Ctrl+O) or drop a file onto the window.");
  } else {
    ImGui::TextWrapped("%s", doc_.model_path().filename().string().c_str());
    ImGui::Text("%zu faces, %zu vertices", doc_.placed_mesh().faces.size(), doc_.placed_mesh().vertices.size());
    draw_advice();
  }
  if (header("Display", true)) {
    int v = int(view_);
    const char* views[] = {"Quality Q", "Saliency", "Needs support", "Plain"};
    if (ImGui::Combo("view", &v, views, 4)) set_view(ViewMode(v));
    if (view_ == ViewMode::Saliency) {
      int sc = int(sal_scale_);
      const char* scales[] = {"linear", "gamma", "percentile"};
      if (ImGui::Combo("scale", &sc, scales, 3)) set_saliency_scale(SaliencyScale(sc), gamma_);
      if (sal_scale_ == SaliencyScale::Gamma && ImGui::SliderFloat("gamma", &gamma_, 0.1f, 2.0f, "%.2f"))
        colors_dirty_ = true;
    }
    ImGui::Checkbox("model", &show_model_);
    same_line_fits(toggle_w("supports"));
    ImGui::Checkbox("supports", &show_paths_);
    same_line_fits(toggle_w("object paths"));
    ImGui::Checkbox("object paths", &show_object_paths_);
    ImGui::Checkbox("cut the model at the layer", &clip_to_layer_);
    float cut = float(cut_);
    // Clamped also when a value is typed (Ctrl+click): beyond the range the model vanishes.
    if (ImGui::SliderFloat("clipping plane", &cut, 0.0f, 0.95f, cut > 0 ? "%.2f" : "off (Ctrl+wheel)",
                           ImGuiSliderFlags_AlwaysClamp))
      set_cut(cut);
  }
  if (header("Brush", true)) {
    int t = int(tool_);
    ImGui::RadioButton("orbit", &t, 0);
    same_line_fits(toggle_w("paint"));
    ImGui::RadioButton("paint", &t, 1);
    same_line_fits(toggle_w("erase"));
    ImGui::RadioButton("erase", &t, 2);
    same_line_fits(toggle_w("smooth"));
    ImGui::RadioButton("smooth", &t, 3);
    ImGui::RadioButton("fill by angle", &t, 4);
    same_line_fits(toggle_w("planar face"));
    ImGui::RadioButton("planar face", &t, 5);
    tool_ = Tool(t);
    if (tool_ == Tool::Fill) ImGui::SliderFloat("max angle", &fill_angle_deg_, 1.0f, 90.0f, "%.0f deg");
    ImGui::SliderFloat("radius (mm)", &radius_mm_, 0.2f, 50.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
    ImGui::SliderFloat("value Q", &value_, 0.0f, 1.0f, "%.2f");
    ImGui::SliderFloat("strength", &strength_, 0.05f, 1.0f, "%.2f");
    BrushOptions& b = doc_.brush_options();
    int shape = int(b.shape);
    ImGui::RadioButton("sphere", &shape, 0);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("paints every face within the radius of the cursor, hidden or not");
    same_line_fits(toggle_w("circle (visible faces)"));
    ImGui::RadioButton("circle (visible faces)", &shape, 1);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("paints the faces within the radius of the view ray that face the camera and are\n"
                        "not hidden behind other parts of the model (as PrusaSlicer's circle brush)");
    b.shape = BrushShape(shape);
    ImGui::Checkbox("on overhangs only", &b.overhangs_only);
    same_line_fits(toggle_w("refine coarse faces"));
    ImGui::Checkbox("refine coarse faces", &b.refine);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("split long triangles under the brush's rim to radius/3, so a stroke on a CAD face\n"
                        "changes Q there only (the mesh stays closed; undo removes the new faces)");
    if (ImGui::Button("Undo")) doc_.undo();
    same_line_fits(button_w("Redo"));
    if (ImGui::Button("Redo")) doc_.redo();
    same_line_fits(button_w("Reset to saliency"));
    if (ImGui::Button("Reset to saliency")) reset_to_saliency();
    ImGui::TextDisabled(tool_ == Tool::Fill || tool_ == Tool::Planar ? "click a face to fill it with the value"
                                                                      : "left drag paints, Alt+wheel: radius");
  }
  orientation_open_ = header("Orientation");  // the ω preview's ghost shows while it is open
  if (orientation_open_) draw_orientation_section();
  if (header("Model")) draw_settings_section("model.");
  if (header("Supports", true)) {
    ImGui::BeginDisabled(!doc_.has_model() || !doc_.can_start(JobKind::Generate));
    if (ImGui::Button("Generate supports (G)", ImVec2(-1, 0))) guarded([&] { generate(); });
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip(doc_.has_model() ? "slice the model with supports (support.mode, curvy by default);\n"
                                           "the result shows in the 3D view and under Layers and stats"
                                         : "open a model first (File > Open, Ctrl+O)");
    ImGui::EndDisabled();
    const SupportPreview* pv = doc_.preview();
    ImGui::BeginDisabled(!pv || !pv->gcode);
    if (ImGui::Button("Export G-code... (Ctrl+E)", ImVec2(-1, 0)))
      ask_file(kExportGcode);
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip(pv && pv->gcode ? "write the generated G-code to a file"
                                        : "generate supports first; the G-code is written when it finishes");
    ImGui::EndDisabled();
    ImGui::BeginDisabled(!doc_.has_model() || !doc_.can_start(JobKind::Inject));
    if (ImGui::Button("Inject into slicer G-code...", ImVec2(-1, 0))) ask_file(kInjectTheirs);
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("add these supports to G-code from PrusaSlicer, OrcaSlicer, SuperSlicer or Cura\n"
                        "(sliced there with supports off): your slicer's profile, Curvy's supports");
    ImGui::EndDisabled();
    ImGui::Checkbox("regenerate after each change", &auto_generate_);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("generate again by itself half a second after a stroke or a setting changes\n"
                        "(after a stroke only the support pattern is recomputed)");
    if (!exported_.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.5f, 0.9f, 0.5f, 1));
      ImGui::TextWrapped("%s", exported_.c_str());
      ImGui::PopStyleColor();
    }
    if (tree("support settings")) {
      draw_settings_section("support.");
      ImGui::TreePop();
    }
    if (tree("print settings")) {
      draw_settings_section("print.layer_height");
      draw_settings_section("print.first_layer_height");
      ImGui::TreePop();
    }
  }
  draw_layers_and_stats();
  if (header("Log")) {
    const auto& log = doc_.log();
    for (size_t k = log.size() > 40 ? log.size() - 40 : 0; k < log.size(); ++k) ImGui::TextWrapped("%s", log[k].c_str());
  }
  if (doc_.preview()) open_sections_.clear();  // "Layers and stats" shows only with a preview
  ImGui::PopItemWidth();
  panel_metrics_ = {panel_w_, ImGui::GetScrollMaxX(), ImGui::GetScrollMaxY(), ImGui::GetScrollY()};
  ImGui::End();
}

void App::draw_orientation_section() {
  const bool model = doc_.has_model();
  // Manual rotation: model.rotate_deg, applied when a slider is let go (one undo step).
  const std::array<double, 3> now = doc_.settings().model.rotate_deg;
  std::array<float, 3>& edit = rot_edit_;
  if (!rot_editing_) edit = {float(now[0]), float(now[1]), float(now[2])};
  ImGui::BeginDisabled(!model);
  ImGui::TextUnformatted("rotation (deg, X then Y then Z)");
  const char* names[3] = {"X##rot", "Y##rot", "Z##rot"};
  bool released = false, active = false;
  for (int a = 0; a < 3; ++a) {
    ImGui::SetNextItemWidth(-30);
    ImGui::SliderFloat(names[a], &edit[size_t(a)], -180.0f, 180.0f, "%.1f");
    active = active || ImGui::IsItemActive();
    released = released || ImGui::IsItemDeactivatedAfterEdit();
  }
  rot_editing_ = active;
  if (released) guarded([&] { rotate({double(edit[0]), double(edit[1]), double(edit[2])}); });
  if (ImGui::Button(tool_ == Tool::LayFlat ? "Click a face (Esc: cancel)" : "Place on face..."))
    tool_ = tool_ == Tool::LayFlat ? Tool::Orbit : Tool::LayFlat;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Place on face: then click the face that should rest on the bed.\n"
                      "Near a flat side of the part's hull it snaps onto that side's stable pose.");
  ImGui::SameLine();
  if (ImGui::Button("Reset")) guarded([&] { rotate({0, 0, 0}); });
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!model || !doc_.can_start());
  if (ImGui::Button("Optimise orientation")) guarded([&] { optimise_from_ui(); });
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Lists the best stable poses and takes the first; click another to take it.\n"
                      "orient.objective=paper: the paper's eq. 1-2 optimum alone.");
  ImGui::EndDisabled();
  draw_orient_candidates();
  if (doc_.orient_cost_before() >= 0)
    ImGui::Text("cost %.4g -> %.4g", doc_.orient_cost_before(), doc_.orient_cost_after());
  ImGui::Separator();
  draw_settings_section("orient.");
  // ω live preview: the optimum for the slider's ω, computed on the worker once the slider rests.
  ImGui::SetNextItemWidth(-100);
  if (ImGui::SliderFloat("omega (live)", &omega_ui_, 0.0f, 1.0f, "%.2f")) omega_changed_ = ImGui::GetTime();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("0: least support area, 1: keep support off high-quality (red) surfaces.\n"
                      "The optimum for this omega is computed as you move the slider.");
  if (const auto& pv = doc_.orient_preview()) {
    ImGui::Text("omega %.2f: cost %.4g -> %.4g", pv->omega, pv->before, pv->after);
    ImGui::Text("rotation %.0f, %.0f, %.0f deg", pv->rotate_deg[0], pv->rotate_deg[1], pv->rotate_deg[2]);
    ImGui::Checkbox("show it as a ghost (blue)", &ghost_on_);
    ImGui::BeginDisabled(!model || !doc_.can_start());
    if (ImGui::Button("Apply this orientation")) guarded([&] { doc_.apply_orient_preview(); });
    ImGui::EndDisabled();
  } else if (doc_.status().kind == JobKind::OrientPreview) {
    ImGui::TextDisabled("finding the optimum for omega %.2f ...", omega_ui_);
  }
}

void App::draw_stats_table(const SupportPreview& p) {
  const char* name = p.mode == SupportMode::Zigzag ? "zigzag" : "curvy";
  if (!p.stats.ready) {
    ImGui::TextDisabled("writing the G-code and the figures ...");
    return;
  }
  // Fixed shares of the panel's width, whatever the contents: the labels wrap in theirs.
  if (!ImGui::BeginTable("stats", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) return;
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch, 2.0f);
  ImGui::TableSetupColumn(name, ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableSetupColumn("zigzag", ImGuiTableColumnFlags_WidthStretch, 1.0f);  // the baseline
  ImGui::TableHeadersRow();
  auto row = [&](const char* label, const char* tip, const char* f, double a, double b) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextWrapped("%s", label);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
    ImGui::TableSetColumnIndex(1);
    ImGui::Text(f, a);
    ImGui::TableSetColumnIndex(2);
    if (p.baseline.ready) ImGui::Text(f, b);
    else ImGui::TextDisabled("...");  // the baseline's zigzag is still being made
  };
  const PatternStats &c = p.stats, &z = p.baseline;
  row("support (m)", "filament for the support and its interface, metres", "%.2f",
      c.print.support_filament_mm / 1000, z.print.support_filament_mm / 1000);
  row("support (g)", "the same in grams (filament diameter and density)", "%.1f", c.print.support_filament_g,
      z.print.support_filament_g);
  row("total (g)", "all filament of the print", "%.1f", c.print.total_filament_g, z.print.total_filament_g);
  row("time (min)", "the G-code's own print time estimate", "%.0f", c.print.print_time_s / 60,
      z.print.print_time_s / 60);
  row("support time (min)", "the support's part of the estimate: its extrusion and the travel into each path", "%.0f",
      c.print.support_time_s / 60, z.print.support_time_s / 60);
  row("paths per layer", "support paths per support layer; each one costs a travel move", "%.1f",
      c.paths.paths_per_layer(), z.paths.paths_per_layer());
  row("mean path (mm)", "mean length of a support path", "%.1f", c.paths.mean_path_mm(), z.paths.mean_path_mm());
  row("in stubs (%)", "share of the support length in paths shorter than 3 mm (free-standing fins)", "%.1f",
      100 * c.paths.short_fraction(), 100 * z.paths.short_fraction());
  row("contact (mm²)", "support bead area the object rests on (support paths in E^i, times their width)", "%.0f",
      c.contact.contact_area_mm2, z.contact.contact_area_mm2);
  row("on Q>0.5 (mm²)", "the part of the contact under surfaces painted high quality (Q > 0.5)", "%.0f",
      c.contact.high_q_area_mm2, z.contact.high_q_area_mm2);
  ImGui::EndTable();
}

std::string App::supports_status() const {
  if (!doc_.preview() || !doc_.preview_stale()) return "";
  return auto_generate_ ? "regenerating after the change ..." : "changed since generated: press Generate";
}

void App::draw_layers_and_stats() {
  const SupportPreview* p = doc_.preview();
  if (!p || p->layers.empty()) return;
  if (header("Layers and stats", true)) {
    const std::string status = supports_status();
    if (!status.empty() && auto_generate_) ImGui::TextDisabled("%s", status.c_str());
    else if (!status.empty()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", status.c_str());
    const int top = int(p->layers.size()) - 1;
    int l = layer_ < 0 ? top : layer_;
    ImGui::SetNextItemWidth(-60);
    if (ImGui::SliderInt("layer", &l, 0, top)) {
      layer_ = l == top ? -1 : l;
      layer_changed_ = ImGui::GetTime();
    }
    ImGui::Text("z = %.2f mm (Up/Down keys)", p->layers[size_t(l)].z_mm);
    const char* lv = layer_view_ ? "hide 2D (L)" : "2D view (L)";
    same_line_fits(button_w(lv));
    if (ImGui::SmallButton(lv)) show_layer_view(!layer_view_, overlays_);
    draw_stats_table(*p);
    ImGui::TextWrapped("paths shown after %.2f s, G-code after %.1f s, all done in %.1f s", p->view_seconds,
                       p->gcode_seconds, p->seconds);
  }
}

void App::draw_legend() {
  if (!doc_.has_model() || view_ == ViewMode::Plain) return;
  const ImVec2 size(230, view_ == ViewMode::NeedsSupport ? 50 : 74);
  const ImVec2 disp = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(disp.x - size.x - 10, disp.y - size.y - 10), ImGuiCond_Always);
  ImGui::SetNextWindowSize(size, ImGuiCond_Always);
  ImGui::Begin("Legend", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoInputs);
  if (view_ == ViewMode::NeedsSupport) {
    ImGui::TextColored(ImVec4(0.94f, 0.51f, 0.16f, 1), "orange: needs support");
    ImGui::Text("overhang angle %.0f deg", doc_.settings().support.overhang_angle_deg);
  } else {
    const char* scale[] = {"linear", "gamma", "percentile"};
    if (view_ == ViewMode::Quality) ImGui::TextUnformatted("quality Q");
    else ImGui::Text("saliency (%s)", scale[int(sal_scale_)]);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const float w = size.x - 16, h = 14;
    for (int k = 0; k < 4; ++k) {
      const Rgb a = ramp(float(k) / 4), b = ramp(float(k + 1) / 4);
      const ImU32 ca = IM_COL32(a[0], a[1], a[2], 255), cb = IM_COL32(b[0], b[1], b[2], 255);
      dl->AddRectFilledMultiColor(ImVec2(p0.x + w * float(k) / 4, p0.y), ImVec2(p0.x + w * float(k + 1) / 4, p0.y + h),
                                  ca, cb, cb, ca);
    }
    ImGui::Dummy(ImVec2(w, h));
    ImGui::TextUnformatted("0");
    ImGui::SameLine(w / 2 - 4);
    ImGui::TextUnformatted("0.5");
    ImGui::SameLine(w - 4);
    ImGui::TextUnformatted("1");
  }
  ImGui::End();
}

void App::draw_job_window() {
  if (!doc_.busy()) return;
  const JobStatus s = doc_.status();
  const ImVec2 disp = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(disp.x * 0.5f + float(panel_w_) / 2, disp.y - 90), ImGuiCond_Always, ImVec2(0.5f, 0));
  ImGui::SetNextWindowSize(ImVec2(420, 0), ImGuiCond_Always);
  ImGui::Begin("Working", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::Text("%s: %s (%.1f s)", job_name(s.kind), s.stage.c_str(), s.seconds);
  ImGui::ProgressBar(float(s.fraction), ImVec2(-80, 0));
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) cancel_job();
  ImGui::End();
}

void App::draw_restore_dialog() {
  if (!offer_restore_) return;
  ImGui::OpenPopup("Restore unsaved work?");
  if (ImGui::BeginPopupModal("Restore unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("Curvy Studio did not close cleanly last time.");
    ImGui::Text("Its autosave: %s", autosave_.string().c_str());
    if (ImGui::Button("Restore", ImVec2(120, 0))) {
      ImGui::CloseCurrentPopup();
      guarded([&] { answer_restore(true); });
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(120, 0))) {
      ImGui::CloseCurrentPopup();
      guarded([&] { answer_restore(false); });
    }
    ImGui::EndPopup();
  }
}

void App::draw_dialogs() {
  draw_help();
  draw_notice();
  draw_restore_dialog();
  draw_unsaved_dialog();
  fs::path chosen;
  if (dialog_.draw(chosen)) {
    guarded([&] {
      switch (dialog_.purpose) {
        case kOpen: request_open(chosen); break;
        case kSaveQuality: save_quality(chosen); break;
        case kSaveProject:
          save_project(chosen);
          if (save_then_continue_) continue_pending();  // saved: go on with the quit or open
          break;
        case kExportGcode: export_gcode(chosen); break;
        case kInjectTheirs:
          inject_theirs_ = chosen;
          ask_file(kInjectOut);
          break;
        case kInjectOut: inject_gcode(inject_theirs_, chosen); break;
        default: break;
      }
    });
  } else if (save_then_continue_ && !dialog_.visible()) {
    save_then_continue_ = false;  // the save dialog was closed: the quit or open is off
    pending_ = PendingAction::None;
  }
  if (error_popup_) {
    ImGui::OpenPopup("Error");
    error_popup_ = false;
  }
  ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(500);
    ImGui::TextUnformatted(error_.c_str());
    ImGui::PopTextWrapPos();
    error_shown_ = true;
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER) || dismiss_error_) {
      ImGui::CloseCurrentPopup();
      error_shown_ = false;
    }
    dismiss_error_ = false;
    ImGui::EndPopup();
  } else {
    error_shown_ = false;
  }
}

}  // namespace curvy::studio
