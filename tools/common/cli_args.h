// Command-line options of the naowalk subcommands: "--name value" pairs and "--flag" switches.
// Every problem (unknown flag, missing value, wrong type, out of range) throws UsageError with
// one line naming the subcommand, the option, what was expected and what was found. "--help"
// or "-h" anywhere but as an option's value throws HelpRequested instead.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace naowalk::common {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The command line asks for the command's help: print it and exit 0.
class HelpRequested : public std::runtime_error {
 public:
  HelpRequested() : std::runtime_error("help requested") {}
};

class CliArgs {
 public:
  // `flags` take no value; every other "--name" takes exactly one value. Throws HelpRequested
  // before any UsageError, so "naowalk walk --bad --help" shows the help.
  CliArgs(const std::string& command, const std::vector<std::string>& args,
          const std::set<std::string>& value_options, const std::set<std::string>& flags);

  bool Flag(const std::string& name) const;
  bool Has(const std::string& name) const;
  std::string String(const std::string& name, const std::string& fallback) const;
  std::optional<std::string> OptionalString(const std::string& name) const;
  double Number(const std::string& name, double fallback, double min, double max) const;
  long long Integer(const std::string& name, long long fallback, long long min, long long max) const;
  // Positional words after the options (for example the PNG path of "--frame T OUT.png").
  const std::vector<std::string>& positional() const { return positional_; }
  [[noreturn]] void Fail(const std::string& name, const std::string& expected, const std::string& got) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace naowalk::common
