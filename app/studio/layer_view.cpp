// The 2D layer view: the current layer in the plane, drawn with ImGui's draw
// list, with the curvy pattern's own quantities as overlays (the paper's Fig. 5,
// 8, 9, as `curvy slice --debug-layers` draws them in toolpath/debug_pictures):
// the regions S, T, C, E, O, the density field D, the bidirectional field B as
// glyphs, the streamlines and the connectors. Regions and paths come with every
// generation; the fields and lines of the layer shown are computed on the worker
// (Document::start_layer_view) once the layer slider rests.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app.hpp"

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
  const float w = std::min(560.0f, disp.x - float(kPanelWidth) - 20), h = std::min(600.0f, disp.y - 40);
  ImGui::SetNextWindowPos(ImVec2(disp.x - w - 10, ImGui::GetFrameHeight() + 8), ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Appearing);
  bool open = true;
  if (!ImGui::Begin("2D layer view", &open)) {
    ImGui::End();
    layer_view_ = open;
    return;
  }
  layer_view_ = open;
  const SupportPreview* p = doc_.preview();
  if (!p || p->layers.empty()) {
    ImGui::TextWrapped("Generate supports (G) to see the layers.");
    ImGui::End();
    return;
  }
  const int top = int(p->layers.size()) - 1;
  const int l = std::clamp(layer_ < 0 ? top : layer_, 0, top);
  LayerOverlays& o = overlays_;
  ImGui::Checkbox("S", &o.S);
  ImGui::SameLine();
  ImGui::Checkbox("T", &o.T);
  ImGui::SameLine();
  ImGui::Checkbox("C", &o.C);
  ImGui::SameLine();
  ImGui::Checkbox("E", &o.E);
  ImGui::SameLine();
  ImGui::Checkbox("O", &o.O);
  ImGui::SameLine();
  ImGui::Checkbox("D", &o.D);
  ImGui::SameLine();
  ImGui::Checkbox("B", &o.B);
  ImGui::Checkbox("streamlines", &o.lines);
  ImGui::SameLine();
  ImGui::Checkbox("connectors", &o.connectors);
  ImGui::SameLine();
  ImGui::Checkbox("toolpaths", &o.paths);
  const CurvyLayerDebug* d = doc_.layer_debug();
  if (d && int(d->index) != l) d = nullptr;
  const SupportLayer* regions =
      p->regions && size_t(l) < p->regions->support.layers.size() ? &p->regions->support.layers[size_t(l)] : nullptr;
  ImGui::Text("layer %d, z = %.2f mm", l, p->layers[size_t(l)].z_mm);
  ImGui::SameLine();
  if (doc_.status().kind == JobKind::LayerView) ImGui::TextDisabled("computing the fields ...");
  else if (!d && p->mode == SupportMode::Curvy && regions && !regions->S.empty())
    ImGui::TextDisabled("fields: rest the slider");
  else if (!regions || regions->S.empty())
    ImGui::TextDisabled("no support on this layer");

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
  const ImVec2 c0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // Thousands of segments a frame: without anti-aliasing ImGui emits a third of the vertices.
  const ImDrawListFlags aa = dl->Flags;
  dl->Flags &= ~(ImDrawListFlags_AntiAliasedLines | ImDrawListFlags_AntiAliasedLinesUseTex | ImDrawListFlags_AntiAliasedFill);
  dl->AddRectFilled(c0, ImVec2(c0.x + avail.x, c0.y + avail.y), rgba(28, 29, 33));
  if (!box.empty() && avail.x > 20 && avail.y > 20) {
    const double bw = std::max(1.0, box.max.x - box.min.x), bh = std::max(1.0, box.max.y - box.min.y);
    Frame f;
    f.scale = std::min((avail.x - 16) / bw, (avail.y - 16) / bh);
    f.x0 = box.min.x;
    f.y1 = box.max.y;
    f.origin = ImVec2(c0.x + float((avail.x - bw * f.scale) / 2), c0.y + float((avail.y - bh * f.scale) / 2));
    dl->PushClipRect(c0, ImVec2(c0.x + avail.x, c0.y + avail.y), true);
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
    dl->PopClipRect();
  }
  dl->Flags = aa;
  ImGui::Dummy(avail);
  ImGui::End();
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
