#include "tools/protocol/messages_in.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace naowalk::protocol {
namespace {

// The items of a list after its name.
int FirstArgument(const SexpParser& p, const SexpNode& list) {
  return list.first_child >= 0 ? p.node(list.first_child).next : -1;
}

bool Number(std::string_view text, double* value) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), *value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() && std::isfinite(*value);
}

// (KEY X Y ...) with `n` numbers, at most `n`, at least `min`; returns how many were read, -1 if bad.
int Numbers(const SexpParser& p, const SexpNode& list, double* v, int n, int min) {
  int k = 0;
  for (int item = FirstArgument(p, list); item >= 0; item = p.node(item).next, ++k) {
    if (k == n || p.node(item).is_list || !Number(p.node(item).atom, &v[k])) return -1;
  }
  return k >= min ? k : -1;
}

std::string Quote(std::string_view text, size_t offset) { return "\"" + Excerpt(text, offset) + "\""; }

}  // namespace

void AgentMessageParser::SetRobotType(int robot_type) {
  robot_type_ = robot_type;
  joints_ = robot_type >= 0 ? JointsOfType(robot_type, &joint_count_) : nullptr;
  if (robot_type < 0) joint_count_ = 0;
}

bool AgentMessageParser::Parse(std::string_view message, AgentCommands* out) {
  problems_.clear();
  *out = AgentCommands{};
  if (sexp_.Parse(message)) {
    Read(sexp_, message, out);
    return true;
  }
  // As the server: a stray ")" ends the message there, what came before it stands; any other
  // malformed message is dropped whole.
  const bool stray = sexp_.stray_close();
  const std::string_view head = message.substr(0, sexp_.error_offset());
  if (stray && !head.empty() && prefix_.Parse(head)) {
    problems_.push_back("malformed message: " + sexp_.error() + "; acting on the " + std::to_string(head.size()) +
                        " bytes before it, ignoring the rest");
    Read(prefix_, message, out);
    return true;
  }
  problems_.push_back("malformed message, ignored whole (its (syn) too): " + sexp_.error());
  return false;
}

void AgentMessageParser::Read(const SexpParser& p, std::string_view text, AgentCommands* out) {
  for (int i = p.first_top(); i >= 0; i = p.node(i).next) {
    const SexpNode& list = p.node(i);
    const std::string_view name = ListName(p, list);
    const int arg = FirstArgument(p, list);
    if (name == "syn") {
      out->syn = true;
    } else if (name == "say") {
      out->say = true;
      const bool one_atom = arg >= 0 && !p.node(arg).is_list && p.node(arg).next < 0;
      out->say_message = one_atom ? p.node(arg).atom : std::string_view();
    } else if (name == "scene") {
      if (arg < 0 || p.node(arg).is_list) {
        problems_.push_back("scene: expected (scene PATH [TYPE]), got " + Quote(text, list.offset));
        continue;
      }
      out->scene = true;
      out->scene_path = p.node(arg).atom;
      const int type = p.node(arg).next;
      out->scene_type = type >= 0 && !p.node(type).is_list ? p.node(type).atom : std::string_view();
    } else if (name == "init") {
      bool ok = false;
      for (int item = arg; item >= 0; item = p.node(item).next) {
        const std::string_view key = ListName(p, p.node(item));
        const int value = FirstArgument(p, p.node(item));
        if (value < 0 || p.node(value).is_list) continue;
        double v = 0.0;
        if (key == "unum" && Number(p.node(value).atom, &v)) {
          out->unum = static_cast<int>(v);
          ok = true;
        } else if (key == "teamname") {
          out->team = p.node(value).atom;
        }
      }
      if (!ok) {
        problems_.push_back("init: expected (init (unum N) (teamname NAME)), got " + Quote(text, list.offset));
        continue;
      }
      out->init = true;
    } else if (name == "beam") {
      double v[3];
      if (Numbers(p, list, v, 3, 3) < 0) {
        problems_.push_back("beam: expected (beam X Y DEG), got " + Quote(text, list.offset));
        continue;
      }
      out->beam = true;
      out->beam_x_m = v[0];
      out->beam_y_m = v[1];
      out->beam_deg = v[2];
    } else {
      int j = 0;
      while (j < joint_count_ && joints_[j].effector != name) ++j;
      if (j == joint_count_) {
        const bool toe = name == "lle7" || name == "rle7";
        problems_.push_back("unknown effector " + Quote(text, list.offset) + ", ignored: expected " +
                            (toe ? std::string("a hinge of robot type ") + std::to_string(robot_type_) +
                                       " (the toes lle7, rle7 are type 4's)"
                                 : std::string("scene, init, beam, say, syn or a hinge effector (he1, lae1, ...)")));
        continue;
      }
      // The server reads the value with atof(): anything that is no number is 0.
      double v = 0.0;
      const bool one = arg >= 0 && !p.node(arg).is_list && p.node(arg).next < 0;
      if (!one || !Number(p.node(arg).atom, &v)) {
        problems_.push_back(std::string(name) + ": expected one finite number (rad/s), got " +
                            Quote(text, list.offset) + "; read as 0, as the server's atof()");
        v = 0.0;
      }
      out->velocity_radps[static_cast<size_t>(j)] = v;
      out->velocity_set[static_cast<size_t>(j)] = true;
    }
  }
}

