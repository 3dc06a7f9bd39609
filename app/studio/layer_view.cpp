// The 2D layer view: the current layer in the plane, drawn with ImGui's draw
// list, with the curvy pattern's own quantities as overlays (the paper's Fig. 5,
// 8, 9, as `curvy slice --debug-layers` draws them in toolpath/debug_pictures):
// the regions S, T, C, E, O, the density field D, the bidirectional field B as
// glyphs, the streamlines and the connectors. Regions and paths come with every
// generation; the fields and lines of the layer shown are computed on the worker
// (Document::start_layer_view) once the layer slider rests. The picture is drawn
// into an off-screen texture (FBO) once per change (layer, overlays, zoom/pan, a
// new result, the window's size) and shown as one textured quad per frame.
#include <epoxy/gl.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>

#include "app.hpp"
#include "curvy/core/error.hpp"

namespace curvy::studio {

namespace {

struct Frame {  // mm -> screen pixels (y up in mm, down on screen)
  ImVec2 origin;
  double scale = 1, x0 = 0, y1 = 0;
  ImVec2 operator()(const Vec2d& p) const {
    return ImVec2(origin.x + float((p.x - x0) * scale), origin.y + float((y1 - p.y) * scale));
  }
};

struct Box {
  Vec2d min{1e300, 1e300}, max{-1e300, -1e300};
  void add(const Vec2d& p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y)};
  }
  bool empty() const { return min.x > max.x; }
};

ImU32 rgba(int r, int g, int b, int a = 255) { return IM_COL32(r, g, b, a); }

void draw_rings(ImDrawList* dl, const Frame& f, const geo::ExPolygons& es, ImU32 col, float thick) {
  std::vector<ImVec2> pts;
  auto ring = [&](const geo::Path& r) {
    if (r.size() < 2) return;
    pts.clear();
    for (const geo::Point& p : r) pts.push_back(f(geo::to_vec(p)));
    dl->AddPolyline(pts.data(), int(pts.size()), col, ImDrawFlags_Closed, thick);
  };
  for (const geo::ExPolygon& e : es) {
    ring(e.contour);
    for (const geo::Path& h : e.holes) ring(h);
  }
}

void draw_polyline(ImDrawList* dl, const Frame& f, const std::vector<Vec2d>& line, ImU32 col, float thick) {
  if (line.size() < 2) return;
  std::vector<ImVec2> pts;
  pts.reserve(line.size());
  for (const Vec2d& p : line) pts.push_back(f(p));
  dl->AddPolyline(pts.data(), int(pts.size()), col, 0, thick);
}

void draw_paths(ImDrawList* dl, const Frame& f, const LayerPaths& l, ImU32 col, float thick) {
  for (const PathSegment& s : l.segments) dl->AddLine(f(s.a), f(s.b), col, thick);
}

}  // namespace

