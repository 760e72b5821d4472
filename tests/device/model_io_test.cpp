// model_io_test.cpp: loading device models, and the errors for bad ones.
//
// Properties: the shipped file and the embedded copy load to the same model; every bad
// file is refused with its name, the line and column of the offending value and the
// dotted field path; nothing half-loaded comes back.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hapto/device/model/model_io.hpp"

namespace hapto::device {
namespace {

const std::string kText = embedded_delta7_yaml();

// 1-based line of the first occurrence of needle in kText
int line_of(const std::string& needle) {
  const std::size_t at = kText.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 +
         static_cast<int>(std::count(kText.begin(), kText.begin() + static_cast<long>(at), '\n'));
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kText;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

InputError error_of(const std::string& text) {
  try {
    parse_device_model(text, "bad.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "the model loaded";
  return InputError("", 0, 0, "", "");
}

TEST(ModelIo, ShippedFileAndEmbeddedCopyAgree) {
  const DeviceModel file =
      load_device_model(std::string(HAPTO_SOURCE_DIR) + "/device/models/delta7.yaml");
  const DeviceModel embedded = default_device_model();
  EXPECT_EQ(file.name, "delta7");
  EXPECT_DOUBLE_EQ(file.geometry.R, embedded.geometry.R);
  EXPECT_DOUBLE_EQ(file.point_mass.m_e, embedded.point_mass.m_e);
  EXPECT_DOUBLE_EQ(file.reference.handle.mass, embedded.reference.handle.mass);
  EXPECT_GT(file.joint_torque_nominal, 0.0);
  EXPECT_NEAR(file.joint_torque_nominal, 0.0234 * 1.0 * 12.0, 1e-12);
}

TEST(ModelIo, ValueInMillimetresNamesLineAndField) {
  const InputError e = error_of(replaced("capstan_radius_m: 0.150", "capstan_radius_m: 150"));
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_EQ(e.line(), line_of("capstan_radius_m: 0.150"));
  EXPECT_EQ(e.field(), "geometry.capstan_radius_m");
  EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:" + std::to_string(e.line()) + ":", 0), 0u)
      << e.what();
}

TEST(ModelIo, MissingFieldIsNamed) {
  const InputError e = error_of(replaced("  rod_length_m: 0.162", "  rod_length: 0.162"));
  // the misspelt key is either missing (rod_length_m) or unknown with a suggestion
  const std::string what = e.what();
  EXPECT_NE(what.find("rod_length_m"), std::string::npos) << what;
}

TEST(ModelIo, UnknownKeySuggestsTheNearestKnownOne) {
  const InputError e = error_of(
      replaced("  current_peak_a: 4.00", "  current_peak_a: 4.00\n  curent_nominal_a: 1.0"));
  EXPECT_EQ(e.field(), "drive.curent_nominal_a");
  EXPECT_NE(std::string(e.what()).find("did you mean 'current_nominal_a'"), std::string::npos)
      << e.what();
  EXPECT_EQ(e.line(), line_of("  current_peak_a: 4.00") + 1);
}

TEST(ModelIo, SyntaxErrorHasAPosition) {
  const InputError e = error_of(replaced("  a_m: 0.040", "  a_m: [0.040"));
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
}

TEST(ModelIo, NanWrongTypeAndNegativeMassAreRefused) {
  EXPECT_EQ(error_of(replaced("m_e_kg: 1.50", "m_e_kg: .nan")).field(), "point_mass.m_e_kg");
  EXPECT_EQ(error_of(replaced("m_e_kg: 1.50", "m_e_kg: heavy")).field(), "point_mass.m_e_kg");
  EXPECT_EQ(error_of(replaced("m_d_kg: 0.270", "m_d_kg: -0.27")).field(), "point_mass.m_d_kg");
  EXPECT_EQ(error_of(replaced("alpha_rad: [-1.45, 1.60]", "alpha_rad: [1.60, -1.45]")).field(),
            "limits.alpha_rad");
  EXPECT_EQ(error_of(replaced("current_peak_a: 4.00", "current_peak_a: 0.50")).field(),
            "drive.current_peak_a");
  const InputError inertia = error_of(replaced("inertia_kg_m2: [0.0018, 0.0035, 0.0018]",
                                               "inertia_kg_m2: [0.0018, 0.0050, 0.0018]"));
  EXPECT_EQ(inertia.field(), "reference.capstan.inertia_kg_m2");
}

TEST(ModelIo, UnreachableWorkspaceIsRefused) {
  const InputError e = error_of(
      replaced("half_extent_m: [0.028, 0.060, 0.060]", "half_extent_m: [0.028, 0.160, 0.060]"));
  EXPECT_EQ(e.field(), "workspace.half_extent_m");
  EXPECT_EQ(e.line(), line_of("half_extent_m: [0.028, 0.060, 0.060]"));
  EXPECT_NE(std::string(e.what()).find("not reachable"), std::string::npos) << e.what();
  // joint limits too tight for the box
  EXPECT_EQ(error_of(replaced("alpha_rad: [-1.45, 1.60]", "alpha_rad: [-0.5, 0.5]")).field(),
            "workspace.half_extent_m");
}

TEST(ModelIo, MissingFileNamesThePath) {
  try {
    load_device_model("/nonexistent/dir/model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/model.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ModelIo, TopLevelMustBeAMap) { EXPECT_EQ(error_of("- 1\n- 2\n").line(), 1); }

// a rotor without inertia broke every tick of the simulated plant (a zero-torque
// kinematic fault, and a run that said nothing): it is refused where it is written
TEST(ModelIo, ARotorWithoutInertiaIsRefusedWithItsLineAndField) {
  for (const char* v : {"0", "1.0e-9"}) {
    const InputError e = error_of(
        replaced("rotor_inertia_kg_m2: 1.08e-6", std::string("rotor_inertia_kg_m2: ") + v));
    EXPECT_EQ(e.line(), line_of("rotor_inertia_kg_m2: 1.08e-6")) << v;
    EXPECT_EQ(e.field(), "drive.rotor_inertia_kg_m2") << v;
    EXPECT_NE(std::string(e.what()).find("at least"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapto::device
