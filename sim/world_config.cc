#include "sim/world_config.h"

#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "sim/format_double.h"
#include "sim/strict_yaml.h"

namespace naowalk::sim {
namespace {

constexpr double kInf = HUGE_VAL;

void ReadPhysics(YamlReader& r, PhysicsConfig& p) {
  r.Read("step_s", p.step_s, 0, kInf, "s");  // only kControlPeriodS passes ValidateWorldConfig
  r.Read("substeps", p.substeps, 1, 100);
  std::string stepper = p.stepper == Stepper::kWorldStep ? "world_step" : "quick_step";
  r.Read("stepper", stepper, {"world_step", "quick_step"});
  p.stepper = stepper == "world_step" ? Stepper::kWorldStep : Stepper::kQuickStep;
  r.Read("quickstep_iterations", p.quickstep_iterations, 1, 1000);
  r.Read("gravity_mps2", p.gravity_mps2, -100, 100, "m/s^2");
  r.Read("world_cfm", p.world_cfm, 0, 1);
  r.Read("world_erp", p.world_erp, 0, 1);
  r.Read("auto_disable", p.auto_disable);
  r.Read("contact_surface_layer_m", p.contact_surface_layer_m, 0, 0.1, "m");
  r.Read("max_contacts_per_pair", p.max_contacts_per_pair, 1, 64);
  r.Read("contact_mu", p.contact_mu, 0, kInf);
  r.Read("contact_soft_erp", p.contact_soft_erp, 0, 1);
  r.Read("contact_soft_cfm", p.contact_soft_cfm, 0, 1);
  r.Read("contact_slip", p.contact_slip, 0, 1);
  r.Read("linear_drag", p.linear_drag, 0, 100);
  r.Read("angular_drag", p.angular_drag, 0, 100);
  r.Read("self_collision", p.self_collision);
  r.Read("joint_stop_erp", p.joint_stop_erp, 0, 1);
  r.Read("joint_stop_cfm", p.joint_stop_cfm, 0, 1);
  r.Read("joint_cfm", p.joint_cfm, 0, 1);
  r.Read("joint_fudge_factor", p.joint_fudge_factor, 0, 1);
  r.Read("joint_bounce", p.joint_bounce, 0, 1);
}

void ReadServo(YamlReader& r, ServoConfig& s) {
  r.Read("kp_per_s", s.kp_per_s, 0, 1000, "1/s");
  r.Read("kd", s.kd, 0, 10);
  r.Read("gate_at_limits", s.gate_at_limits);
}

void ReadSensors(YamlReader& r, SensorConfig& s) {
  r.Read("quantize_like_simspark", s.quantize_like_simspark);
  r.Read("foot_links", s.foot_links);
  r.Read("torso_link", s.torso_link);
  r.Section("noise", [&](YamlReader& n) {
    n.Read("joint_angle_rad", s.noise.joint_angle_rad, 0, 1, "rad");
    n.Read("joint_rate_radps", s.noise.joint_rate_radps, 0, 10, "rad/s");
    n.Read("gyro_radps", s.noise.gyro_radps, 0, 10, "rad/s");
    n.Read("accel_mps2", s.noise.accel_mps2, 0, 50, "m/s^2");
    n.Read("foot_force_n", s.noise.foot_force_n, 0, 100, "N");
  });
}

void ReadFall(YamlReader& r, FallConfig& f) {
  r.Read("min_torso_height_m", f.min_torso_height_m, 0, 10, "m");
  r.Read("min_torso_up_z", f.min_torso_up_z, -1, 1);
}

void ReadBallContact(YamlReader& r, BallContactConfig& c) {
  r.Read("mu", c.mu, 0, kInf);
  r.Read("soft_erp", c.soft_erp, 0, 1);
  r.Read("soft_cfm", c.soft_cfm, 0, 1);
  r.Read("slip", c.slip, 0, 1);
  r.Read("bounce", c.bounce, 0, 1);
  r.Read("bounce_min_speed_mps", c.bounce_min_speed_mps, 0, 100, "m/s");
}

void ReadBall(YamlReader& r, BallConfig& b) {
  r.Read("enabled", b.enabled);
  r.Read("radius_m", b.radius_m, 0.001, 1, "m");
  r.Read("mass_kg", b.mass_kg, 0.001, 100, "kg");
  r.Read("linear_drag", b.linear_drag, 0, 100);
  r.Read("angular_drag", b.angular_drag, 0, 100);
  r.Section("ground_contact", [&](YamlReader& c) { ReadBallContact(c, b.ground); });
  r.Section("robot_contact", [&](YamlReader& c) { ReadBallContact(c, b.robot); });
}

void ReadSelfCollisionRule(YamlReader& r, SelfCollisionRuleConfig& c) {
  r.Read("enabled", c.enabled);
  r.Read("tolerance_m", c.tolerance_m, 0, 1, "m");
  r.Read("frozen_s", c.frozen_s, 0, 60, "s");
  r.Read("thaw_s", c.thaw_s, 0, 60, "s");
}

}  // namespace

const char* ToString(Timing timing) { return timing == Timing::kSimSpark ? "simspark" : "ideal"; }

void ValidateWorldConfig(const WorldConfig& c, const std::string& source) {
  if (c.sensors.foot_links.size() != 2)
    throw ConfigError(source + ": sensors.foot_links: expected 2 link names [left, right], got " +
                      std::to_string(c.sensors.foot_links.size()));
  // Link names as URDFs spell them; they are written back unquoted by WorldConfigToYaml.
  auto check_link_name = [&](const std::string& key, const std::string& name) {
    bool ok = !name.empty();
    for (char ch : name)
      ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == '/');
    if (!ok)
      throw ConfigError(source + ": " + key + ": expected a link name of letters, digits and _ - . /, got a name " +
                        (name.empty() ? "that is empty" : "with other characters"));
  };
  for (size_t i = 0; i < c.sensors.foot_links.size(); ++i)
    check_link_name("sensors.foot_links[" + std::to_string(i) + "]", c.sensors.foot_links[i]);
  check_link_name("sensors.torso_link", c.sensors.torso_link);
  // Each World::Step() advances step_s, and the controllers tick once per step at the control
  // period: any other step_s runs them at another rate than they were designed for.
  if (!(c.physics.step_s == kControlPeriodS))
    throw ConfigError(source + ": physics.step_s: expected " + FormatDouble(kControlPeriodS) +
                      " s, the control period (for finer physics raise physics.substeps, the ODE steps of " +
                      "step_s / substeps in each period), got " + FormatDouble(c.physics.step_s) + " s");
  if (c.physics.substeps < 1)
    throw ConfigError(source + ": physics.substeps: expected an integer >= 1, got " +
                      std::to_string(c.physics.substeps));
  // ODE refuses a body without mass or a sphere without size.
  if (!(c.ball.radius_m > 0))
    throw ConfigError(source + ": ball.radius_m: expected a number > 0 m, got " + FormatDouble(c.ball.radius_m));
  if (!(c.ball.mass_kg > 0))
    throw ConfigError(source + ": ball.mass_kg: expected a number > 0 kg, got " + FormatDouble(c.ball.mass_kg));
}

