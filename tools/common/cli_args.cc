#include "tools/common/cli_args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "tools/common/summary.h"

namespace naowalk::common {

CliArgs::CliArgs(const std::string& command, const std::vector<std::string>& args,
                 const std::set<std::string>& value_options, const std::set<std::string>& flags)
    : command_(command) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") throw HelpRequested();
    // The value of "--name value" is skipped: "--log -h" names a file.
    if (args[i].rfind("--", 0) == 0 && args[i].find('=') == std::string::npos && value_options.count(args[i].substr(2)))
      ++i;
  }
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (flags.count(name)) {
      if (inline_value) Fail(name, "no value", QuoteInput(value));
      flags_.insert(name);
    } else if (value_options.count(name)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) Fail(name, "a value", "the end of the command line");
        value = args[++i];
      }
      if (values_.count(name)) Fail(name, "the option once", "it twice");
      values_[name] = value;
    } else {
      std::string known;
      for (const auto& o : value_options) known += " --" + o;
      for (const auto& f : flags) known += " --" + f;
      throw UsageError("naowalk " + command_ + ": expected one of the options" + known +
                       ", got unknown option " + QuoteInput(a));
    }
  }
}

void CliArgs::Fail(const std::string& name, const std::string& expected, const std::string& got) const {
  throw UsageError("naowalk " + command_ + ": --" + name + ": expected " + expected + ", got " + got);
}

bool CliArgs::Flag(const std::string& name) const { return flags_.count(name) > 0; }
bool CliArgs::Has(const std::string& name) const { return values_.count(name) > 0 || Flag(name); }

std::optional<std::string> CliArgs::OptionalString(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  if (it->second.empty()) Fail(name, "a non-empty value", "an empty string");
  return it->second;
}

std::string CliArgs::String(const std::string& name, const std::string& fallback) const {
  return OptionalString(name).value_or(fallback);
}

double CliArgs::Number(const std::string& name, double fallback, double min, double max) const {
  const auto s = OptionalString(name);
  if (!s) return fallback;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s->c_str(), &end);
  const std::string expected = "a number in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (end != s->c_str() + s->size() || errno == ERANGE || !std::isfinite(v) || v < min || v > max)
    Fail(name, expected, QuoteInput(*s));
  return v;
}

long long CliArgs::Integer(const std::string& name, long long fallback, long long min, long long max) const {
  const auto s = OptionalString(name);
  if (!s) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s->c_str(), &end, 10);
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (end != s->c_str() + s->size() || errno == ERANGE || v < min || v > max)
    Fail(name, expected, QuoteInput(*s));
  return v;
}

}  // namespace naowalk::common
