#pragma once
// Pictures of a mesh and its quality field Q (paper Sec. 3.2, Fig. 2 and 6:
// blue = low, grey = middle, red = high), optionally with the faces that need
// support painted green (the paper's Fig. 3 insets). A small orthographic
// software rasteriser: z-buffer, Gouraud shading (flat across creases) with a
// headlight. Build coordinates: z up.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "curvy/core/image.hpp"
#include "curvy/mesh/mesh.hpp"

namespace curvy {

/// Where the camera looks from (orthographic, always fitted to the model).
enum class RenderView {
  Front,   ///< from -y: x right, z up
  Side,    ///< from +x: y right, z up
  Top,     ///< from +z: x right, y up
  Bottom,  ///< from -z: x right, -y up (the undersides that need support)
  Iso      ///< from (+x, -y, +z): the usual three-quarter view
};

/// Parses "front" | "side" | "top" | "bottom" | "iso"; throws Error(BadInput) otherwise.
RenderView parse_render_view(const std::string& name);

/// Options of render_mesh; defaults make a 800 x 600 iso view.
struct RenderOptions {
  int width = 800;                            ///< pixels
  int height = 0;                             ///< pixels; 0 = width * 3 / 4
  RenderView view = RenderView::Iso;
  double margin = 0.05;                       ///< free border, fraction of the image on each side
  bool smooth = true;                         ///< Gouraud (flat across creases) or flat shading
  double crease_deg = 40;                     ///< smooth shading only within this angle of the vertex normal
  Rgb background = {255, 255, 255};
};

/// Q in [0, 1] as blue (0) -> grey (0.5) -> red (1), linearly in between.
Rgb quality_colour(float q);
/// The colour of faces that need support (green, as in the paper's Fig. 3).
inline constexpr Rgb kOverhangColour = {40, 185, 60};

/// Renders the mesh. `quality`: per vertex in [0, 1], or empty (all grey);
/// `highlight`: per face, non-zero = paint kOverhangColour, or empty. Lit
/// faces facing the camera show their colour unchanged; both sides are lit.
/// Throws Error(BadInput) for wrong array sizes or a non-positive size.
Image render_mesh(const TriangleMesh& mesh, const std::vector<float>& quality, const std::vector<char>& highlight,
                  const RenderOptions& opt = {});

/// Writes the image as PNG (atomically). Throws Error(Io) naming the file.

}  // namespace curvy
