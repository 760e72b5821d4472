// device_spec_test.cpp: the one parser of device names.
//
// Expected properties: every accepted form gives its kind and file, and the text back;
// every refused form is an InputError at the place and field it was given, saying what
// was expected; the model of a spec is the built-in one unless sim names a file, which is
// read (so its errors name that file).
#include <gtest/gtest.h>

#include <fstream>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"
#include "tests/scratch_dir.hpp"

namespace hapto::device {
namespace {

TEST(DeviceSpec, EveryFormGivesItsKindAndFile) {
  const DeviceSpec sim = parse_device_spec("sim");
  EXPECT_EQ(sim.kind, DeviceKind::sim);
  EXPECT_TRUE(sim.simulated());
  EXPECT_EQ(sim.file, "");
  const DeviceSpec model = parse_device_spec("sim:models/x.yaml");
  EXPECT_EQ(model.kind, DeviceKind::sim);
  EXPECT_EQ(model.file, "models/x.yaml");
  const DeviceSpec serial = parse_device_spec("serial:/dev/ttyACM0");
  EXPECT_EQ(serial.kind, DeviceKind::serial);
  EXPECT_FALSE(serial.simulated());
  EXPECT_EQ(serial.file, "/dev/ttyACM0");
  EXPECT_EQ(serial.text, "serial:/dev/ttyACM0");
  const DeviceSpec pointer = parse_device_spec("pointer");
  EXPECT_EQ(pointer.kind, DeviceKind::pointer);
  EXPECT_FALSE(pointer.simulated());  // a hand moves it, on the wall clock
  EXPECT_FALSE(pointer.has_joints());
}

TEST(DeviceSpec, ABadNameIsAnInputErrorWhereItWasGiven) {
  const auto refusal = [](const std::string& text) {
    try {
      parse_device_spec(text, "scene.yaml", 7, 11, "device.name");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "scene.yaml") << text;
      EXPECT_EQ(e.line(), 7) << text;
      EXPECT_EQ(e.column(), 11) << text;
      EXPECT_EQ(e.field(), "device.name") << text;
      return std::string(e.what());
    }
    ADD_FAILURE() << text << ": accepted";
    return std::string();
  };
  EXPECT_NE(refusal("phantom").find("expected sim, sim:MODEL.yaml, ideal, pointer or serial:PATH"),
            std::string::npos);
  EXPECT_NE(refusal("").find("unknown device"), std::string::npos);
  EXPECT_NE(refusal("pointer:x").find("pointer takes no argument"), std::string::npos);
  EXPECT_NE(refusal("sim:").find("sim:MODEL.yaml"), std::string::npos);
  EXPECT_NE(refusal("serial:").find("serial:/dev/ttyACM0"), std::string::npos);
  EXPECT_NE(refusal("Sim").find("unknown device 'Sim'"), std::string::npos);
}

TEST(DeviceSpec, TheModelIsTheBuiltInOneUnlessSimNamesAFile) {
  EXPECT_EQ(device_model_of(parse_device_spec("sim")).name, default_device_model().name);
  EXPECT_EQ(device_model_of(parse_device_spec("serial:/dev/null")).name,
            default_device_model().name);
  // a model file that is not one: its own error, naming it
  const std::filesystem::path dir = hapto_test::fresh_scratch_dir("device_spec");
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "name: [\n";
  try {
    device_model_of(parse_device_spec("sim:" + bad));
    FAIL() << "a broken model file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad);
  }
}

TEST(DeviceSpec, OpenDeviceRefusesAnUnknownNameNamingIt) {
  try {
    open_device("phantom:1");
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "phantom:1");
    EXPECT_EQ(e.field(), "device");
  }
}

}  // namespace
}  // namespace hapto::device
