// Fuzz target: one server message -> agent::PerceptionParser -> agent::SensorConversion, as
// naowalk agent reads every perception. The parser never throws: a message is accepted or
// rejected with one line of error.
#include <cmath>
#include <memory>
#include <string>
#include <string_view>

#include "sim/robot_model.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tools/agent/perception.h"
#include "tools/loop/simspark_recording.h"

namespace naowalk::fuzz {
namespace {

// One reader per robot shape: type 0 (no toes) and type 4 (toes), built once.
struct Reader {
  std::shared_ptr<const sim::RobotModel> model;
  std::unique_ptr<agent::PerceptionParser> parser;
  std::unique_ptr<agent::SensorConversion> conversion;
};

Reader MakeReader(int robot_type) {
  const std::string root = NAOWALK_SOURCE_DIR;
  Reader r;
  r.model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(root + "/models/nao_type" + std::to_string(robot_type) + ".urdf"));
  const auto joints = agent::MapJoints(*r.model, loop::LoadJointMap(root + "/models/nao_joint_map.csv"), "joint map");
  r.parser = std::make_unique<agent::PerceptionParser>(joints, robot_type == 4);
  r.conversion = std::make_unique<agent::SensorConversion>(*r.model, joints);
  return r;
}

bool Finite(const sim::SensorReadings& s) {
  for (double v : s.joint_angle_rad)
    if (!std::isfinite(v)) return false;
  for (double v : s.joint_rate_radps)
    if (!std::isfinite(v)) return false;
  for (const sim::FootSensor& f : s.feet)
    if (!f.force_F.allFinite() || !f.cop_F.allFinite()) return false;
  return s.gyro_T.allFinite() && s.accel_T.allFinite();
}

}  // namespace

int FuzzPerception(const uint8_t* data, size_t size) {
  static Reader readers[2] = {MakeReader(0), MakeReader(4)};
  const std::string_view message(reinterpret_cast<const char*>(data), size);
  for (Reader& r : readers) {
    agent::Perception p;
    if (!r.parser->Parse(message, p)) {
      const std::string& error = r.parser->error();
      if (error.empty() || error.find('\n') != std::string::npos)
        OracleFailure("perception: a rejection must give one line of error, got \"" + error + "\"");
      continue;
    }
    if (!r.parser->error().empty()) OracleFailure("perception: accepted with an error: " + r.parser->error());
    if (p.hinge_deg.size() != r.model->actuated_joints.size()) OracleFailure("perception: wrong number of joints");
    sim::SensorReadings s;
    r.conversion->ResetRates(std::vector<double>(r.model->actuated_joints.size(), 0.0));
    r.conversion->Convert(p, 0.0, s);
    // Every number was checked finite when read; the conversion must keep it so (a rate is a
    // difference of two angles over 0.02 s, a centre a weighted mean).
    if (!Finite(s)) OracleFailure("perception: an accepted message converted to non-finite readings");
  }
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzPerception)
