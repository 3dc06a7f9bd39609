// The Orientation section's stable poses: thumbnails of the best resting poses
// with the figures that decide between them (as `curvy orient --candidates`
// lists them), a click takes one; and "Place on face" for scripts.
#include <epoxy/gl.h>
#include <imgui.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "app.hpp"
#include "curvy/core/error.hpp"

namespace curvy::studio {

namespace {
bool same_rotation(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  for (size_t k = 0; k < 3; ++k)
    if (std::abs(a[k] - b[k]) > 1e-6) return false;
  return true;
}

/// The whole row of figures, for the tooltip (the cell has room for a few).
void candidate_tooltip(size_t rank, const OrientCandidate& c) {
  const PoseTerms& t = c.terms;
  ImGui::BeginTooltip();
  ImGui::Text("pose %zu (score %.4f)%s%s", rank, c.score, c.within_limits ? "" : ": ",
              c.within_limits ? "" : c.refused.c_str());
  ImGui::Text("support volume      %9.0f mm³", t.support_volume_mm3);
  ImGui::Text("support contact     %9.0f mm²", t.support_contact_mm2());
  ImGui::Text("  of it on Q > 0.5  %9.0f mm²", t.contact_high_q_mm2);
  ImGui::Text("bed contact         %9.1f mm²", t.bed_contact_mm2);
  ImGui::Text("height              %9.1f mm", t.height_mm);
  ImGui::Text("tilt from model up  %9.1f deg", t.tilt_deg);
  ImGui::Text("CoM margin %.0f%%, tips over at %.1f deg", 100 * c.pose.margin_fraction, c.pose.tip_angle_deg);
  ImGui::TextDisabled("click: put the model in this pose (Ctrl+Z: back)");
  ImGui::EndTooltip();
}
}  // namespace

void App::pick_candidate(size_t rank) {
  if (rank == 0) throw Error(ErrorKind::BadInput, "pick_candidate: ranks start at 1 (the best pose)");
  doc_.pick_orient_candidate(rank - 1);
  fit_pending_ = true;
}

bool App::place_on_face_at(const Vec3d& file_point) {
  if (!doc_.has_model()) throw Error(ErrorKind::BadInput, "no model is open");
  const auto face = doc_.face_near(file_point, 1.0);
  if (!face)
    throw Error(ErrorKind::BadInput, "place_on_face: no face of the model within 1 mm of the point (the model "
                                     "file's coordinates, on its surface)");
  const TriangleMesh& m = doc_.placed_mesh();
  const Face& f = m.faces[*face];
  const Vec3d centre = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) * (1.0 / 3);
  const bool snapped = doc_.place_on_face(*face, centre);
  fit_pending_ = true;
  return snapped;
}

void App::optimise_from_ui() {
  if (doc_.settings().orient.objective == OrientGoal::Paper) optimize_orientation();
  else orient_candidates(size_t(orient_n_), true);
}

void App::upload_orient_thumbnails() {
  if (orient_tex_version_ == doc_.orient_candidates_version()) return;
  orient_tex_version_ = doc_.orient_candidates_version();
  if (!orient_tex_.empty()) glDeleteTextures(GLsizei(orient_tex_.size()), orient_tex_.data());
  orient_tex_.clear();
  for (const Document::OrientChoice& c : doc_.orient_candidates()) {
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);  // RGB rows of any width
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, c.thumbnail.width, c.thumbnail.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 c.thumbnail.rgb.data());
    orient_tex_.push_back(tex);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

void App::draw_orient_candidates() {
  upload_orient_thumbnails();
  const std::vector<Document::OrientChoice>& list = doc_.orient_candidates();
  ImGui::SameLine();  // beside the Optimise button
  ImGui::SetNextItemWidth(70);
  ImGui::SliderInt("poses", &orient_n_, 1, 8);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("how many of the best stable poses Optimise lists");
  if (list.empty() || orient_tex_.size() != list.size()) return;
  ImGui::TextUnformatted("stable poses, best first (click one):");
  const std::array<double, 3> now = doc_.settings().model.rotate_deg;
  const float cell = 0.5f * (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x);
  for (size_t i = 0; i < list.size(); ++i) {
    const Document::OrientChoice& c = list[i];
    const PoseTerms& t = c.candidate.terms;
    if (i % 2 == 1) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushID(int(i));
    const float pad = ImGui::GetStyle().FramePadding.x;
    const float w = cell - 2 * pad;
    const ImVec2 size(w, w * float(c.thumbnail.height) / float(std::max(1, c.thumbnail.width)));
    const bool current = same_rotation(c.rotate_deg, now);
    ImGui::BeginDisabled(!doc_.can_start());
    if (ImGui::ImageButton(reinterpret_cast<ImTextureID>(intptr_t(orient_tex_[i])), size, ImVec2(0, 0),
                           ImVec2(1, 1), int(pad)))
      guarded([&] { pick_candidate(i + 1); });
    ImGui::EndDisabled();
    // The pose the model is in has a lit frame.
    if (current)
      ImGui::GetWindowDrawList()->AddRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(),
                                          IM_COL32(240, 190, 50, 255), 0, 0, 3);
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) candidate_tooltip(i + 1, c.candidate);
    ImGui::Text("%zu%s support %.0f mm³", i + 1, current ? "*" : ".", t.support_volume_mm3);
    ImGui::Text("high-Q %.0f  bed %.0f mm²", t.contact_high_q_mm2, t.bed_contact_mm2);
    ImGui::Text("height %.1f mm%s", t.height_mm, c.candidate.within_limits ? "" : " (!)");
    ImGui::PopID();
    ImGui::EndGroup();
  }
}

}  // namespace curvy::studio
