// The command line of one naowalk subcommand, parsed with CLI11. Its declarations are the one
// source of the parser, the checks of every value and the help ("naowalk <command> --help"):
//
//   CommandLine c("lqg", "--experiment kalman|tracking [options]", "Runs ...");
//   c.AddChoice("experiment", "E", "kalman (...) or tracking (...)", {"kalman", "tracking"}).Required("...");
//   c.AddInteger("seed", "N", "seed of the noise (default 1)", 0, 1LL << 62);
//   c.Parse(words);
//   const long long seed = c.Integer("seed", 1);
//
// Every problem (unknown option, missing value, wrong type, out of range, an option twice,
// options that exclude each other, a missing required option) throws UsageError with one line
// naming the subcommand and the option, what was expected and what was found, for example
// `naowalk stand: --seconds: expected a number in [0, 36000], got "abc"`.
// "--help" or "-h" (other than as an option's value) throws HelpRequested instead, whatever
// else is wrong. CLI11 stays inside command_line.cc.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace naowalk::common {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The command line asks for the command's help: print CommandLine::Help() and exit 0.
class HelpRequested : public std::runtime_error {
 public:
  HelpRequested() : std::runtime_error("help requested") {}
};

class CommandLine {
 public:
  // `synopsis` follows "usage: naowalk <command> " in the help; `summary` is one line.
  CommandLine(const std::string& command, const std::string& synopsis, const std::string& summary);
  ~CommandLine();
  CommandLine(CommandLine&&) noexcept;
  CommandLine& operator=(CommandLine&&) noexcept;

  // Declarations, in the order the help lists them. `name` is without "--"; `value_name` is
  // the word the help shows after it ("F", "OUT.csv"); `help` may hold several lines.
  // "--name VALUE" with any non-empty text.
  CommandLine& AddText(const std::string& name, const std::string& value_name, const std::string& help);
  // A finite number in [min, max].
  CommandLine& AddNumber(const std::string& name, const std::string& value_name, const std::string& help, double min,
                         double max);
  // A decimal integer in [min, max].
  CommandLine& AddInteger(const std::string& name, const std::string& value_name, const std::string& help,
                          long long min, long long max);
  // One of `choices`, spelled exactly.
  CommandLine& AddChoice(const std::string& name, const std::string& value_name, const std::string& help,
                         const std::vector<std::string>& choices);
  // "--name T PATH": a number in [min, max], then a non-empty path ("--frame T OUT.png").
  CommandLine& AddNumberAndPath(const std::string& name, const std::string& value_names, const std::string& help,
                                double min, double max);
  // "--name" without a value.
  CommandLine& AddFlag(const std::string& name, const std::string& help);
  // The option declared last must be given; `expected` says what it takes, for the error
  // "--scenario: expected a scenario name (forward, omni, ...), got nothing".
  CommandLine& Required(const std::string& expected);
  // `a` and `b` may not be given together: "--a: expected either --a or --b, got both".
  CommandLine& Exclusive(const std::string& a, const std::string& b);

  // Parses the words after the command's name. Throws HelpRequested or UsageError.
  void Parse(const std::vector<std::string>& args);

  // "usage: naowalk <command> <synopsis>", the summary, then every option with its help.
  std::string Help() const;
  const std::string& command() const;
  const std::string& summary() const;

  // Results, after Parse(); the values have passed their checks. A name that was not declared
  // (or of the wrong kind) throws std::logic_error: a bug, not bad input.
  bool Declares(const std::string& name) const;  // the command has the option
  bool Has(const std::string& name) const;       // the option or flag was given
  bool Flag(const std::string& name) const;
  std::string String(const std::string& name, const std::string& fallback) const;
  std::optional<std::string> OptionalString(const std::string& name) const;
  double Number(const std::string& name, double fallback) const;
  long long Integer(const std::string& name, long long fallback) const;
  // The path of an AddNumberAndPath option ("" when not given); Number() gives its number.
  std::string Path(const std::string& name) const;

  // Throws UsageError "naowalk <command>: --<name>: expected <expected>, got <got>", for the
  // checks that need more than the command line (a time beyond the run, a bad team name).
  [[noreturn]] void Fail(const std::string& name, const std::string& expected, const std::string& got) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace naowalk::common
