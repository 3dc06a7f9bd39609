#include "viewer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "curvy/analysis/preview.hpp"
#include "curvy/core/error.hpp"

namespace curvy::studio {

namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
void main() {
  v_world = a_pos;
  v_normal = a_normal;
  v_color = a_color.rgb;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
})";

// Headlight (light at the eye), two-sided; back faces (seen through the layer
// clip) darker. The brush is a ring where the surface meets its sphere, or
// (circle brush) the cylinder around the view ray through its centre.
// CLIP is defined in the variant used with the layer cut: `discard` turns off
// early depth testing in llvmpipe, so the uncut model is drawn without it.
// The cut is capped as PrusaSlicer caps its clipping plane: the model is closed, so
// where the cut opens it the nearest surface left is a back face, and that fragment is
// drawn as the cap, shaded and hatched as the point where its view ray crossed the cut
// plane (a light grey). It keeps its own depth, so a front face nearer than it (the
// model's side below the cut) still hides it: only the section shows as cap.
const char* kMeshFs = R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
uniform vec3 u_eye;
uniform float u_clip_z;
uniform vec4 u_plane;
uniform vec4 u_brush;
uniform vec4 u_brush_axis;  // w = 1: circle brush, xyz its axis (unit)
uniform vec3 u_brush_color;  // the tool's: what a stroke will do
out vec4 frag;
void main() {
#ifdef CLIP
  if (v_world.z > u_clip_z || dot(u_plane.xyz, v_world) < u_plane.w) discard;
  if (!gl_FrontFacing) {
    vec3 dir = v_world - u_eye;  // t = 1 at this fragment
    float t = -1.0;
    vec3 cn = vec3(0.0, 0.0, 1.0);
    if (u_eye.z > u_clip_z && dir.z < 0.0) t = (u_clip_z - u_eye.z) / dir.z;
    float de = dot(u_plane.xyz, u_eye) - u_plane.w, dd = dot(u_plane.xyz, dir);
    if (de < 0.0 && dd > 0.0 && -de / dd > t) {
      t = -de / dd;
      cn = u_plane.xyz;
    }
    if (t > 0.0 && t < 1.0) {
      vec3 p = u_eye + t * dir;
      float lit = 0.6 + 0.4 * abs(dot(cn, normalize(dir)));
      float hatch = fract((p.x + p.y + p.z) * 0.5) < 0.5 ? 1.0 : 0.9;  // 1 mm bands
      frag = vec4(vec3(0.80, 0.80, 0.78) * lit * hatch, 1.0);
      return;
    }
  }
#endif
  vec3 n = normalize(v_normal);
  vec3 l = normalize(u_eye - v_world);
  float d = abs(dot(n, l));
  float s = d * d;  // a highlight of d^32 without pow (cheaper in llvmpipe)
  s *= s; s *= s; s *= s; s *= s;
  vec3 c = v_color * (0.28 + 0.72 * d) + vec3(0.12 * s);
  if (!gl_FrontFacing) c *= 0.55;
  if (u_brush.w > 0.0) {
    vec3 dv = v_world - u_brush.xyz;
    if (u_brush_axis.w > 0.5) dv -= u_brush_axis.xyz * dot(dv, u_brush_axis.xyz);
    float r = length(dv);
    float w = 1.5 * fwidth(r);
    if (abs(r - u_brush.w) < w) c = u_brush_color;
    else if (r < u_brush.w) c = mix(c, u_brush_color, 0.18);
  }
  frag = vec4(c, 1.0);
})";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_mvp;
uniform vec4 u_override;
uniform vec3 u_eye;
uniform vec2 u_fog;  // depth cue for the paths: darker from u_fog.x to u_fog.x + u_fog.y mm away
out vec4 v_color;
void main() {
  v_color = u_override.a > 0.0 ? u_override : a_color;
  if (u_fog.y > 0.0)
    v_color.rgb *= mix(1.0, 0.3, clamp((distance(u_eye, a_pos) - u_fog.x) / u_fog.y, 0.0, 1.0));
  gl_Position = u_mvp * vec4(a_pos, 1.0);
})";

const char* kLineFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; })";

struct LineVertex {
  float x, y, z;
  uint8_t r, g, b, a;
};

unsigned compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(ErrorKind::Internal, std::string("studio: shader does not compile: ") + log);
  }
  return s;
}