namespace {

// The one reader of a world configuration, for a file and for text alike.
WorldConfig ReadWorldConfig(const YamlDocument& document) {
  WorldConfig c;
  YamlReader r(document);
  std::string timing = ToString(c.timing);
  r.Read("timing", timing, {"simspark", "ideal"});
  c.timing = timing == "simspark" ? Timing::kSimSpark : Timing::kIdeal;
  r.Section("physics", [&](YamlReader& s) { ReadPhysics(s, c.physics); });
  r.Section("servo", [&](YamlReader& s) { ReadServo(s, c.servo); });
  r.Section("sensors", [&](YamlReader& s) { ReadSensors(s, c.sensors); });
  r.Section("fall", [&](YamlReader& s) { ReadFall(s, c.fall); });
  r.Section("ball", [&](YamlReader& s) { ReadBall(s, c.ball); });
  r.Section("self_collision_rule", [&](YamlReader& s) { ReadSelfCollisionRule(s, c.self_collision_rule); });
  r.RejectUnknownKeys();
  ValidateWorldConfig(c, document.source());
  return c;
}

}  // namespace

WorldConfig ParseWorldConfig(const std::string& yaml_text, const std::string& source_name) {
  return ReadWorldConfig(ParseYamlText(yaml_text, source_name));
}