void App::draw_layer_view() {
  if (!layer_view_) return;
  const ImVec2 disp = ImGui::GetIO().DisplaySize;
  const float w = std::min(560.0f, disp.x - float(panel_w_) - 20), h = std::min(600.0f, disp.y - 40);
  ImGui::SetNextWindowPos(ImVec2(disp.x - w - 10, ImGui::GetFrameHeight() + 8), ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Appearing);
  bool open = true;
  // No window background under the picture: in software OpenGL every blended pixel costs,
  // so the background is drawn around the picture only (channel 0, below the widgets).
  if (!ImGui::Begin("2D layer view", &open,
                    ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBackground)) {
    ImGui::End();
    layer_view_ = open;
    return;
  }
  layer_view_ = open;
  ImDrawList* wdl = ImGui::GetWindowDrawList();
  const ImVec2 wp = ImGui::GetWindowPos(), ws = ImGui::GetWindowSize();
  const ImVec2 we(wp.x + ws.x, wp.y + ws.y);
  const ImU32 bg = ImGui::GetColorU32(ImGuiCol_WindowBg);
  wdl->ChannelsSplit(2);
  wdl->ChannelsSetCurrent(1);
  auto end_window = [&](const ImVec2* img0, const ImVec2* img1) {
    wdl->ChannelsSetCurrent(0);
    if (!img0) {
      wdl->AddRectFilled(wp, we, bg);
    } else {
      wdl->AddRectFilled(wp, ImVec2(we.x, img0->y), bg);                        // above
      wdl->AddRectFilled(ImVec2(wp.x, img1->y), we, bg);                        // below
      wdl->AddRectFilled(ImVec2(wp.x, img0->y), ImVec2(img0->x, img1->y), bg);  // left
      wdl->AddRectFilled(ImVec2(img1->x, img0->y), ImVec2(we.x, img1->y), bg);  // right
    }
    wdl->ChannelsMerge();
    ImGui::End();
  };
  const SupportPreview* p = doc_.preview();
  if (!p || p->layers.empty()) {
    ImGui::TextWrapped("Generate supports (G) to see the layers.");
    end_window(nullptr, nullptr);
    return;
  }
  const int top = int(p->layers.size()) - 1;
  const int l = std::clamp(layer_ < 0 ? top : layer_, 0, top);
  LayerOverlays& o = overlays_;
  auto check = [](const char* label, bool* v, const char* tip, bool same_line = true) {
    ImGui::Checkbox(label, v);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
    if (same_line) ImGui::SameLine();
  };
  check("S", &o.S, "S: the support polygons of this layer (green)");
  check("T", &o.T, "T: the object layer above that the support carries (blue)");
  check("C", &o.C, "C = S \\ T: support not under the object above (yellow)");
  check("E", &o.E, "E = T within S: where the support touches the object above (magenta)");
  check("O", &o.O, "O: the curvy pattern's outer region (orange)");
  check("D", &o.D, "D: the density field, white 0 .. red 1");
  check("B", &o.B, "B: the bidirectional field, as line glyphs", false);
  check("streamlines", &o.lines, "the streamlines as placed, blue first .. yellow last");
  check("connectors", &o.connectors, "the connectors joining the streamlines (red)");
  check("toolpaths", &o.paths, "the support's toolpaths (green) and the object's (grey)");
  if (ImGui::SmallButton("fit")) {
    lv_zoom_ = 1;
    lv_pan_ = {0, 0};
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Fit the layer to the view (or double-click it).\nWheel: zoom, drag: pan.");
  const CurvyLayerDebug* d = doc_.layer_debug();
  if (d && int(d->index) != l) d = nullptr;
  const SupportLayer* regions =
      p->regions && size_t(l) < p->regions->support.layers.size() ? &p->regions->support.layers[size_t(l)] : nullptr;
  ImGui::Text("layer %d, z = %.2f mm", l, p->layers[size_t(l)].z_mm);
  const char* status = doc_.status().kind == JobKind::LayerView ? "computing the fields ..."
                       : !d && p->mode == SupportMode::Curvy && regions && !regions->S.empty() ? "fields: rest the slider"
                       : !regions || regions->S.empty() ? "no support on this layer" : nullptr;
  if (status) {  // on the same line; without it the picture starts on the next line, full width
    ImGui::SameLine();
    ImGui::TextDisabled("%s", status);
  }

  const ImVec2 c0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (avail.x < 20 || avail.y < 20) {
    end_window(nullptr, nullptr);
    return;
  }
  // Zoom about the mouse with the wheel, pan by dragging, double-click fits.
  ImGui::InvisibleButton("##layer image", avail,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0) {
      const double z = std::clamp(lv_zoom_ * std::pow(1.2, double(io.MouseWheel)), 1.0, 64.0);
      const Vec2d c{avail.x / 2.0, avail.y / 2.0}, m{io.MousePos.x - c0.x, io.MousePos.y - c0.y};
      const Vec2d a = c + (m - c - lv_pan_) * (1.0 / lv_zoom_);  // the point under the mouse, fitted
      lv_pan_ = m - c - (a - c) * z;
      lv_zoom_ = z;
      if (z == 1.0) lv_pan_ = {0, 0};
    }
    if (ImGui::IsMouseDoubleClicked(0)) {
      lv_zoom_ = 1;
      lv_pan_ = {0, 0};
    }
  }
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0))
    lv_pan_ = lv_pan_ + Vec2d{io.MouseDelta.x, io.MouseDelta.y};
  // The picture is drawn into a texture only when something in it changes; a frame costs one quad.
  const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
  const LayerImageKey key{p, p->id, l, o, d, regions, int(avail.x), int(avail.y), int(avail.x * sx),
                          int(avail.y * sy), lv_zoom_, lv_pan_.x, lv_pan_.y};
  if (!(key == lv_key_)) {
    render_layer_image(*p, l, d, regions, avail, ImVec2(sx, sy));
    lv_key_ = key;
    ++lv_renders_;
  }
  const ImVec2 c1(c0.x + avail.x, c0.y + avail.y);
  wdl->AddImage(reinterpret_cast<ImTextureID>(intptr_t(lv_tex_)), c0, c1, ImVec2(0, 1), ImVec2(1, 0));
  end_window(&c0, &c1);
}

