// The record of a run's policy: the file's path and the FNV-1a digest of its bytes.
#include "tools/loop/policy_record.h"

#include <gtest/gtest.h>

#include <string>

#include "tools/common/atomic_file.h"
#include "tools/common/fnv1a.h"

namespace naowalk::loop {
namespace {

TEST(PolicyRecord, IsThePathAndTheDigestOfTheFilesBytes) {
  const std::string path = std::string(NAOWALK_SOURCE_DIR) + "/configs/policies/push_residual.yaml";
  const PolicyRecord r = RecordPolicy(path);
  EXPECT_EQ(r.path, path);
  EXPECT_EQ(r.digest, common::Fnv1a64(common::ReadFile(path)));
  const MlpPolicy policy = MlpPolicy::Load(path);
  ASSERT_TRUE(RecordPolicy(&policy).has_value());
  EXPECT_EQ(RecordPolicy(&policy)->digest, r.digest);
  EXPECT_FALSE(RecordPolicy(static_cast<const MlpPolicy*>(nullptr)).has_value());

  // FNV-1a 64 of "a": the published test vector.
  const std::string a = ::testing::TempDir() + "/a.txt";
  common::WriteFileAtomically(a, "a");
  EXPECT_EQ(PolicyDigest(a), 0xaf63dc4c8601ec8cull);
  const auto keys = PolicyKeys(RecordPolicy(a));
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0], (std::pair<std::string, std::string>{"policy", a}));
  EXPECT_EQ(keys[1], (std::pair<std::string, std::string>{"policy_digest", "af63dc4c8601ec8c"}));
  // Without a policy: "none" and no digest.
  const auto none = PolicyKeys(std::nullopt);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0], (std::pair<std::string, std::string>{"policy", "none"}));
  EXPECT_THROW(PolicyDigest(::testing::TempDir() + "/absent.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace naowalk::loop
