#pragma once
// The one mapping from user settings to each stage's typed options.
#include "curvy/gcode/writer.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"

namespace curvy {

PlacementOptions placement_options(const Settings& s);
SliceOptions slice_options(const Settings& s);
PrintOptions print_options(const Settings& s);
GcodeOptions gcode_options(const Settings& s);

}  // namespace curvy
