// Sensor and start-pose noise as a file (naowalk walk --noise, naowalk optimize's evaluations;
// configs/noise_ga.yaml), and how it is applied to a run.
#pragma once

#include <string>

#include "sim/world_config.h"
#include "tools/loop/scenario.h"

namespace naowalk::loop {

// Sensor and beam noise: sensors.{joint_angle_rad, joint_rate_radps, gyro_radps, accel_mps2,
// foot_force_n} (standard deviations in rad, rad/s, rad/s, m/s^2, N) and beam.{xy_m, yaw_rad}
// (uniform half-widths of the start pose). Missing keys are 0, no noise.
struct NoiseConfig {
  double joint_angle_rad = 0, joint_rate_radps = 0, gyro_radps = 0, accel_mps2 = 0, foot_force_n = 0;
  double beam_xy_m = 0, beam_yaw_rad = 0;
};

// Reads a noise file; unknown keys, wrong types and out-of-range values throw sim::ConfigError
// naming the file and the key.
NoiseConfig LoadNoiseConfig(const std::string& path);
NoiseConfig ParseNoiseConfig(const std::string& yaml_text, const std::string& source_name);
// Puts the sensor noise into the world configuration and the beam noise into the scenario.
void ApplyNoise(const NoiseConfig& noise, sim::WorldConfig& world, Scenario& scenario);
// The noise as YAML that ParseNoiseConfig reads back to equal values.
std::string NoiseConfigToYaml(const NoiseConfig& noise);

}  // namespace naowalk::loop