WorldConfig LoadWorldConfig(const std::string& yaml_path) { return ReadWorldConfig(LoadYamlFile(yaml_path)); }

std::string WorldConfigToYaml(const WorldConfig& c) {
  YamlWriter w;
  const auto& p = c.physics;
  w.Key("timing", ToString(c.timing));
  w.BeginMap("physics")
      .Key("step_s", p.step_s)
      .Key("substeps", p.substeps)
      .Key("stepper", p.stepper == Stepper::kWorldStep ? "world_step" : "quick_step")
      .Key("quickstep_iterations", p.quickstep_iterations)
      .Key("gravity_mps2", p.gravity_mps2)
      .Key("world_cfm", p.world_cfm)
      .Key("world_erp", p.world_erp)
      .Key("auto_disable", p.auto_disable)
      .Key("contact_surface_layer_m", p.contact_surface_layer_m)
      .Key("max_contacts_per_pair", p.max_contacts_per_pair)
      .Key("contact_mu", p.contact_mu)
      .Key("contact_soft_erp", p.contact_soft_erp)
      .Key("contact_soft_cfm", p.contact_soft_cfm)
      .Key("contact_slip", p.contact_slip)
      .Key("linear_drag", p.linear_drag)
      .Key("angular_drag", p.angular_drag)
      .Key("self_collision", p.self_collision)
      .Key("joint_stop_erp", p.joint_stop_erp)
      .Key("joint_stop_cfm", p.joint_stop_cfm)
      .Key("joint_cfm", p.joint_cfm)
      .Key("joint_fudge_factor", p.joint_fudge_factor)
      .Key("joint_bounce", p.joint_bounce)
      .EndMap();
  const auto& s = c.servo;
  w.BeginMap("servo").Key("kp_per_s", s.kp_per_s).Key("kd", s.kd).Key("gate_at_limits", s.gate_at_limits).EndMap();
  const auto& n = c.sensors.noise;
  w.BeginMap("sensors")
      .Key("quantize_like_simspark", c.sensors.quantize_like_simspark)
      .Key("foot_links", std::vector<std::string>{c.sensors.foot_links[0], c.sensors.foot_links[1]})
      .Key("torso_link", c.sensors.torso_link)
      .BeginMap("noise")
      .Key("joint_angle_rad", n.joint_angle_rad)
      .Key("joint_rate_radps", n.joint_rate_radps)
      .Key("gyro_radps", n.gyro_radps)
      .Key("accel_mps2", n.accel_mps2)
      .Key("foot_force_n", n.foot_force_n)
      .EndMap()
      .EndMap();
  w.BeginMap("fall")
      .Key("min_torso_height_m", c.fall.min_torso_height_m)
      .Key("min_torso_up_z", c.fall.min_torso_up_z)
      .EndMap();
  const auto& b = c.ball;
  w.BeginMap("ball")
      .Key("enabled", b.enabled)
      .Key("radius_m", b.radius_m)
      .Key("mass_kg", b.mass_kg)
      .Key("linear_drag", b.linear_drag)
      .Key("angular_drag", b.angular_drag);
  auto contact = [&](const char* key, const BallContactConfig& k) {
    w.BeginMap(key)
        .Key("mu", k.mu)
        .Key("soft_erp", k.soft_erp)
        .Key("soft_cfm", k.soft_cfm)
        .Key("slip", k.slip)
        .Key("bounce", k.bounce)
        .Key("bounce_min_speed_mps", k.bounce_min_speed_mps)
        .EndMap();
  };
  contact("ground_contact", b.ground);
  contact("robot_contact", b.robot);
  w.EndMap();
  w.BeginMap("self_collision_rule")
      .Key("enabled", c.self_collision_rule.enabled)
      .Key("tolerance_m", c.self_collision_rule.tolerance_m)
      .Key("frozen_s", c.self_collision_rule.frozen_s)
      .Key("thaw_s", c.self_collision_rule.thaw_s)
      .EndMap();
  return w.Finish();
}

}  // namespace naowalk::sim