void App::render_layer_image(const SupportPreview& pv, int l, const CurvyLayerDebug* d, const SupportLayer* regions,
                             ImVec2 size, ImVec2 fb_scale) {
  const SupportPreview* p = &pv;
  const LayerOverlays& o = overlays_;
  if (!lv_list_) lv_list_ = std::make_unique<ImDrawList>(ImGui::GetDrawListSharedData());
  ImDrawList* dl = lv_list_.get();
  dl->_ResetForNewFrame();
  // Drawn once per change, so with anti-aliasing; a vertex offset lifts the 64k-vertex limit.
  dl->Flags = ImDrawListFlags_AntiAliasedLines | ImDrawListFlags_AntiAliasedLinesUseTex |
              ImDrawListFlags_AntiAliasedFill | ImDrawListFlags_AllowVtxOffset;
  dl->PushTextureID(ImGui::GetIO().Fonts->TexID);
  const ImVec2 c0(0, 0), avail = size;
  dl->PushClipRect(c0, avail);

  // The extent: the object's and the support's paths of this layer, and S.
  Box box;
  auto grow = [&](const LayerPaths& lp) {
    for (const PathSegment& s : lp.segments) {
      box.add(s.a);
      box.add(s.b);
    }
  };
  grow(p->layers[size_t(l)]);
  if (p->object_layers && size_t(l) < p->object_layers->size()) grow((*p->object_layers)[size_t(l)]);
  if (regions)
    for (const geo::ExPolygon& e : regions->S)
      for (const geo::Point& q : e.contour) box.add(geo::to_vec(q));
  dl->AddRectFilled(c0, avail, rgba(28, 29, 33));
  if (!box.empty()) {
    const double bw = std::max(1.0, box.max.x - box.min.x), bh = std::max(1.0, box.max.y - box.min.y);
    // Fitted, then zoomed about the centre and panned (pixels).
    Frame f;
    const double fit = std::min((avail.x - 16) / bw, (avail.y - 16) / bh);
    f.scale = fit * lv_zoom_;
    f.x0 = box.min.x;
    f.y1 = box.max.y;
    const double ox = (avail.x - bw * fit) / 2, oy = (avail.y - bh * fit) / 2;
    const double cx = avail.x / 2.0, cy = avail.y / 2.0;
    f.origin = ImVec2(float(cx + (ox - cx) * lv_zoom_ + lv_pan_.x), float(cy + (oy - cy) * lv_zoom_ + lv_pan_.y));
    // D^i in blocks of about 4 px, white (0) to red (1), and B^i as line glyphs about every
    // 14 px, where S^i is; both in mm, cached while the fields and the block sizes stay.
    const int d_step = d ? std::max(1, int(std::ceil(4.0 / (d->grid.cell * f.scale)))) : 0;
    const int b_step = d ? std::max(1, int(std::ceil(14.0 / (d->grid.cell * f.scale)))) : 0;
    LayerViewCache& cache = lv_cache_;
    if (d && d->grid.nx > 0 && (cache.debug != d || cache.d_step != d_step || cache.b_step != b_step)) {
      cache = LayerViewCache{d, d_step, b_step, {}, {}};
      for (int iy = 0; iy < d->grid.ny; iy += d_step)
        for (int ix = 0; ix < d->grid.nx; ix += d_step) {
          const Vec2d c = d->grid.center(ix, iy);
          if (!geo::contains(d->S, geo::to_point(c))) continue;
          const float v = std::clamp(d->D[d->grid.index(ix, iy)], 0.0f, 1.0f);
          const int gb = int(235 * (1 - v)) + 20;
          cache.cells.push_back({c, rgba(255, gb, gb)});
        }
      const double len = 0.4 * b_step * d->grid.cell;
      for (int iy = b_step / 2; iy < d->grid.ny; iy += b_step)
        for (int ix = b_step / 2; ix < d->grid.nx; ix += b_step) {
          const Vec2d c = d->grid.center(ix, iy);
          if (!geo::contains(d->S, geo::to_point(c))) continue;
          const double a = d->angle[d->grid.index(ix, iy)];
          const Vec2d u{std::cos(a) * len, std::sin(a) * len};
          cache.glyphs.push_back({c - u, c + u});
        }
    }
    const bool cached = d && cache.debug == d;
    if (cached && o.D) {
      const float half = float(0.5 * d->grid.cell * d_step * f.scale);
      for (const auto& [c, col] : cache.cells) {
        const ImVec2 s = f(c);
        dl->AddRectFilled(ImVec2(s.x - half, s.y - half), ImVec2(s.x + half, s.y + half), col);
      }
    }
    if (o.paths && p->object_layers && size_t(l) < p->object_layers->size())
      draw_paths(dl, f, (*p->object_layers)[size_t(l)], rgba(120, 120, 130, 160), 1.0f);
    if (o.paths) draw_paths(dl, f, p->layers[size_t(l)], rgba(60, 200, 80), 1.5f);
    if (regions) {
      if (o.S) draw_rings(dl, f, regions->S, rgba(80, 220, 120), 2.0f);
      if (o.T) draw_rings(dl, f, regions->T_above, rgba(90, 140, 255), 1.5f);
      if (o.C) draw_rings(dl, f, regions->C, rgba(230, 200, 60), 1.5f);
      if (o.E) draw_rings(dl, f, regions->E, rgba(240, 90, 200), 1.5f);
    }
    if (d && o.O) draw_rings(dl, f, d->O, rgba(255, 150, 40), 1.5f);
    if (cached && o.B)
      for (const auto& [a, b] : cache.glyphs) dl->AddLine(f(a), f(b), rgba(40, 40, 40), 1.5f);
    if (d && o.lines) {
      int last = 1;
      for (const Streamline& sl : d->lines) last = std::max(last, sl.order);
      for (const Streamline& sl : d->lines) {
        const float t = float(sl.order) / float(last);  // blue first -> yellow last
        draw_polyline(dl, f, sl.pts, rgba(int(40 + 215 * t), int(90 + 140 * t), int(255 - 215 * t)), 1.2f);
      }
    }
    if (d && o.connectors)
      for (const auto& c : d->connectors) draw_polyline(dl, f, c, rgba(255, 50, 50), 2.0f);
    // Scale bar: 10 mm.
    const ImVec2 b0(c0.x + 12, c0.y + avail.y - 14);
    dl->AddLine(b0, ImVec2(b0.x + float(10 * f.scale), b0.y), rgba(230, 230, 230), 2.0f);
    dl->AddText(ImVec2(b0.x, b0.y - 16), rgba(230, 230, 230), "10 mm");
  }
  dl->PopClipRect();

  // Into the texture: ImGui's own OpenGL renderer on this one draw list, into an FBO.
  const int tw = std::max(1, int(size.x * fb_scale.x)), th = std::max(1, int(size.y * fb_scale.y));
  if (!lv_fbo_) {
    glGenFramebuffers(1, &lv_fbo_);
    glGenTextures(1, &lv_tex_);
  }
  GLint prev_fbo = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, lv_fbo_);
  if (tw != lv_tex_w_ || th != lv_tex_h_) {
    GLint prev_tex = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
    glBindTexture(GL_TEXTURE_2D, lv_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tw, th, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // one texel per pixel
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, lv_tex_, 0);
    glBindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
      throw Error(ErrorKind::Internal, "studio: the 2D layer view's framebuffer is incomplete");
    }
    lv_tex_w_ = tw;
    lv_tex_h_ = th;
  }
  GLint vp[4];
  glGetIntegerv(GL_VIEWPORT, vp);
  const GLboolean scissor = glIsEnabled(GL_SCISSOR_TEST);
  glDisable(GL_SCISSOR_TEST);  // the clear covers the whole texture
  glViewport(0, 0, tw, th);
  glClearColor(28 / 255.0f, 29 / 255.0f, 33 / 255.0f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  ImDrawList* lists[] = {dl};
  ImDrawData data;
  data.Valid = true;
  data.CmdLists = lists;
  data.CmdListsCount = 1;
  data.TotalVtxCount = dl->VtxBuffer.Size;
  data.TotalIdxCount = dl->IdxBuffer.Size;
  data.DisplayPos = ImVec2(0, 0);
  data.DisplaySize = size;
  data.FramebufferScale = fb_scale;
  ImGui_ImplOpenGL3_RenderDrawData(&data);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  glViewport(vp[0], vp[1], vp[2], vp[3]);
  if (scissor) glEnable(GL_SCISSOR_TEST);
}

