#include "tools/protocol/perception_text.h"

#include <charconv>
#include <cmath>
#include <string>

namespace naowalk::protocol {
namespace {

bool ToNumber(std::string_view text, double* value) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), *value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() && std::isfinite(*value);
}

}  // namespace

PerceptionWriter::PerceptionWriter(int robot_type) { joints_ = JointsOfType(robot_type, &joint_count_); }

void PerceptionWriter::WriteFrp(int index, const PerceptionText& p) {
  const FrpText& f = p.frp[static_cast<size_t>(index)];
  if (!f.present) return;
  out_.Open("FRP").Pair("n", kFrpNames[static_cast<size_t>(index)]);
  out_.Triple2("c", f.c_m.x, f.c_m.y, f.c_m.z).Triple2("f", f.f_n.x, f.f_n.y, f.f_n.z).Close();
}

void PerceptionWriter::WriteHinge(int index, const PerceptionText& p) {
  const std::string_view name = joints_[index].perceptor;
  // The foot's FRP comes before the ankle roll's HJ, the toe's before the toe's HJ.
  if (name == "rlj6") WriteFrp(1, p);
  if (name == "llj6") WriteFrp(0, p);
  if (name == "rlj7") WriteFrp(3, p);
  if (name == "llj7") WriteFrp(2, p);
  out_.Open("HJ").Pair("n", name).Pair2("ax", p.hinge_deg[static_cast<size_t>(index)]).Close();
  if (name == "hj2" && p.see.present) {
    const SeeText& see = p.see;
    auto pol = [this](const Polar& q) { out_.Triple2("pol", q.distance_m, q.horizontal_deg, q.vertical_deg); };
    out_.Open("See");
    for (int i = 0; i < see.object_count && i < SeeText::kMaxObjects; ++i) {
      out_.Open(see.objects[static_cast<size_t>(i)].name);
      pol(see.objects[static_cast<size_t>(i)].pol);
      out_.Close();
    }
    for (int i = 0; i < see.player_count && i < SeeText::kMaxPlayers; ++i) {
      const SeenPlayer& player = see.players[static_cast<size_t>(i)];
      out_.Open("P").Pair("team", player.team).Open("id").Integer(player.id).Close();
      for (int k = 0; k < player.part_count && k < SeenPlayer::kMaxParts; ++k) {
        out_.Open(player.parts[static_cast<size_t>(k)].name);
        pol(player.parts[static_cast<size_t>(k)].pol);
        out_.Close();
      }
      out_.Close();
    }
    if (see.has_mypos) out_.Triple2("mypos", see.mypos_m.x, see.mypos_m.y, see.mypos_m.z);
    if (see.has_myorien) out_.Pair2("myorien", see.myorien_deg);
    for (int i = 0; i < see.line_count && i < SeeText::kMaxLines; ++i) {
      out_.Open("L");
      pol(see.lines[static_cast<size_t>(i)].a);
      pol(see.lines[static_cast<size_t>(i)].b);
      out_.Close();
    }
    out_.Close();
  }
}

std::string_view PerceptionWriter::Write(const PerceptionText& p) {
  out_.Clear();
  out_.Open("time").Pair2("now", p.now_s).Close();
  out_.Open("GS");
  if (p.gs.identity) out_.Open("unum").Integer(p.gs.unum).Close().Pair("team", p.gs.team_left ? "left" : "right");
  out_.Open("sl").Integer(p.gs.score_left).Close().Open("sr").Integer(p.gs.score_right).Close();
  out_.Pair2("t", p.gs.game_time_s).Pair("pm", PlayModeName(p.gs.play_mode)).Close();
  if (p.hear.present)
    out_.Open("hear").Atom(p.hear.team).Fixed2(p.hear.game_time_s).Atom("self").Atom(p.hear.message).Close();
  out_.Open("GYR").Pair("n", "torso").Triple2("rt", p.gyr_degps.x, p.gyr_degps.y, p.gyr_degps.z).Close();
  out_.Open("ACC").Pair("n", "torso").Triple2("a", p.acc_mps2.x, p.acc_mps2.y, p.acc_mps2.z).Close();
  for (int j = 0; j < joint_count_; ++j) WriteHinge(j, p);
  return out_.text();
}

