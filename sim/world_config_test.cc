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
  c.ball.enabled = true;
  c.ball.robot.soft_cfm = 0.03;
  c.ball.ground.mu = 2.0;
  EXPECT_EQ(WorldConfigToYaml(ParseWorldConfig(WorldConfigToYaml(c), "x")), WorldConfigToYaml(c));
}

// The ball's section: off by default, SimSpark's numbers (nao_simspark.md §2.3-2.5), the same
// strict reading as every other section.
TEST(WorldConfigTest, BallIsOffByDefaultWithSimSparksNumbers) {
  const BallConfig b = ParseWorldConfig("", "empty.yaml").ball;
  EXPECT_FALSE(b.enabled);
  EXPECT_EQ(b.radius_m, 0.042);
  EXPECT_EQ(b.mass_kg, 0.026);
  EXPECT_EQ(b.linear_drag, 0.01);
  EXPECT_EQ(b.angular_drag, 0.00005);
  EXPECT_TRUE(std::isinf(b.ground.mu) && std::isinf(b.robot.mu));
  EXPECT_EQ(b.ground.soft_erp, 0.35);
  EXPECT_EQ(b.ground.soft_cfm, 0.05);
  EXPECT_EQ(b.robot.soft_erp, 0.55);
  EXPECT_EQ(b.robot.soft_cfm, 0.02505);
  for (const BallContactConfig& k : {b.ground, b.robot}) {
    EXPECT_EQ(k.slip, 0.3025);
    EXPECT_EQ(k.bounce, 0.8);
    EXPECT_EQ(k.bounce_min_speed_mps, 0.8);
  }
  const WorldConfig on = ParseWorldConfig("ball:\n  enabled: true\n  robot_contact: {bounce: 0.5}\n", "on.yaml");
  EXPECT_TRUE(on.ball.enabled);
  EXPECT_EQ(on.ball.robot.bounce, 0.5);
  EXPECT_EQ(on.ball.ground.bounce, 0.8);
}

TEST(WorldConfigTest, BadBallKeys) {
  ExpectConfigError("ball:\n  radius: 0.05\n", "bad.yaml: ball.radius: expected a known key");
  ExpectConfigError("ball:\n  enabled: yes please\n", "ball.enabled: expected true or false, got \"yes please\"");
  ExpectConfigError("ball:\n  mass_kg: heavy\n", "ball.mass_kg: expected a number in [0.001, 100] kg");
  ExpectConfigError("ball:\n  radius_m: 0\n", "ball.radius_m: expected a number in [0.001, 1] m, got \"0\"");
  ExpectConfigError("ball:\n  ground_contact:\n    bounce: 1.5\n",
                    "ball.ground_contact.bounce: expected a number in [0, 1]");
  ExpectConfigError("ball:\n  robot_contact:\n    sof_erp: 0.5\n", "ball.robot_contact.sof_erp: expected a known key");
  ExpectConfigError("ball: [1]\n", "ball: expected a mapping");
  // A configuration built in code passes the same check.
  WorldConfig code;
  code.ball.mass_kg = 0.0;
  try {
    ValidateWorldConfig(code, "code");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "code: ball.mass_kg: expected a number > 0 kg, got 0");
  }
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

// Each World::Step() advances physics.step_s and the controllers tick once per step, so the
// step must be the control period: at 0.01 s the walk would run at twice its designed rate.
// Finer physics comes from substeps, ODE steps of step_s / substeps within the period.
TEST(WorldConfigTest, StepIsTheControlPeriod) {
  const std::string expected =
      "bad.yaml: physics.step_s: expected 0.02 s, the control period (for finer physics raise physics.substeps, "
      "the ODE steps of step_s / substeps in each period), got ";
  auto message = [](const std::string& yaml) {
    try {
      ParseWorldConfig(yaml, "bad.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no ConfigError");
  };
  EXPECT_EQ(message("physics:\n  step_s: 0.01\n"), expected + "0.01 s");
  EXPECT_EQ(message("physics:\n  step_s: 0.04\n  substeps: 2\n"), expected + "0.04 s");
  // Sub-stepping does not change the period: 0.01 s in 2 substeps is still a 0.01 s period.
  EXPECT_EQ(message("physics:\n  step_s: 0.01\n  substeps: 2\n"), expected + "0.01 s");

  const WorldConfig fine = ParseWorldConfig("physics:\n  step_s: 2e-2\n  substeps: 2\n", "fine.yaml");
  EXPECT_EQ(fine.physics.step_s, kControlPeriodS);
  EXPECT_EQ(fine.physics.substeps, 2);

  // A configuration built in code passes the same check (World's constructor runs it).
  WorldConfig code;
  for (double step_s : {0.01, std::nan(""), 0.0}) {
    code.physics.step_s = step_s;
    EXPECT_THROW(ValidateWorldConfig(code, "code"), ConfigError) << step_s;
  }
  code.physics.step_s = kControlPeriodS;
  code.physics.substeps = 0;
  try {
    ValidateWorldConfig(code, "code");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "code: physics.substeps: expected an integer >= 1, got 0");
  }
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