unsigned link(const char* vs, const std::string& fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs.c_str());
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw Error(ErrorKind::Internal, "studio: shader program does not link");
  return p;
}

void line_attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(LineVertex),
                        reinterpret_cast<void*>(offsetof(LineVertex, r)));
}

void add_line(std::vector<LineVertex>& out, Vec3d a, Vec3d b, Rgb c, uint8_t alpha = 255) {
  out.push_back({float(a.x), float(a.y), float(a.z), c[0], c[1], c[2], alpha});
  out.push_back({float(b.x), float(b.y), float(b.z), c[0], c[1], c[2], alpha});
}

}  // namespace

void Viewer::release() {
  if (!mesh_program_) return;
  const GLuint buffers[] = {mesh_vbo_, color_vbo_, mesh_ebo_, bed_vbo_, path_vbo_, ghost_vbo_, ghost_ebo_};
  glDeleteBuffers(7, buffers);
  const GLuint arrays[] = {mesh_vao_, bed_vao_, path_vao_, ghost_vao_};
  glDeleteVertexArrays(4, arrays);
  glDeleteProgram(mesh_program_);
  glDeleteProgram(line_program_);
  glDeleteProgram(clip_program_);
  mesh_program_ = line_program_ = clip_program_ = 0;
  if (fbo_) {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &fbo_color_);
    glDeleteRenderbuffers(1, &fbo_depth_);
    fbo_ = 0;
  }
}

void Viewer::init() {
  mesh_program_ = link(kMeshVs, std::string("#version 330 core\n") + kMeshFs);
  clip_program_ = link(kMeshVs, std::string("#version 330 core\n#define CLIP\n") + kMeshFs);
  line_program_ = link(kLineVs, kLineFs);
  glGenVertexArrays(1, &mesh_vao_);
  glGenVertexArrays(1, &bed_vao_);
  glGenVertexArrays(1, &path_vao_);
  glGenBuffers(1, &mesh_vbo_);
  glGenBuffers(1, &color_vbo_);
  glGenBuffers(1, &mesh_ebo_);
  glGenBuffers(1, &bed_vbo_);
  glGenBuffers(1, &path_vbo_);
  glGenVertexArrays(1, &ghost_vao_);
  glGenBuffers(1, &ghost_vbo_);
  glGenBuffers(1, &ghost_ebo_);
}

namespace {

// Binds `vao` and fills `vbo` with the mesh's points and normals as attributes 0 and 1
// (interleaved; a vertex without a normal gets +z). The vao stays bound.
void upload_points_normals(GLuint vao, GLuint vbo, const TriangleMesh& mesh, const std::vector<Vec3d>& normals) {
  std::vector<float> pn;
  pn.reserve(mesh.vertices.size() * 6);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3d& p = mesh.vertices[i];
    const Vec3d n = i < normals.size() ? normals[i] : Vec3d{0, 0, 1};
    for (double v : {p.x, p.y, p.z, n.x, n.y, n.z}) pn.push_back(float(v));
  }
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(pn.size() * sizeof(float)), pn.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
}

}  // namespace

void Viewer::set_ghost(const TriangleMesh& mesh, const std::vector<Vec3d>& normals) {
  upload_points_normals(ghost_vao_, ghost_vbo_, mesh, normals);
  glDisableVertexAttribArray(2);  // one colour for the whole ghost (glVertexAttrib4f when drawn)
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ghost_ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.faces.size() * sizeof(Face)), mesh.faces.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  ghost_indices_ = mesh.faces.size() * 3;
}

void Viewer::set_mesh(const TriangleMesh& mesh, const std::vector<Vec3d>& normals) {
  upload_points_normals(mesh_vao_, mesh_vbo_, mesh, normals);
  glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * 4), nullptr, GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, 4, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.faces.size() * sizeof(Face)), mesh.faces.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  index_count_ = mesh.faces.size() * 3;
  const BBox3d box = mesh.bbox();
  model_radius_ = box.empty() ? 50.0 : std::max(1.0, box.diagonal() / 2);
  vertex_count_ = mesh.vertices.size();
}

