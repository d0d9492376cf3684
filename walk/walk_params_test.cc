#include "walk/walk_params.h"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

namespace naowalk::walk {
namespace {

TEST(WalkParams, DefaultsValidate) { EXPECT_NO_THROW(WalkParams{}.Validate()); }

TEST(WalkParams, OutOfRangeMessageNamesFieldRangeAndValue) {
  WalkParams p;
  p.t_ss_s = 0.02;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "walk params: t_ss_s: expected a number in [0.04, 1] s, got 0.02");
  }
  WalkParams late;  // a gain the one-cycle-late servo cannot hold without the prediction
  late.servo_latency_compensation = false;
  late.servo_kp_per_s = 60.0;
  EXPECT_THROW(late.Validate(), std::invalid_argument);
  late.servo_latency_compensation = true;
  EXPECT_NO_THROW(late.Validate());
  WalkParams tall;
  tall.z0_torso_m = 0.40;  // inside its own range but a straight leg for type 0
  EXPECT_THROW(tall.Validate(), std::invalid_argument);
  tall.robot_type = 3;  // longer legs reach it
  EXPECT_NO_THROW(tall.Validate());
}

TEST(WalkParams, EveryFieldOutsideItsRangeIsRejected) {
  for (const ParamField& f : WalkParamFields()) {
    if (f.bool_member != nullptr) continue;  // a flag has no value outside its range
    WalkParams p;
    f.Set(p, f.max + 1.0);
    EXPECT_THROW(p.Validate(), std::invalid_argument) << f.name;
    WalkParams q;
    f.Set(q, f.min - 1.0);
    EXPECT_THROW(q.Validate(), std::invalid_argument) << f.name;
  }
}

TEST(WalkParams, GaNamesAndByNameAccess) {
  const std::vector<std::string> expected = {"step_x_m", "step_y_m",  "step_theta_rad", "z_swing_m",
                                             "t_ss_s",   "ti_to_rad", "a_z_m",          "a_to_rad"};
  const auto& ga = GaParamNames();
  ASSERT_EQ(ga.size(), expected.size());
  for (size_t i = 0; i < ga.size(); ++i) EXPECT_EQ(expected[i], ga[i]);
  WalkParams p;
  EXPECT_TRUE(SetParamByName(p, "t_ss_s", 0.3));
  EXPECT_DOUBLE_EQ(p.t_ss_s, 0.3);
  EXPECT_EQ(GetParamByName(p, "t_ss_s"), 0.3);
  EXPECT_FALSE(SetParamByName(p, "no_such_param", 1.0));
  EXPECT_FALSE(GetParamByName(p, "no_such_param").has_value());
  EXPECT_TRUE(SetParamByName(p, "robot_type", 3));
  EXPECT_EQ(p.robot_type, 3);
  EXPECT_FALSE(SetParamByName(p, "robot_type", 2.5));
  EXPECT_TRUE(SetParamByName(p, "servo_latency_compensation", 0.0));
  EXPECT_FALSE(p.servo_latency_compensation);
  EXPECT_FALSE(SetParamByName(p, "servo_latency_compensation", 0.5));  // a flag is 0 or 1
  EXPECT_FALSE(SetParamByName(p, "servo_latency_compensation", 2.0));
  // Names are unique and every field round-trips through the table.
  std::set<std::string> names;
  for (const ParamField& f : WalkParamFields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_TRUE(std::strlen(f.why) > 0);
    WalkParams r;
    const double v = f.int_member || f.bool_member ? 1.0 : 0.5 * (f.min + f.max);
    EXPECT_TRUE(SetParamByName(r, f.name, v));
    EXPECT_EQ(GetParamByName(r, f.name), v);
  }
}

}  // namespace
}  // namespace naowalk::walk
