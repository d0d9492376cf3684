// What every record of a run says about its learned residual (--policy): the policy file and a
// digest of its bytes, so that a run with a residual never reads as its bare controller
// (controller: paper). effective.yaml, report.json and the walk, push, optimize, tune and agent
// summaries all carry the same two keys, made here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tools/loop/mlp_policy.h"

namespace naowalk::loop {

struct PolicyRecord {
  std::string path;     // the file the run loaded, as resolved (a name in configs/ made a path)
  uint64_t digest = 0;  // 64-bit FNV-1a of the file's bytes (tools/common/fnv1a.h)
};

// The digest of the file at `path`; throws std::runtime_error naming the path if it cannot be
// read.
uint64_t PolicyDigest(const std::string& path);
// The record of the policy file at `path` (reads it once).
PolicyRecord RecordPolicy(const std::string& path);
// The record of a loaded policy (its source() file), or nullopt for none (a null pointer).
std::optional<PolicyRecord> RecordPolicy(const MlpPolicy* policy);

// The keys of a record, in order: policy (the path, or "none" for a run without a policy) and,
// with a policy only, policy_digest (16 hex digits). One rule for every record of a run.
std::vector<std::pair<std::string, std::string>> PolicyKeys(const std::optional<PolicyRecord>& record);

}  // namespace naowalk::loop