void Viewer::set_colors(const std::vector<Rgb>& colors) {
  if (colors.size() != vertex_count_ || colors.empty()) return;
  // RGBA, 4-byte aligned: llvmpipe fetches 3-byte attributes through a slow conversion path.
  std::vector<uint8_t> rgba(colors.size() * 4, 255);
  for (size_t i = 0; i < colors.size(); ++i) std::copy(colors[i].begin(), colors[i].end(), rgba.begin() + long(4 * i));
  glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(rgba.size()), rgba.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Viewer::set_bed(double bx, double by, double bz) {
  std::vector<LineVertex> v;
  const Rgb grid{90, 92, 100}, edge{170, 172, 180}, volume{110, 112, 122};
  for (double x = 10; x < bx; x += 10) add_line(v, {x, 0, 0}, {x, by, 0}, grid);
  for (double y = 10; y < by; y += 10) add_line(v, {0, y, 0}, {bx, y, 0}, grid);
  const Vec3d c[4] = {{0, 0, 0}, {bx, 0, 0}, {bx, by, 0}, {0, by, 0}};
  for (int i = 0; i < 4; ++i) {
    const Vec3d a = c[i], b = c[(i + 1) % 4];
    add_line(v, a, b, edge);
    add_line(v, {a.x, a.y, bz}, {b.x, b.y, bz}, volume);
    add_line(v, a, {a.x, a.y, bz}, volume);
  }
  glBindVertexArray(bed_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, bed_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(LineVertex)), v.data(), GL_STATIC_DRAW);
  line_attributes();
  glBindVertexArray(0);
  bed_vertices_ = v.size();
}

void Viewer::set_paths(const std::vector<LayerPaths>& support, const std::vector<LayerPaths>* object) {
  std::vector<LineVertex> v;
  layer_end_.clear();
  auto add = [&](const LayerPaths& l) {
    for (const LayerPath& p : l.paths) {
      if (p.role == PathRole::Other) continue;
      const Rgb c = feature_colour(p.type);  // the CLI preview's table (analysis/preview.hpp)
      for (uint32_t k = p.first_segment; k < p.first_segment + p.segment_count; ++k) {
        const PathSegment& s = l.segments[k];
        add_line(v, {s.a.x, s.a.y, l.z_mm}, {s.b.x, s.b.y, l.z_mm}, c);
      }
    }
  };
  for (size_t i = 0; i < support.size(); ++i) {
    add(support[i]);
    if (object && i < object->size()) add((*object)[i]);
    layer_end_.push_back(v.size());
  }
  glBindVertexArray(path_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, path_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(LineVertex)), v.data(), GL_STATIC_DRAW);
  line_attributes();
  glBindVertexArray(0);
}

void Viewer::clear_paths() { layer_end_.clear(); }

