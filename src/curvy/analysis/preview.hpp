#pragma once
// A picture of one layer of a G-code: object and support paths in PrusaSlicer's feature
// colours, widths to scale, optionally travels and the support of the layer below.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "curvy/analysis/layer_paths.hpp"
#include "curvy/core/image.hpp"
#include "curvy/core/vec.hpp"
#include "curvy/gcode/reader.hpp"

namespace curvy {


/// PrusaSlicer's preview colour of a feature type (normalised names); grey if unknown.
Rgb feature_colour(const std::string& type);

/// What to draw.
struct PreviewOptions {
  int layer = 0;           ///< layer index (0-based, as `curvy analyze` numbers them)
  int width_px = 1024;     ///< image width; the height follows the drawn area's aspect ratio
  bool travel = false;     ///< faint travel moves
  bool below = false;      ///< the support carrying this layer, faint, drawn over it: to see what bridges
  double below_window_mm = 0.45;  ///< support layers at most this far below count (top Z gap + a layer)
  bool text = true;        ///< title (layer, z) and legend in a band at the top
  double margin_mm = 2.0;  ///< around the drawn paths
};

/// An RGB image and where millimetres land in it (y up in mm, down in pixels).
struct PreviewImage : Image {
  double px_per_mm = 1, x0_mm = 0, y1_mm = 0;  ///< pixel column = (x − x0)·s, row = top + (y1 − y)·s
  int top_px = 0;                              ///< height of the text band above the drawing
  double z_mm = 0;
  /// Pixel (column, row) whose centre is nearest to the point (mm).
  std::pair<int, int> pixel_of(Vec2d mm) const;
};

/// What the picture of layer opt.layer needs, and no more: its paths, the support of
/// the layers directly below it within below_window_mm (when opt.below), its travels
/// (when opt.travel), and the file's layer count.
struct PreviewLayer {
  size_t layer_count = 0;
  size_t moves = 0;    ///< G0/G1 moves of the whole file (0: not G-code)
  bool found = false;  ///< the file has layer opt.layer
  LayerPaths layer;
  /// Support segments of the layers below, newest first: from layer opt.layer − 1 down
  /// to the first layer that lies above opt.layer or more than below_window_mm below it.
  std::vector<std::vector<PathSegment>> below;
  std::vector<std::pair<Vec2d, Vec2d>> travels;  ///< in file order
};

/// Reads only what the picture needs from a G-code file, streamed layer by layer (as
/// `curvy analyze`): memory is bounded by the largest layer and the support layers
/// within below_window_mm, not by the file. Errors as parse_gcode_file.
PreviewLayer read_preview_layer(const std::filesystem::path& gcode, const PreviewOptions& opt);
/// The same from a parsed G-code.
PreviewLayer preview_layer_of(const ParsedGcode& g, const PreviewOptions& opt);

/// Rasterises layer opt.layer with anti-aliased round-capped strokes of the extrusion width.
/// Throws Error(BadInput) when the layer does not exist (the message gives the layer count).
PreviewImage render_layer(const ParsedGcode& g, const PreviewOptions& opt = {});

PreviewImage render_layer(const PreviewLayer& in, const PreviewOptions& opt = {});

/// The same drawing as SVG (units mm, strokes of the extrusion width).
std::string render_layer_svg(const ParsedGcode& g, const PreviewOptions& opt = {});
std::string render_layer_svg(const PreviewLayer& in, const PreviewOptions& opt = {});


}  // namespace curvy
