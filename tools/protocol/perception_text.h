// A perception of rcssserver3d 0.7.3 as values in the server's own units and frames (deg, deg/s,
// m/s^2, m, N; torso and foot bodies x right, y forward, z up), and the writer that turns them
// into the server's exact text: the element order of its scene graph, two decimals everywhere,
// single spaces inside lists and none between the top-level lists (checked against the real
// server's transcripts, ../shared/simspark/transcripts/). Std only.
//
// Order, robot type 0: (time)(GS)(GYR)(ACC)(HJ hj1)(HJ hj2)[(See)](HJ raj1..4)(HJ laj1..4)
// (HJ rlj1..5)[(FRP rf)](HJ rlj6)(HJ llj1..5)[(FRP lf)](HJ llj6); type 4 adds [(FRP rf1)](HJ rlj7)
// after rlj6 and [(FRP lf1)](HJ llj7) after llj6.
#pragma once

#include <array>
#include <string_view>

#include "tools/protocol/names.h"
#include "tools/protocol/sexp.h"

namespace naowalk::protocol {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// GS: (GS [(unum N) (team left|right)] (sl 0) (sr 0) (t GAME_TIME) (pm MODE)). The server names
// unum and team once, in the first perception after the init's cycle.
struct GameStateText {
  bool identity = false;
  int unum = 0;
  bool team_left = true;
  int score_left = 0, score_right = 0;
  double game_time_s = 0.0;
  PlayMode play_mode = PlayMode::kBeforeKickOff;
};

// (FRP (n NAME) (c X Y Z) (f X Y Z)): the centre of pressure relative to the body's centre (m)
// and the force (N), in the body's frame; sent only while the body touches something.
struct FrpText {
  bool present = false;
  Vec3 c_m, f_n;
};

// A point of a See in the camera's polar coordinates: distance (m), horizontal and vertical
// angle (deg; positive to the left and up).
struct Polar {
  double distance_m = 0.0, horizontal_deg = 0.0, vertical_deg = 0.0;
};
// (NAME (pol D H V)): a flag (F1L, F2L, F1R, F2R), a goal post (G1L, G2L, G1R, G2R) or the ball (B).
struct SeenObject {
  std::string_view name;
  Polar pol;
};
// (L (pol D H V) (pol D H V)): the visible part of a field line, its two ends.
struct SeenLine {
  Polar a, b;
};

// (P (team NAME) (id N) (PART (pol D H V)) ...): a robot's body parts in view, in the order of
// its scene graph (head, rlowerarm, llowerarm, rfoot, lfoot); the camera sees its own robot's
// too, all but what lies within 0.1 m of it (its own head).
struct SeenPlayer {
  static constexpr int kMaxParts = 5;
  std::string_view team;
  int id = 0;
  int part_count = 0;
  std::array<SeenObject, kMaxParts> parts;
};

// The head camera's (See ...) in the server's order: objects (the goal posts' and corners' flags,
// then the ball), players, then (mypos X Y Z) and (myorien DEG) when the scene enables them
// (field frame, m and deg), then lines.
struct SeeText {
  static constexpr int kMaxObjects = 12;
  static constexpr int kMaxPlayers = 4;
  static constexpr int kMaxLines = 32;
  bool present = false;
  int object_count = 0, player_count = 0, line_count = 0;
  std::array<SeenObject, kMaxObjects> objects;
  std::array<SeenPlayer, kMaxPlayers> players;
  bool has_mypos = false, has_myorien = false;
  Vec3 mypos_m;
  double myorien_deg = 0.0;
  std::array<SeenLine, kMaxLines> lines;
};

// (hear TEAM TIME self MESSAGE): the agent's own say, heard in the second perception after it
// (a teammate's would name its direction instead of self; naowalk serve plays one agent).
struct HearText {
  bool present = false;
  std::string_view team, message;
  double game_time_s = 0.0;
};

struct PerceptionText {
  double now_s = 0.0;  // (time (now X))
  GameStateText gs;
  HearText hear;                               // right after GS
  Vec3 gyr_degps, acc_mps2;                    // (GYR (n torso) (rt ...)), (ACC (n torso) (a ...))
  std::array<double, kMaxJoints> hinge_deg{};  // (HJ (n NAME) (ax DEG)), JointsOfType order
  std::array<FrpText, 4> frp;                  // kFrpNames order: lf, rf, lf1, rf1
  SeeText see;
};

// Writes PerceptionText as the server does for one robot type. Reuses its buffer: no
// allocation after the first message.
class PerceptionWriter {
 public:
  // Throws std::out_of_range for a robot type other than 0..4.
  explicit PerceptionWriter(int robot_type);
  // The message (valid until the next call). Values are printed with %.2f; a non-finite value
  // as 0.00 (the server never sends one).
  std::string_view Write(const PerceptionText& p);

 private:
  void WriteHinge(int index, const PerceptionText& p);
  void WriteFrp(int index, const PerceptionText& p);
  const JointName* joints_ = nullptr;
  int joint_count_ = 0;
  SexpWriter out_;
};

// Reads a perception of `robot_type` back into values: time, GS, GYR, ACC, every HJ of the type,
// FRP, a See's objects, players, lines, mypos and myorien, and an own hear (the names point into
// the message). false on a malformed message or a missing or unknown element; error() names it.
// The round trip Write(Parse(m)) == m holds for every server message of one agent (protocol_test).
class PerceptionTextParser {
 public:
  explicit PerceptionTextParser(int robot_type);
  bool Parse(std::string_view message, PerceptionText* out);
  const std::string& error() const { return error_; }

 private:
  bool Fail(std::string_view what);
  const JointName* joints_ = nullptr;
  int joint_count_ = 0;
  SexpParser sexp_;
  std::string error_;
};

}  // namespace naowalk::protocol
