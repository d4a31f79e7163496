// Case overrides (io/case/case_file.hpp): keys set from outside a case file, checked as the file's
// own keys are, with messages that name the override.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/case/case_file.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {
namespace {

constexpr double kFt = 0.3048;
constexpr double kIn = 0.0254;

const char* const kPlate = R"yaml(units: us
model: 3dof
flowfield:
  type: uniform
  velocity: [220 kt, 0, 0]
fragment:
  shape: square_plate
  length: 5.13 in
  thickness: 1.44 in
aero:
  model: flat_plate_empirical
  damping: 0.0166 lbf*ft*s
release:
  position: [-0.3 ft, 0.4 ft, 0]
  orientation: 145.63 deg
stop:
  plane: {axis: x, at: 15 ft}
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
monte_carlo:
  samples: 100
  vary:
    fragment.length: {uniform: [0.2 ft, 0.5 ft]}
)yaml";

Case withOverrides(const std::vector<CaseOverride>& o) { return parseCaseText(kPlate, "plate.yaml", "", o); }

/// The message of the InputError that parsing with `o` throws ("" when it does not throw).
std::string messageOf(const std::vector<CaseOverride>& o) {
  try {
    withOverrides(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseOverrides, AValueWithItsUnitReplacesTheFilesValue) {
  const Case c = withOverrides({{"fragment.thickness", "0.3 in"}});
  EXPECT_DOUBLE_EQ(c.fragment.thickness, 0.3 * kIn);
  EXPECT_DOUBLE_EQ(c.fragment.length, 5.13 * kIn);  // the rest as the file says
}

TEST(CaseOverrides, ABareNumberTakesTheUnitSystemsUnit) {
  EXPECT_DOUBLE_EQ(withOverrides({{"fragment.thickness", "0.1"}}).fragment.thickness, 0.1 * kFt);  // units: us
  EXPECT_EQ(withOverrides({{"monte_carlo.samples", "5000"}}).monte_carlo->samples, 5000);
}

TEST(CaseOverrides, ListsSectionsAndIndicesCanBeSet) {
  const Case c = withOverrides({{"release.position", "[1 ft, 2 ft, 0]"},
                                {"release.position[1]", "3 ft"},
                                {"stop.plane", "{axis: x, at: 20 ft}"},
                                {"targets[0].circle.center[0]", "20 ft"},
                                {"targets[0].name", "inlet"}});
  EXPECT_DOUBLE_EQ(c.release.position[0], 1 * kFt);
  EXPECT_DOUBLE_EQ(c.release.position[1], 3 * kFt);  // the later override wins
  ASSERT_TRUE(c.stop.plane);
  EXPECT_DOUBLE_EQ(c.stop.plane->point[0], 20 * kFt);
  EXPECT_EQ(c.targets.at(0).name, "inlet");
  EXPECT_DOUBLE_EQ(c.targets.at(0).center[0], 20 * kFt);
}

TEST(CaseOverrides, AKeyTheFileLeavesOutIsAddedWithItsSection) {
  const Case c = withOverrides({{"atmosphere.temperature", "250 K"}, {"monte_carlo.seed", "7"}});
  ASSERT_TRUE(c.temperature);
  EXPECT_DOUBLE_EQ(*c.temperature, 250.0);
  EXPECT_EQ(c.monte_carlo->seed, 7u);
}

TEST(CaseOverrides, ABadValueGetsTheFilesMessageNamingTheOverride) {
  EXPECT_EQ(messageOf({{"fragment.thickness", "-1 in"}}),
            "fragment.thickness: must be > 0, got \"-1 in\" (override fragment.thickness = \"-1 in\" on plate.yaml)");
  EXPECT_EQ(messageOf({{"fragment.thickness", "0.3 furlong"}}).find("fragment.thickness: "), 0u);
  EXPECT_NE(messageOf({{"fragment.thickness", "0.3 furlong"}}).find("unknown unit"), std::string::npos)
      << messageOf({{"fragment.thickness", "0.3 furlong"}});
  EXPECT_NE(messageOf({{"release.position[1]", "abc"}}).find("release.position[1]: expected a length"), std::string::npos);
}

TEST(CaseOverrides, AnUnknownKeyIsRefusedWithTheNearestName) {
  const std::string m = messageOf({{"fragment.thicknes", "0.3 in"}});
  EXPECT_NE(m.find("fragment.thicknes: unknown key; did you mean \"thickness\"?"), std::string::npos) << m;
  EXPECT_NE(m.find("(override fragment.thicknes = \"0.3 in\" on plate.yaml)"), std::string::npos) << m;
  // A section the case file does not have: the new section is the override's.
  const std::string s = messageOf({{"fragmnt.thickness", "0.3 in"}});
  EXPECT_NE(s.find("fragmnt: unknown key; did you mean \"fragment\"?"), std::string::npos) << s;
  EXPECT_NE(s.find("(override fragmnt.thickness"), std::string::npos) << s;
}

TEST(CaseOverrides, AnErrorElsewhereStillNamesTheFilesLine) {
  // Inside what an override set (a whole section): the override.
  const std::string m = messageOf({{"monte_carlo.vary", "{fragment.length: {uniform: [0.5 ft, 0.2 ft]}}"}});
  EXPECT_NE(m.find("override monte_carlo.vary"), std::string::npos) << m;
  // A key of the file that no longer fits what an override set: the file's line.
  const std::string f = messageOf({{"flowfield.type", "mesh"}});
  EXPECT_NE(f.find("(plate.yaml:"), std::string::npos) << f;
}

TEST(CaseOverrides, MalformedPathsAndValuesNameTheOverride) {
  for (const char* key : {"", "fragment..thickness", "release.position[x]", "release.position[1", "fragment.", ".a"}) {
    const std::string m = messageOf({{key, "1"}});
    EXPECT_NE(m.find("key path"), std::string::npos) << key << ": " << m;
    EXPECT_NE(m.find("(override " + std::string(key) + " = \"1\" on plate.yaml)"), std::string::npos) << m;
  }
  EXPECT_NE(messageOf({{"fragment.thickness", "[1, 2"}}).find("fragment.thickness: invalid YAML in the value"),
            std::string::npos);
  EXPECT_NE(messageOf({{"fragment.thickness", "1 in\n---\n2 in"}}).find("second YAML document"), std::string::npos);
  // A unit after a list is not YAML (as in a case file): refused, not read as bare numbers.
  EXPECT_NE(messageOf({{"release.position", "[1, 2, 0] ft"}}).find("release.position: invalid YAML in the value"),
            std::string::npos)
      << messageOf({{"release.position", "[1, 2, 0] ft"}});
  // Block-style values, over several lines, as a case file nests them.
  EXPECT_DOUBLE_EQ(withOverrides({{"stop.plane", "axis: x\nat: 20 ft"}, {"targets[0].circle.center[0]", "20 ft"}})
                       .stop.plane->point[0],
                   20 * kFt);
  EXPECT_EQ(withOverrides({{"monte_carlo.vary", "fragment.length:\n  uniform: [0.2 ft, 0.3 ft]\n# a comment"}})
                .monte_carlo->vary.size(),
            1u);
  EXPECT_NE(messageOf({{"fragment.thickness.x", "1"}}).find("fragment.thickness is \"1.44 in\", not a mapping"),
            std::string::npos)
      << messageOf({{"fragment.thickness.x", "1"}});
  EXPECT_NE(messageOf({{"release.position[3]", "1"}}).find("release.position has 3 values: there is no [3]"),
            std::string::npos);
  EXPECT_NE(messageOf({{"fragment[0]", "1"}}).find("fragment is a mapping, not a list"), std::string::npos);
}

TEST(CaseOverrides, LoadCaseTakesThemOnAFile) {
  const std::string path = std::string(ICETRAJ_SOURCE_DIR) + "/cases/uniform_2d_square_mc.yaml";
  const Case plain = loadCase(path);
  const Case c = loadCase(path, {{"monte_carlo.samples", "5000"}, {"fragment.thickness", "0.3 in"}});
  EXPECT_EQ(c.monte_carlo->samples, 5000);
  EXPECT_DOUBLE_EQ(c.fragment.thickness, 0.3 * kIn);
  // Nothing else changes: the echo with the two values put back equals the file's.
  Case back = c;
  back.monte_carlo->samples = plain.monte_carlo->samples;
  back.fragment.thickness = plain.fragment.thickness;
  EXPECT_EQ(caseToJson(back), caseToJson(plain));
}

TEST(CaseOverrides, CaseTextResolvesPathsFromItsBaseFolder) {
  const std::string text = std::string(kPlate) + "aero:\n";  // (a duplicate: refused, at the text's line)
  try {
    parseCaseText(text, "my text", "");
    FAIL() << "a duplicate key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(my text:"), std::string::npos) << e.what();
  }
  const std::string mesh = "model: 3dof\nflowfield: {type: mesh, file: no_such.vtu}\nfragment: {shape: disk, "
                           "diameter: 0.1, thickness: 0.01}\naero: {model: sphere_drag}\n";
  try {
    parseCaseText(mesh, "mesh text", "/tmp/some_folder");
    FAIL() << "a missing flowfield file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/some_folder/no_such.vtu"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace icetraj::io