bool TrainerMessageParser::Parse(std::string_view message, std::vector<TrainerCommand>* out) {
  problems_.clear();
  out->clear();
  if (!sexp_.Parse(message)) {
    problems_.push_back("malformed trainer message, ignored: " + sexp_.error());
    return false;
  }
  const SexpParser& p = sexp_;
  for (int i = p.first_top(); i >= 0; i = p.node(i).next) {
    const SexpNode& list = p.node(i);
    const std::string_view name = ListName(p, list);
    const int arg = FirstArgument(p, list);
    const std::string_view atom = arg >= 0 && !p.node(arg).is_list ? p.node(arg).atom : std::string_view();
    TrainerCommand c;
    if (name == "playMode") {
      c.kind = TrainerCommand::Kind::kPlayMode;
      if (!ParsePlayMode(atom, &c.play_mode)) {
        problems_.push_back("playMode: expected BeforeKickOff, KickOff_Left, KickOff_Right, PlayOn or GameOver, got " +
                            Quote(message, list.offset));
        continue;
      }
    } else if (name == "kickOff") {
      c.kind = TrainerCommand::Kind::kKickOff;
      if (atom != "Left" && atom != "Right") {
        problems_.push_back("kickOff: expected Left or Right, got " + Quote(message, list.offset));
        continue;
      }
      c.play_mode = atom == "Left" ? PlayMode::kKickOffLeft : PlayMode::kKickOffRight;
    } else if (name == "killsim") {
      c.kind = TrainerCommand::Kind::kKillSim;
    } else if (name == "agent" || name == "ball") {
      c.kind = name == "agent" ? TrainerCommand::Kind::kMoveAgent : TrainerCommand::Kind::kBall;
      bool ok = true;
      for (int item = arg; item >= 0 && ok; item = p.node(item).next) {
        const SexpNode& part = p.node(item);
        const std::string_view key = ListName(p, part);
        double v[4];
        const int first = FirstArgument(p, part);
        const std::string_view value = first >= 0 && !p.node(first).is_list ? p.node(first).atom : std::string_view();
        if (key == "unum" && c.kind == TrainerCommand::Kind::kMoveAgent && Numbers(p, part, v, 1, 1) == 1) {
          c.unum = static_cast<int>(v[0]);
        } else if (key == "team" && c.kind == TrainerCommand::Kind::kMoveAgent &&
                   (value == "Left" || value == "Right")) {
          c.team_left = value == "Left";
        } else if (key == "pos" && Numbers(p, part, v, 3, 3) == 3) {
          c.has_pos = true;
          c.pos = {v[0], v[1], v[2]};
        } else if (key == "move" && c.kind == TrainerCommand::Kind::kMoveAgent) {
          const int n = Numbers(p, part, v, 4, 3);
          ok = n >= 3;
          c.has_pos = ok;
          c.pos = {v[0], v[1], v[2]};
          c.has_rotation = n == 4;
          c.rotation_deg = n == 4 ? v[3] : 0.0;
        } else if (key == "vel" && Numbers(p, part, v, 3, 3) == 3) {
          c.has_vel = true;
          c.vel = {v[0], v[1], v[2]};
        } else {
          ok = false;
        }
        if (!ok)
          problems_.push_back(std::string(name) + ": expected " +
                              (name == "agent" ? "(unum N), (team Left|Right), (move X Y Z [DEG]), (pos X Y Z)"
                                               : "(pos X Y Z), (vel X Y Z)") +
                              ", got " + Quote(message, part.offset) + "; the command is ignored");
      }
      if (!ok) continue;
    } else {
      problems_.push_back("unknown trainer command " + Quote(message, list.offset) +
                          ", ignored: expected playMode, kickOff, agent, ball or killsim");
      continue;
    }
    out->push_back(c);
  }
  return true;
}

}  // namespace naowalk::protocol
