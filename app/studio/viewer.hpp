#pragma once
// The OpenGL 3.3 core renderer of the 3D view: the model (one position+normal
// buffer, one colour buffer updated only when the colours change), lit with a
// headlight; the bed and build volume as lines; the toolpaths as coloured lines
// ordered by layer, so a layer range is one draw call. The brush cursor and the
// layer clip are uniforms, not geometry.
#include <array>
#include <cstdint>
#include <vector>

#include "camera.hpp"
#include "colormap.hpp"
#include "curvy/analysis/layer_paths.hpp"
#include "curvy/mesh/mesh.hpp"

namespace curvy::studio {

/// What one frame draws beyond the buffers.
struct DrawOptions {
  int viewport_x = 0;          ///< the 3D view starts here (pixels; the panel covers the left)
  bool show_model = true;
  bool show_paths = true;
  int max_layer = -1;          ///< paths of layers <= max_layer (-1: all)
  double clip_z = 1e30;        ///< model fragments above are cut away (the layer view)
  bool plane_on = false;       ///< the clipping plane (Ctrl+wheel): fragments with dot(n, p) < d go
  Vec3d plane_n;
  double plane_d = 0;
  bool brush_visible = false;
  Vec3d brush_center;          ///< build coordinates
  double brush_radius = 0;     ///< mm
  bool show_ghost = false;     ///< the candidate orientation (set_ghost), translucent
  bool brush_circle = false;   ///< the circle brush: a cylinder around brush_axis
  Vec3d brush_axis{0, 0, -1};  ///< the view ray's direction
  std::array<float, 3> brush_color{1, 1, 1};  ///< the ring: the paint value's colour, blue-white to erase
};

class Viewer {
 public:
  Viewer() = default;
  /// Deletes the GL objects; call while the context is current.
  void release();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  /// Compiles the shaders; needs a current GL 3.3 context. Throws Error(Internal) on failure.
  void init();
  void set_mesh(const TriangleMesh& mesh, const std::vector<Vec3d>& normals);
  /// One colour per vertex of the mesh given to set_mesh.
  void set_colors(const std::vector<Rgb>& colors);
  void set_bed(double x_mm, double y_mm, double z_mm);
  /// Support paths of `support` per layer; the object's of `object` too when given (same layers).
  void set_paths(const std::vector<LayerPaths>& support, const std::vector<LayerPaths>* object);
  void clear_paths();
  /// A second, translucent copy of the model in another orientation (the ω preview's
  /// candidate); an empty mesh removes it.
  void set_ghost(const TriangleMesh& mesh, const std::vector<Vec3d>& normals);
  /// Renders the scene into the off-screen cache (call when something in it changed).
  void render(const Camera& cam, int width, int height, double scene_radius, const DrawOptions& opt);
  /// Copies the cache to the window's framebuffer: an unchanged scene costs a blit, not a redraw.
  void present(int width, int height) const;

 private:
  unsigned mesh_program_ = 0, clip_program_ = 0, line_program_ = 0;
  unsigned mesh_vao_ = 0, mesh_vbo_ = 0, color_vbo_ = 0, mesh_ebo_ = 0;
  size_t index_count_ = 0, vertex_count_ = 0;
  double model_radius_ = 50;  ///< mm, for the paths' depth cue
  unsigned bed_vao_ = 0, bed_vbo_ = 0;
  size_t bed_vertices_ = 0;
  unsigned path_vao_ = 0, path_vbo_ = 0;
  unsigned ghost_vao_ = 0, ghost_vbo_ = 0, ghost_ebo_ = 0;
  size_t ghost_indices_ = 0;
  std::vector<size_t> layer_end_;  ///< path vertices of layers 0..i
  unsigned fbo_ = 0, fbo_color_ = 0, fbo_depth_ = 0;
  int fbo_w_ = 0, fbo_h_ = 0;
  void draw(const Camera& cam, int width, int height, double scene_radius, const DrawOptions& opt) const;
};


}  // namespace curvy::studio
