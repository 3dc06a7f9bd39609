// The settings schema: keys the later issues rely on, overrides, JSON files,
// and errors that name the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "curvy/core/error.hpp"
#include "curvy/settings/profiles.hpp"
#include "curvy/settings/schema.hpp"
#include "test_support.hpp"

using namespace curvy;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadSettings);
    return e.what();
  }
  ADD_FAILURE() << "expected an error";
  return "";
}
}  // namespace

TEST(Settings, RequiredKeysExistWithDefaults) {
  const Settings d;
  const std::map<std::string, std::string> expected = {
      {"printer.bed_x", "220"}, {"printer.bed_y", "220"}, {"printer.max_z", "250"},
      {"printer.nozzle_diameter", "0.4"}, {"printer.filament_diameter", "1.75"},
      {"print.layer_height", "0.2"}, {"print.first_layer_height", "0.2"}, {"print.perimeters", "2"},
      {"print.top_layers", "3"}, {"print.bottom_layers", "3"}, {"print.infill_density", "0.2"},
      {"print.infill_angle_deg", "90"}, {"print.skirt_loops", "0"}, {"model.scale", "1"},
      {"model.up", "z"}, {"model.rotate_deg", "[0, 0, 0]"}, {"support.mode", "none"}};
  for (const auto& [key, value] : expected) {
    const SettingInfo* info = find_setting(key);
    ASSERT_NE(info, nullptr) << key;
    EXPECT_EQ(info->get(d), value) << key;
    EXPECT_FALSE(info->doc.empty()) << key;
  }
}

TEST(Settings, EveryKeyRoundTripsThroughItsTextForm) {
  const Settings d;
  Settings s;
  for (const auto& info : settings_schema()) {
    info.set(s, info.get(d));
    EXPECT_EQ(info.get(s), info.get(d)) << info.key;
  }
  Settings j;
  apply_json_text(j, settings_to_json(d), "dump");
  EXPECT_EQ(settings_values(j), settings_values(d));
}

// Every choice is its own enum value: each text reads back as itself (a missing or doubled
// name in an enum_choice table would read back as another choice or as "?"), and the
// typed fields the algorithms compare take the value the text names.
TEST(Settings, EveryChoiceIsItsOwnValue) {
  size_t choices = 0;
  for (const auto& info : settings_schema()) {
    if (info.type != SettingType::Choice) continue;
    for (const auto& c : info.choices) {
      Settings s;
      apply_setting(s, info.key, c);
      EXPECT_EQ(setting_text(s, info.key), c) << info.key;
      ++choices;
    }
  }
  EXPECT_GE(choices, 20u);
  Settings s;
  apply_override(s, "quality.source=uniform");
  apply_override(s, "orient.mode=auto");
  apply_override(s, "orient.method=both");
  apply_override(s, "support.placement=streamlines");
  apply_override(s, "support.join=paper");
  apply_override(s, "support.field=paper");
  EXPECT_EQ(s.quality.source, QualitySourceKind::Uniform);
  EXPECT_EQ(s.orient.mode, OrientMode::Auto);
  EXPECT_EQ(s.orient.method, OrientSearch::Both);
  EXPECT_EQ(s.support.placement, SupportPlacement::Streamlines);
  EXPECT_EQ(s.support.join, SupportJoin::Paper);
  EXPECT_EQ(s.support.field, SupportField::Paper);
  EXPECT_NE(error_of([&] { apply_override(s, "orient.method=sometimes"); }).find("anneal, global, both"), std::string::npos);
  EXPECT_THROW(setting_text(s, "orient.nothing"), Error);
}

TEST(Settings, OverridesAssignTypedValues) {
  Settings s;
  apply_override(s, "print.layer_height=0.1");
  apply_override(s, "model.up=y");
  apply_override(s, "model.rotate_deg=[0, 90.5, -10]");
  apply_override(s, "print.avoid_crossing_perimeters=false");
  apply_override(s, "print.perimeters=3");
  EXPECT_DOUBLE_EQ(s.print.layer_height, 0.1);
  EXPECT_EQ(s.model.up, ModelUp::Y);
  EXPECT_DOUBLE_EQ(s.model.rotate_deg[1], 90.5);
  EXPECT_DOUBLE_EQ(s.model.rotate_deg[2], -10);
  EXPECT_FALSE(s.print.avoid_crossing_perimeters);
  EXPECT_EQ(s.print.perimeters, 3);
}

TEST(Settings, ErrorsNameTheKeyAndTheFix) {
  Settings s;
  EXPECT_NE(error_of([&] { apply_override(s, "print.layer_hieght=0.1"); }).find("did you mean 'print.layer_height'"),
            std::string::npos);
  const std::string range = error_of([&] { apply_override(s, "print.infill_density=1.5"); });
  EXPECT_NE(range.find("print.infill_density"), std::string::npos);
  EXPECT_NE(range.find("0 .. 1"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "print.perimeters=2.5"); }).find("whole number"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "model.up=x"); }).find("z, y"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "model.rotate_deg=[1,2]"); }).find("3 numbers"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "print.layer_height"); }).find("section.key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "print.layer_height=abc"); }).find("not a number"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(s, "print.layer_height=nan"); }).find("not a number"), std::string::npos);
  Settings thick;
  apply_override(thick, "print.layer_height=0.5");
  EXPECT_NE(error_of([&] { validate_settings(thick); }).find("nozzle"), std::string::npos);
}

