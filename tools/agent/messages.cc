#include "tools/agent/messages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace naowalk::agent {
namespace {

// "(lle4 -6.13950)": the longest effector name is 4 bytes, the longest value 9.
constexpr size_t kBytesPerEffector = 24;
// A trainer move: 49 bytes of text and six numbers of at most 24 bytes (%.4f of |x| < 1e18).
constexpr size_t kMoveBytes = 200;

// The move's text into text[kMoveBytes]; returns its length.
size_t FormatMove(char* text, int unum, const char* side, double x_m, double y_m, double z_m, double heading_deg) {
  const int n = std::snprintf(text, kMoveBytes, "(agent (unum %d) (team %s) (move %.4f %.4f %.4f %.4f))", unum, side,
                              x_m, y_m, z_m, heading_deg - 90.0);
  return n < 0 ? 0 : std::min(static_cast<size_t>(n), kMoveBytes - 1);
}

}  // namespace

std::string SceneMessage(const std::string& rsg_path, int robot_type) {
  return "(scene " + rsg_path + " " + std::to_string(robot_type) + ")";
}

std::string InitMessage(int unum, const std::string& team) {
  return "(init (unum " + std::to_string(unum) + ")(teamname " + team + "))(syn)";
}

std::string BeamMessage(double x_m, double y_m, double yaw_deg) {
  char text[128];
  std::snprintf(text, sizeof(text), "(beam %.4f %.4f %.4f)(syn)", x_m, y_m, yaw_deg);
  return text;
}

std::string TrainerPlayOnMessage() { return "(playMode PlayOn)"; }

std::string TrainerBallMessage(double x_m, double y_m) {
  char text[96];
  std::snprintf(text, sizeof(text), "(ball (pos %.2f %.2f 0.0420) (vel 0 0 0))", x_m, y_m);
  return text;
}

std::string TrainerMoveMessage(int unum, const std::string& side, double x_m, double y_m, double z_m,
                               double heading_deg) {
  char text[kMoveBytes];
  return std::string(text, FormatMove(text, unum, side.c_str(), x_m, y_m, z_m, heading_deg));
}

TrainerMoveWriter::TrainerMoveWriter() { buffer_.reserve(kMoveBytes); }

std::string_view TrainerMoveWriter::Write(int unum, TeamSide side, double x_m, double y_m, double z_m,
                                          double heading_deg) {
  char text[kMoveBytes];
  buffer_.assign(text, FormatMove(text, unum, TrainerTeamName(side), x_m, y_m, z_m, heading_deg));
  return buffer_;
}

EffectorWriter::EffectorWriter(std::vector<AgentJoint> joints)
    : joints_(std::move(joints)), sent_(joints_.size(), 0.0) {
  buffer_.reserve(joints_.size() * kBytesPerEffector + 8);
}

std::string_view EffectorWriter::Write(const std::vector<double>& velocity_radps) {
  buffer_.clear();
  for (size_t i = 0; i < joints_.size(); ++i) {
    const AgentJoint& j = joints_[i];
    const double v = i < velocity_radps.size() && std::isfinite(velocity_radps[i]) ? velocity_radps[i] : 0.0;
    sent_[i] = std::clamp(v, -j.velocity_limit_radps, j.velocity_limit_radps);
    char item[64];
    // The server reads a hinge effector's value as a float (hingeeffector.cpp): the float
    // itself, in the 9 digits that give it back exactly, so that naowalk serve acts on what
    // naowalk's world acts on in process (sim::World rounds every command to a float).
    const float value = static_cast<float>(j.sign * sent_[i] + 0.0);
    const int n = std::snprintf(item, sizeof(item), "(%s %.9g)", j.effector.c_str(), static_cast<double>(value));
    if (n > 0) buffer_.append(item, static_cast<size_t>(std::min(n, static_cast<int>(sizeof(item)) - 1)));
  }
  buffer_ += "(syn)";
  return buffer_;
}

bool IsValidTeamName(const std::string& team) {
  if (team.empty() || team.size() > 64) return false;
  return std::all_of(team.begin(), team.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

}  // namespace naowalk::agent