void Viewer::render(const Camera& cam, int width, int height, double scene_radius, const DrawOptions& opt) {
  if (width <= 0 || height <= 0) return;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenTextures(1, &fbo_color_);
    glGenRenderbuffers(1, &fbo_depth_);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  if (width != fbo_w_ || height != fbo_h_) {
    glBindTexture(GL_TEXTURE_2D, fbo_color_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, fbo_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, fbo_color_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fbo_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error(ErrorKind::Internal, "studio: the off-screen framebuffer is incomplete");
    fbo_w_ = width;
    fbo_h_ = height;
  }
  draw(cam, width, height, scene_radius, opt);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Viewer::present(int width, int height) const {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  if (!fbo_ || width != fbo_w_ || height != fbo_h_) {
    glClearColor(0.20f, 0.21f, 0.24f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
}

void Viewer::draw(const Camera& cam, int width, int height, double scene_radius, const DrawOptions& opt) const {
  glViewport(0, 0, width, height);
  glClearColor(0.20f, 0.21f, 0.24f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const int vw = width - std::clamp(opt.viewport_x, 0, width - 1);
  if (vw <= 0 || height <= 0) return;
  glViewport(width - vw, 0, vw, height);  // nothing is drawn under the panel
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  const Mat4 mvp = multiply(cam.projection(double(vw) / height, scene_radius), cam.view());

  glUseProgram(line_program_);
  glUniformMatrix4fv(glGetUniformLocation(line_program_, "u_mvp"), 1, GL_FALSE, mvp.data());
  glUniform4f(glGetUniformLocation(line_program_, "u_override"), 0, 0, 0, 0);
  glUniform2f(glGetUniformLocation(line_program_, "u_fog"), 0, 0);
  glBindVertexArray(bed_vao_);
  glDrawArrays(GL_LINES, 0, GLsizei(bed_vertices_));
  if (opt.show_paths && !layer_end_.empty()) {
    const size_t last = opt.max_layer < 0 ? layer_end_.size() - 1
                                          : std::min(layer_end_.size() - 1, size_t(opt.max_layer));
    // Lines have no normals to light: a depth cue makes the support's shape readable.
    const Vec3d e = cam.eye();
    glUniform3f(glGetUniformLocation(line_program_, "u_eye"), float(e.x), float(e.y), float(e.z));
    glUniform2f(glGetUniformLocation(line_program_, "u_fog"), float(cam.distance - 0.5 * model_radius_),
                float(model_radius_));
    glBindVertexArray(path_vao_);
    glDrawArrays(GL_LINES, 0, GLsizei(layer_end_[last]));
    glUniform2f(glGetUniformLocation(line_program_, "u_fog"), 0, 0);
  }

  if (opt.show_model && index_count_ > 0) {
    const bool cut = opt.clip_z < 1e29 || opt.plane_on;
    const unsigned prog = cut ? clip_program_ : mesh_program_;
    glUseProgram(prog);
    glUniformMatrix4fv(glGetUniformLocation(prog, "u_mvp"), 1, GL_FALSE, mvp.data());
    const Vec3d e = cam.eye();
    glUniform3f(glGetUniformLocation(prog, "u_eye"), float(e.x), float(e.y), float(e.z));
    glUniform1f(glGetUniformLocation(prog, "u_clip_z"), float(std::min(opt.clip_z, 1e30)));
    const Vec3d n = opt.plane_on ? opt.plane_n : Vec3d{0, 0, 1};
    glUniform4f(glGetUniformLocation(prog, "u_plane"), float(n.x), float(n.y), float(n.z),
                opt.plane_on ? float(opt.plane_d) : -1e30f);
    const Vec3d b = opt.brush_center;
    glUniform4f(glGetUniformLocation(prog, "u_brush"), float(b.x), float(b.y), float(b.z),
                opt.brush_visible ? float(opt.brush_radius) : 0.0f);
    glUniform3f(glGetUniformLocation(prog, "u_brush_color"), opt.brush_color[0], opt.brush_color[1],
                opt.brush_color[2]);
    const Vec3d ax = normalized(opt.brush_axis);
    glUniform4f(glGetUniformLocation(prog, "u_brush_axis"), float(ax.x), float(ax.y), float(ax.z),
                opt.brush_circle ? 1.0f : 0.0f);
    glBindVertexArray(mesh_vao_);
    // The model is closed: back faces show only through the layer cut, so they are
    // culled (half the triangles for the rasteriser) unless the cut is on.
    if (!cut) glEnable(GL_CULL_FACE);
    glDrawElements(GL_TRIANGLES, GLsizei(index_count_), GL_UNSIGNED_INT, nullptr);
    glDisable(GL_CULL_FACE);
  }
  if (opt.show_ghost && ghost_indices_ > 0) {
    // The candidate orientation over the scene, a third opaque, without writing depth.
    glUseProgram(mesh_program_);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program_, "u_mvp"), 1, GL_FALSE, mvp.data());
    const Vec3d e = cam.eye();
    glUniform3f(glGetUniformLocation(mesh_program_, "u_eye"), float(e.x), float(e.y), float(e.z));
    glUniform4f(glGetUniformLocation(mesh_program_, "u_brush"), 0, 0, 0, 0);
    glBindVertexArray(ghost_vao_);
    glVertexAttrib4f(2, 0.55f, 0.75f, 1.0f, 1.0f);
    glEnable(GL_BLEND);
    glBlendColor(0, 0, 0, 0.35f);
    glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glDrawElements(GL_TRIANGLES, GLsizei(ghost_indices_), GL_UNSIGNED_INT, nullptr);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  if (opt.show_paths && opt.max_layer >= 0 && size_t(opt.max_layer) < layer_end_.size()) {
    // The current layer in white over everything, so scrubbing shows where it is.
    const size_t l = size_t(opt.max_layer), first = l == 0 ? 0 : layer_end_[l - 1];
    glDisable(GL_DEPTH_TEST);
    glUseProgram(line_program_);
    glUniform4f(glGetUniformLocation(line_program_, "u_override"), 1, 1, 1, 1);
    glBindVertexArray(path_vao_);
    glDrawArrays(GL_LINES, GLint(first), GLsizei(layer_end_[l] - first));
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace curvy::studio
