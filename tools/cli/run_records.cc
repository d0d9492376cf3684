// What the commands write about a run's policy (tools/cli/commands.h): the keys of
// loop::PolicyKeys in summaries and effective configurations.
#include "sim/strict_yaml.h"
#include "tools/cli/commands.h"

namespace naowalk::cli {

std::optional<loop::PolicyRecord> PolicyRecordOption(const CommandLine& a) {
  if (!a.Declares("policy") || !a.Has("policy")) return std::nullopt;
  return loop::RecordPolicy(ConfigOption(a, "policy"));  // the file PolicyOption loads
}

void AddPolicyKeys(const std::optional<loop::PolicyRecord>& record, common::Summary& summary) {
  for (const auto& [key, value] : loop::PolicyKeys(record)) summary.Add(key, value);
}

void AddPolicyKeys(const std::optional<loop::PolicyRecord>& record, sim::YamlWriter& writer) {
  for (const auto& [key, value] : loop::PolicyKeys(record)) writer.Key(key, value);
}

}  // namespace naowalk::cli