PerceptionTextParser::PerceptionTextParser(int robot_type) { joints_ = JointsOfType(robot_type, &joint_count_); }

bool PerceptionTextParser::Fail(std::string_view what) {
  error_ = std::string(what);
  return false;
}

bool PerceptionTextParser::Parse(std::string_view message, PerceptionText* out) {
  if (!sexp_.Parse(message)) return Fail(sexp_.error());
  *out = PerceptionText{};
  const SexpParser& s = sexp_;
  // The atoms after a list's name: (NAME A B C).
  auto numbers = [&](int list, double* v, int n) {
    int item = s.node(list).first_child >= 0 ? s.node(s.node(list).first_child).next : -1;
    for (int k = 0; k < n; ++k) {
      if (item < 0 || s.node(item).is_list || !ToNumber(s.node(item).atom, &v[k])) return false;
      item = s.node(item).next;
    }
    return item < 0;
  };
  auto vec = [&](int list, Vec3* v) {
    double a[3];
    if (!numbers(list, a, 3)) return false;
    *v = {a[0], a[1], a[2]};
    return true;
  };
  auto atom_of = [&](int list) {  // (KEY ATOM) -> ATOM
    const int item = s.node(list).first_child >= 0 ? s.node(s.node(list).first_child).next : -1;
    return item >= 0 && !s.node(item).is_list ? s.node(item).atom : std::string_view();
  };
  int hinges = 0;
  for (int top = s.first_top(); top >= 0; top = s.node(top).next) {
    const std::string_view name = ListName(s, s.node(top));
    const int first = s.node(top).first_child >= 0 ? s.node(s.node(top).first_child).next : -1;
    if (name == "time") {
      if (first < 0 || !numbers(first, &out->now_s, 1)) return Fail("time: expected (time (now X))");
    } else if (name == "GS") {
      for (int item = first; item >= 0; item = s.node(item).next) {
        const std::string_view key = ListName(s, s.node(item));
        double v = 0;
        if (key == "unum" && numbers(item, &v, 1)) {
          out->gs.identity = true;
          out->gs.unum = static_cast<int>(v);
        } else if (key == "team") {
          out->gs.team_left = atom_of(item) == "left";
        } else if (key == "sl" && numbers(item, &v, 1)) {
          out->gs.score_left = static_cast<int>(v);
        } else if (key == "sr" && numbers(item, &v, 1)) {
          out->gs.score_right = static_cast<int>(v);
        } else if (key == "t" && numbers(item, &v, 1)) {
          out->gs.game_time_s = v;
        } else if (key == "pm") {
          if (!ParsePlayMode(atom_of(item), &out->gs.play_mode)) return Fail("GS: unknown play mode");
        } else {
          return Fail("GS: unexpected part \"" + std::string(key) + "\"");
        }
      }
    } else if (name == "GYR" || name == "ACC") {
      const int values = first >= 0 ? s.node(first).next : -1;
      if (values < 0 || !vec(values, name == "GYR" ? &out->gyr_degps : &out->acc_mps2))
        return Fail(std::string(name) + ": expected (n torso) and three numbers");
    } else if (name == "HJ") {
      const std::string_view id = first >= 0 ? atom_of(first) : std::string_view();
      const int values = first >= 0 ? s.node(first).next : -1;
      int j = 0;
      while (j < joint_count_ && joints_[j].perceptor != id) ++j;
      if (j == joint_count_)
        return Fail("HJ: expected a perceptor of this robot type, got \"" + std::string(id) + "\"");
      if (values < 0 || !numbers(values, &out->hinge_deg[static_cast<size_t>(j)], 1))
        return Fail("HJ " + std::string(id) + ": expected (ax X)");
      ++hinges;
    } else if (name == "FRP") {
      const std::string_view id = first >= 0 ? atom_of(first) : std::string_view();
      size_t f = 0;
      while (f < kFrpNames.size() && kFrpNames[f] != id) ++f;
      const int c = first >= 0 ? s.node(first).next : -1;
      const int force = c >= 0 ? s.node(c).next : -1;
      if (f == kFrpNames.size() || force < 0 || !vec(c, &out->frp[f].c_m) || !vec(force, &out->frp[f].f_n))
        return Fail("FRP: expected (n lf|rf|lf1|rf1) (c X Y Z) (f X Y Z)");
      out->frp[f].present = true;
    } else if (name == "See") {
      out->see.present = true;
      SeeText& see = out->see;
      // (pol D H V) -> Polar
      auto polar = [&](int list, Polar* q) {
        double v[3];
        if (list < 0 || ListName(s, s.node(list)) != "pol" || !numbers(list, v, 3)) return false;
        *q = {v[0], v[1], v[2]};
        return true;
      };
      for (int item = first; item >= 0; item = s.node(item).next) {
        const std::string_view key = ListName(s, s.node(item));
        const int value = s.node(item).first_child >= 0 ? s.node(s.node(item).first_child).next : -1;
        if (key == "mypos") {
          see.has_mypos = vec(item, &see.mypos_m);
        } else if (key == "myorien") {
          see.has_myorien = numbers(item, &see.myorien_deg, 1);
        } else if (key == "L") {
          SeenLine l;
          if (see.line_count == SeeText::kMaxLines || !polar(value, &l.a) ||
              !polar(value >= 0 ? s.node(value).next : -1, &l.b))
            return Fail("See: expected at most 32 lines (L (pol D H V) (pol D H V))");
          see.lines[static_cast<size_t>(see.line_count++)] = l;
        } else if (key == "P") {
          if (see.player_count == SeeText::kMaxPlayers)
            return Fail("See: expected at most " + std::to_string(SeeText::kMaxPlayers) + " players (P ...)");
          SeenPlayer& player = see.players[static_cast<size_t>(see.player_count++)];
          player = SeenPlayer{};
          for (int field = value; field >= 0; field = s.node(field).next) {
            const std::string_view part = ListName(s, s.node(field));
            const int inner = s.node(field).first_child >= 0 ? s.node(s.node(field).first_child).next : -1;
            if (part == "team") {
              player.team = atom_of(field);
            } else if (part == "id") {
              double id = 0;
              if (!numbers(field, &id, 1)) return Fail("See: P: expected (id N)");
              player.id = static_cast<int>(id);
            } else {
              SeenObject o;
              o.name = part;
              if (player.part_count == SeenPlayer::kMaxParts || !polar(inner, &o.pol))
                return Fail("See: P: expected (team NAME) (id N) and at most 5 parts (NAME (pol D H V)), got " +
                            std::string(part));
              player.parts[static_cast<size_t>(player.part_count++)] = o;
            }
          }
        } else {
          SeenObject o;
          o.name = key;
          if (see.object_count == SeeText::kMaxObjects || !polar(value, &o.pol))
            return Fail("See: expected at most 12 objects (NAME (pol D H V)), got " + std::string(key));
          see.objects[static_cast<size_t>(see.object_count++)] = o;
        }
      }
    } else if (name == "hear") {
      // (hear TEAM TIME self MESSAGE); another agent's (with a direction) is skipped.
      const int time = first >= 0 ? s.node(first).next : -1;
      const int who = time >= 0 ? s.node(time).next : -1;
      const int message = who >= 0 ? s.node(who).next : -1;
      if (message < 0 || s.node(first).is_list || s.node(who).is_list || s.node(message).is_list)
        return Fail("hear: expected (hear TEAM TIME self|DIRECTION MESSAGE)");
      if (s.node(who).atom == "self") {
        out->hear.present = true;
        out->hear.team = s.node(first).atom;
        out->hear.message = s.node(message).atom;
        if (!ToNumber(s.node(time).atom, &out->hear.game_time_s)) return Fail("hear: expected a game time");
      }
    } else {
      return Fail("unexpected element \"" + std::string(name) + "\"");
    }
  }
  if (hinges != joint_count_)
    return Fail("expected " + std::to_string(joint_count_) + " HJ, got " + std::to_string(hinges));
  return true;
}

}  // namespace naowalk::protocol