void App::release_layer_image() {
  if (lv_fbo_) {
    glDeleteFramebuffers(1, &lv_fbo_);
    glDeleteTextures(1, &lv_tex_);
  }
  lv_fbo_ = lv_tex_ = 0;
  lv_tex_w_ = lv_tex_h_ = 0;
  lv_list_.reset();
  lv_key_ = LayerImageKey{};
}

void App::request_layer_view() {
  const SupportPreview* p = doc_.preview();
  if (!layer_view_ || !p || p->layers.empty() || p->mode != SupportMode::Curvy) return;
  const int top = int(p->layers.size()) - 1;
  const int l = std::clamp(layer_ < 0 ? top : layer_, 0, top);
  if (layer_view_preview_ == p->id && layer_view_layer_ == l) return;
  if (!p->stats.ready || !doc_.can_start()) return;  // after the generation's G-code and figures
  const auto& layers = p->regions ? p->regions->support.layers : std::vector<SupportLayer>{};
  layer_view_preview_ = p->id;
  layer_view_layer_ = l;
  if (size_t(l) >= layers.size() || layers[size_t(l)].S.empty()) return;  // nothing to compute
  doc_.start_layer_view(size_t(l));
}

bool App::layer_view_pending() const {
  const SupportPreview* p = doc_.preview();
  if (!layer_view_ || !p || p->layers.empty() || p->mode != SupportMode::Curvy) return false;
  if (doc_.status().kind == JobKind::LayerView) return true;
  const int top = int(p->layers.size()) - 1;
  const int l = std::clamp(layer_ < 0 ? top : layer_, 0, top);
  return layer_view_preview_ != p->id || layer_view_layer_ != l;
}

void App::show_layer_view(bool on, const LayerOverlays& overlays) {
  layer_view_ = on;
  overlays_ = overlays;
  layer_changed_ = 0;  // ask at once
}

}  // namespace curvy::studio