TEST(Settings, JsonFilesNestedOrFlatAndErrorsNameTheFile) {
  Settings s;
  apply_json_text(s, R"({"print": {"layer_height": 0.15, "perimeters": 4}, "model.scale": 2.5,
                         "model": {"rotate_deg": [0, 0, 45]}})", "a.json");
  EXPECT_DOUBLE_EQ(s.print.layer_height, 0.15);
  EXPECT_EQ(s.print.perimeters, 4);
  EXPECT_DOUBLE_EQ(s.model.scale, 2.5);
  EXPECT_DOUBLE_EQ(s.model.rotate_deg[2], 45);
  const std::string unknown = error_of([&] { apply_json_text(s, R"({"print": {"perimetres": 2}})", "b.json"); });
  EXPECT_NE(unknown.find("b.json"), std::string::npos);
  EXPECT_NE(unknown.find("print.perimetres"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_json_text(s, "{\"print\": {", "c.json"); }).find("c.json"), std::string::npos);
  EXPECT_THROW(apply_json_file(s, "/nonexistent/settings.json"), Error);
}

TEST(Settings, BundledProfilesLoad) {
  for (const char* name : {"generic_marlin_220", "prusa_mk3s", "creality_ender3"}) {
    Settings s;
    apply_json_file(s, curvy::test::data_dir() / "profiles" / (std::string(name) + ".json"));
    EXPECT_NO_THROW(validate_settings(s)) << name;
    EXPECT_FALSE(s.printer.name.empty());
  }
}

TEST(Settings, LoadSettingsAppliesProfilesThenFilesThenOverrides) {
  const auto names = bundled_profiles();
  for (const char* name : {"generic_marlin_220", "prusa_mk3s", "creality_ender3"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    EXPECT_TRUE(std::filesystem::exists(profile_file(name))) << name;
  }
  EXPECT_TRUE(profile_file("no_such_printer").empty());
  const auto dir = curvy::test::temp_dir("load_settings");
  const auto cfg = dir / "travel.json";
  std::ofstream(cfg) << R"({"print": {"travel_speed": 111, "layer_height": 0.15}})";
  SettingsSources src;
  src.profiles = {"prusa_mk3s"};
  src.configs = {cfg.string()};
  src.overrides = {"print.layer_height=0.1"};
  const Settings s = load_settings(src);
  Settings mk3s;
  apply_json_file(mk3s, profile_file("prusa_mk3s"));
  EXPECT_EQ(s.printer.name, mk3s.printer.name);  // from the profile
  EXPECT_DOUBLE_EQ(s.print.travel_speed, 111);   // the file over the profile's 180
  EXPECT_DOUBLE_EQ(s.print.layer_height, 0.1);   // the override over the file
  // A profile given as a path works as well as a bundled name.
  src = {};
  src.profiles = {profile_file("creality_ender3").string()};
  Settings ender;
  apply_json_file(ender, profile_file("creality_ender3"));
  EXPECT_EQ(load_settings(src).printer.name, ender.printer.name);
  EXPECT_NE(ender.printer.name, Settings{}.printer.name);
  // An unknown profile names itself and the bundled ones; a bad override names its key.
  src = {};
  src.profiles = {"no_such_printer"};
  const std::string unknown = error_of([&] { load_settings(src); });
  EXPECT_NE(unknown.find("no_such_printer"), std::string::npos);
  EXPECT_NE(unknown.find("prusa_mk3s"), std::string::npos);
  src = {};
  src.overrides = {"print.layer_height=5"};
  EXPECT_NE(error_of([&] { load_settings(src); }).find("print.layer_height"), std::string::npos);
}

TEST(Settings, DescribeListsEveryKey) {
  const std::string d = describe_settings(Settings{});
  for (const auto& info : settings_schema()) EXPECT_NE(d.find(info.key), std::string::npos) << info.key;
}

TEST(Settings, TruncatedAndCorruptedJsonIsAClearError) {
  const std::string good = settings_to_json(Settings{});
  std::mt19937 rng(7);
  for (size_t len = 0; len < good.size(); len += 1 + good.size() / 53) {
    Settings s;
    try {
      apply_json_text(s, good.substr(0, len), "cut.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadSettings);
      EXPECT_NE(std::string(e.what()).find("cut.json"), std::string::npos) << e.what();
    }
  }
  for (int round = 0; round < 200; ++round) {
    std::string bad = good;
    for (int k = 0; k < 3; ++k) bad[rng() % bad.size()] = char(rng() % 128);
    Settings s;
    try {
      apply_json_text(s, bad, "noise.json");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("noise.json"), std::string::npos) << e.what();
    }
  }
}
