// World configuration files: the shipped file equals the defaults, and bad files fail clearly.
#include "sim/world_config.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::sim {
namespace {

void ExpectConfigError(const std::string& yaml, const std::string& fragment) {
  try {
    ParseWorldConfig(yaml, "bad.yaml");
    FAIL() << "expected ConfigError containing: " << fragment;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(WorldConfigTest, ShippedFileIsSimSparkDefaults) {
  const WorldConfig file = LoadWorldConfig(std::string(NAOWALK_SOURCE_DIR) + "/configs/world.yaml");
  EXPECT_EQ(WorldConfigToYaml(file), WorldConfigToYaml(WorldConfig{}));
  EXPECT_EQ(file.physics.step_s, 0.02);
  EXPECT_EQ(file.physics.stepper, Stepper::kWorldStep);
  EXPECT_TRUE(std::isinf(file.physics.contact_mu));
}

TEST(WorldConfigTest, WrittenYamlReadsBack) {
  WorldConfig c;
  c.physics.substeps = 4;
  c.servo.kp_per_s = 12.5;
  c.sensors.noise.gyro_radps = 0.01;
  EXPECT_EQ(WorldConfigToYaml(ParseWorldConfig(WorldConfigToYaml(c), "x")), WorldConfigToYaml(c));
}

TEST(WorldConfigTest, UnknownKey) {
  ExpectConfigError("physics:\n  stepsize: 0.01\n", "bad.yaml: physics.stepsize: expected one of the keys");
}

TEST(WorldConfigTest, WrongType) {
  ExpectConfigError("physics:\n  step_s: fast\n", "bad.yaml: physics.step_s: expected a number in");
  ExpectConfigError("servo:\n  gate_at_limits: 3\n", "servo.gate_at_limits: expected true or false, got \"3\"");
  ExpectConfigError("physics: 5\n", "physics: expected a mapping");
}

TEST(WorldConfigTest, OutOfRange) {
  ExpectConfigError("physics:\n  substeps: 0\n", "physics.substeps: expected an integer in [1, 100], got \"0\"");
  ExpectConfigError("physics:\n  world_erp: 1.5\n", "physics.world_erp: expected a number in [0, 1]");
  ExpectConfigError("physics:\n  stepper: euler\n", "expected one of world_step|quick_step");
}

// Link names are written back unquoted, so only plain names are accepted (fuzz_world_config).
TEST(WorldConfigTest, LinkNamesArePlain) {
  ExpectConfigError("sensors:\n  torso_link: \"to rso\"\n",
                    "bad.yaml: sensors.torso_link: expected a link name of letters, digits and _ - . /");
  ExpectConfigError("sensors:\n  foot_links: [lfoot, \"\"]\n", "sensors.foot_links[1]: expected a link name");
  ExpectConfigError(std::string("sensors:\n  torso_link: \xff\n"), "sensors.torso_link: expected a link name");
  EXPECT_EQ(ParseWorldConfig("sensors:\n  torso_link: base_link.2/x-y\n", "ok.yaml").sensors.torso_link,
            "base_link.2/x-y");
}

TEST(WorldConfigTest, SyntaxErrorAndMissingFile) {
  ExpectConfigError("physics: [1, 2\n", "bad.yaml:");
  EXPECT_THROW(LoadWorldConfig("/nonexistent/world.yaml"), ConfigError);
}

}  // namespace
}  // namespace naowalk::sim
