// The settings' defaults and each stage's options defaults are one set of values: the
// options made from default Settings equal the options structs' own defaults (so that a
// library user who never sees Settings gets what the CLI and the Studio get).
#include <gtest/gtest.h>

#include "curvy/pipeline/options.hpp"
#include "curvy/toolpath/bidirectional_field.hpp"

namespace curvy {
namespace {

TEST(Options, DefaultSettingsGiveEveryStagesDefaultOptions) {
  const Settings s;
  EXPECT_TRUE(placement_options(s) == PlacementOptions{});
  EXPECT_TRUE(slice_options(s) == SliceOptions{});
  EXPECT_TRUE(print_options(s) == PrintOptions{});
  EXPECT_TRUE(support_options(s) == SupportOptions{});
  EXPECT_TRUE(zigzag_options(s) == ZigzagOptions{});
  EXPECT_TRUE(curvy_options(s) == CurvyOptions{});
  EXPECT_TRUE(orient_options(s) == OrientOptions{});
  // The G-code's templates come from the printer profile; everything else is the struct's.
  GcodeOptions g = gcode_options(s);
  EXPECT_FALSE(g.start_template.empty());
  g.start_template.clear();
  g.end_template.clear();
  EXPECT_TRUE(g == GcodeOptions{});
}

TEST(Options, TheCurvyFieldsTransitionWidthIsTheSettingsOne) {
  EXPECT_EQ(FieldOptions{}.transition_width_mm, CurvyOptions{}.transition_width_mm);
  EXPECT_EQ(FieldOptions{}.transition_width_mm, Settings{}.support.transition_width);
}

}  // namespace
}  // namespace curvy
