#include "tools/loop/noise_file.h"

#include "sim/strict_yaml.h"

namespace naowalk::loop {
namespace {

using sim::YamlReader;

// The one reader of a noise file, for a file and for text alike.
NoiseConfig ReadNoiseConfig(const sim::YamlDocument& document) {
  NoiseConfig n;
  YamlReader r(document);
  r.Section("sensors", [&](YamlReader& s) {
    s.Read("joint_angle_rad", n.joint_angle_rad, 0, 1, "rad");
    s.Read("joint_rate_radps", n.joint_rate_radps, 0, 10, "rad/s");
    s.Read("gyro_radps", n.gyro_radps, 0, 10, "rad/s");
    s.Read("accel_mps2", n.accel_mps2, 0, 50, "m/s^2");
    s.Read("foot_force_n", n.foot_force_n, 0, 100, "N");
  });
  r.Section("beam", [&](YamlReader& b) {
    b.Read("xy_m", n.beam_xy_m, 0, 0.5, "m");
    b.Read("yaw_rad", n.beam_yaw_rad, 0, 1, "rad");
  });
  r.RejectUnknownKeys();
  return n;
}

}  // namespace

NoiseConfig LoadNoiseConfig(const std::string& path) { return ReadNoiseConfig(sim::LoadYamlFile(path)); }

NoiseConfig ParseNoiseConfig(const std::string& yaml_text, const std::string& source_name) {
  return ReadNoiseConfig(sim::ParseYamlText(yaml_text, source_name));
}

void ApplyNoise(const NoiseConfig& n, sim::WorldConfig& world, Scenario& scenario) {
  world.sensors.noise = {n.joint_angle_rad, n.joint_rate_radps, n.gyro_radps, n.accel_mps2, n.foot_force_n};
  scenario.beam_noise_xy_m = n.beam_xy_m;
  scenario.beam_noise_yaw_rad = n.beam_yaw_rad;
}

std::string NoiseConfigToYaml(const NoiseConfig& n) {
  sim::YamlWriter w;
  w.BeginMap("sensors")
      .Key("joint_angle_rad", n.joint_angle_rad)
      .Key("joint_rate_radps", n.joint_rate_radps)
      .Key("gyro_radps", n.gyro_radps)
      .Key("accel_mps2", n.accel_mps2)
      .Key("foot_force_n", n.foot_force_n)
      .EndMap();
  w.BeginMap("beam").Key("xy_m", n.beam_xy_m).Key("yaw_rad", n.beam_yaw_rad).EndMap();
  return w.Finish();
}

}  // namespace naowalk::loop
