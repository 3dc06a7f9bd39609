#pragma once
// The one mapping from user settings to each stage's typed options.
#include "curvy/gcode/writer.hpp"
#include "curvy/mesh/placement.hpp"
#include "curvy/orient/orient.hpp"
#include "curvy/print/object_print.hpp"
#include "curvy/settings/settings.hpp"
#include "curvy/slicing/slicer.hpp"
#include "curvy/support/support_regions.hpp"
#include "curvy/toolpath/curvy_zigzag.hpp"
#include "curvy/toolpath/zigzag.hpp"

namespace curvy {

PlacementOptions placement_options(const Settings& s);
SliceOptions slice_options(const Settings& s);
PrintOptions print_options(const Settings& s);
GcodeOptions gcode_options(const Settings& s);
/// Where supports go (support.*); support.mode is read by the pipeline.
SupportOptions support_options(const Settings& s);
/// How the baseline zigzag is laid out and printed (support.*).
ZigzagOptions zigzag_options(const Settings& s);
/// The curvy zigzag (support.*, with the zigzag's line settings and print.infill_angle_deg as f's fallback).
CurvyOptions curvy_options(const Settings& s);
/// The orientation optimiser (orient.*, support.overhang_angle_deg, print.first_layer_height).
OrientOptions orient_options(const Settings& s);

}  // namespace curvy
