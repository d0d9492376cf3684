#include "tools/loop/policy_record.h"

#include <cstdio>

#include "tools/common/atomic_file.h"
#include "tools/common/fnv1a.h"

namespace naowalk::loop {

uint64_t PolicyDigest(const std::string& path) { return common::Fnv1a64(common::ReadFile(path)); }

PolicyRecord RecordPolicy(const std::string& path) { return PolicyRecord{path, PolicyDigest(path)}; }

std::optional<PolicyRecord> RecordPolicy(const MlpPolicy* policy) {
  if (!policy) return std::nullopt;
  return RecordPolicy(policy->source());
}

std::vector<std::pair<std::string, std::string>> PolicyKeys(const std::optional<PolicyRecord>& record) {
  if (!record) return {{"policy", "none"}};
  char digest[32];
  std::snprintf(digest, sizeof(digest), "%016llx", static_cast<unsigned long long>(record->digest));
  return {{"policy", record->path}, {"policy_digest", digest}};
}

}  // namespace naowalk::loop
