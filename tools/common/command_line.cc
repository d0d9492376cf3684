#include "tools/common/command_line.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "tools/common/summary.h"

namespace naowalk::common {
namespace {

// Option names and their help start in the first column, the help text in column 22: the
// widest option, "--frame T OUT.png", leaves two spaces.
constexpr size_t kHelpColumn = 21;
// Help lines end by column 80; longer text wraps between words.
constexpr size_t kHelpWidth = 80;

// `text` wrapped between words into lines of at most `width` characters (a longer word stays
// whole); its own line breaks are kept.
std::vector<std::string> WrapWords(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::istringstream paragraphs(text);
  std::string paragraph;
  while (std::getline(paragraphs, paragraph)) {
    std::istringstream words(paragraph);
    std::string word, line;
    while (words >> word) {
      if (!line.empty() && line.size() + 1 + word.size() > width) {
        lines.push_back(line);
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    lines.push_back(line);
  }
  return lines;
}

enum class Kind { kText, kNumber, kInteger, kChoice, kNumberAndPath, kFlag };

struct Decl {
  std::string name;        // without "--"
  std::string value_name;  // "" for a flag
  std::string help;
  Kind kind = Kind::kText;
  CLI::Option* option = nullptr;
  std::string required;  // what a required option takes; "" if optional
};

// Text of a number or integer parsed whole, or nullopt.
std::optional<double> ParseNumber(const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> ParseInteger(const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return v;
}

// CLI11 validators: an empty string accepts the value, any other text is the error after
// "--name: ".
CLI::Validator NonEmpty() {
  return CLI::Validator(
      [](std::string& s) { return s.empty() ? std::string("expected a non-empty value, got an empty string") : ""; },
      "", "non-empty");
}

CLI::Validator NumberIn(double min, double max) {
  const std::string expected = "a number in [" + FormatDouble(min) + ", " + FormatDouble(max) + "]";
  return CLI::Validator(
      [=](std::string& s) {
        const auto v = ParseNumber(s);
        return v && *v >= min && *v <= max ? std::string() : "expected " + expected + ", got " + QuoteInput(s);
      },
      "", "number");
}

CLI::Validator IntegerIn(long long min, long long max) {
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [=](std::string& s) {
        const auto v = ParseInteger(s);
        return v && *v >= min && *v <= max ? std::string() : "expected " + expected + ", got " + QuoteInput(s);
      },
      "", "integer");
}

CLI::Validator OneOf(const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  return CLI::Validator(
      [=](std::string& s) {
        return std::find(choices.begin(), choices.end(), s) != choices.end()
                   ? std::string()
                   : "expected one of " + list + ", got " + (s.empty() ? std::string("nothing") : QuoteInput(s));
      },
      "", "choice");
}

std::string StripDashes(std::string name) {
  while (!name.empty() && name.front() == '-') name.erase(0, 1);
  return name;
}

}  // namespace

struct CommandLine::Impl {
  CLI::App app;
  std::string command, synopsis, summary;
  std::vector<Decl> decls;
  std::vector<std::pair<std::string, std::string>> exclusive;

  Impl(const std::string& c, const std::string& s, const std::string& sum)
      : app(sum, "naowalk " + c), command(c), synopsis(s), summary(sum) {}

  const Decl* Find(const std::string& name) const {
    for (const Decl& d : decls)
      if (d.name == name) return &d;
    return nullptr;
  }
  const Decl& Get(const std::string& name) const {
    const Decl* d = Find(name);
    if (!d) throw std::logic_error("naowalk " + command + ": no option --" + name + " was declared");
    return *d;
  }
  std::string Prefix() const { return "naowalk " + command + ": "; }
  [[noreturn]] void Fail(const std::string& name, const std::string& expected, const std::string& got) const {
    throw UsageError(Prefix() + "--" + name + ": expected " + expected + ", got " + got);
  }
  std::string KnownOptions() const {
    std::string known;
    for (const Decl& d : decls) known += " --" + d.name;
    return known;
  }
  // How many values one occurrence of the option takes.
  static size_t ValuesPerUse(const Decl& d) { return d.kind == Kind::kNumberAndPath ? 2 : 1; }

  std::string HelpText() const {
    std::ostringstream o;
    const std::vector<std::string> usage = WrapWords("usage: naowalk " + command + " " + synopsis, kHelpWidth);
    for (size_t i = 0; i < usage.size(); ++i) o << (i ? "         " : "") << usage[i] << "\n";
    for (const std::string& line : WrapWords(summary, kHelpWidth)) o << line << "\n";
    o << "\noptions:\n";
    for (const Decl& d : decls)
      CLI::detail::format_help(o, "--" + d.name + (d.value_name.empty() ? "" : " " + d.value_name), Wrapped(d.help),
                               kHelpColumn);
    CLI::detail::format_help(o, "--help, -h", "this help", kHelpColumn);
    return o.str();
  }
  // An option's help, wrapped to end by kHelpWidth beside the help column.
  static std::string Wrapped(const std::string& help) {
    std::string out;
    for (const std::string& line : WrapWords(help, kHelpWidth - kHelpColumn - 1))
      out += (out.empty() ? "" : "\n") + line;
    return out;
  }

  CLI::Option& Add(const std::string& name, const std::string& value_name, const std::string& help, Kind kind) {
    Decl decl;
    decl.name = name;
    decl.value_name = value_name;
    decl.help = help;
    decl.kind = kind;
    if (Find(decl.name)) throw std::logic_error("naowalk " + command + ": --" + decl.name + " declared twice");
    CLI::Option* o = decl.kind == Kind::kFlag ? app.add_flag("--" + decl.name) : app.add_option("--" + decl.name);
    o->description(decl.help);
    if (decl.kind == Kind::kFlag) o->disable_flag_override();
    decl.option = o;
    decls.push_back(std::move(decl));
    return *o;
  }

  // One line for a CLI11 error, in naowalk's words. (By type: CLI11 names some errors after
  // the app, so get_name() does not tell them apart.)
  [[noreturn]] void Translate(const CLI::Error& e) const {
    const std::string what = e.what();
    if (dynamic_cast<const CLI::ValidationError*>(&e)) throw UsageError(Prefix() + what);  // "--name: expected ..."
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
      // CLI11 starts these with the option's name: "--seed: 1 required ...", "quiet was given ...".
      const size_t end = std::min(what.find(':'), what.find(' '));
      if (const Decl* d = Find(StripDashes(what.substr(0, end)))) {
        if (d->kind == Kind::kFlag) Fail(d->name, "no value", "one");
        const size_t per_use = ValuesPerUse(*d), given = d->option->results().size();
        if (given > per_use) Fail(d->name, "the option once", "it " + std::to_string(given / per_use) + " times");
        if (per_use == 1) Fail(d->name, "a value", "the end of the command line");
        Fail(d->name, std::to_string(per_use) + " values (" + d->value_name + ")",
             std::to_string(given) + " before the end of the command line");
      }
    }
    // CLI11 checks required and exclusive options before it reports unknown words; an unknown
    // word is the first thing to fix, as in "naowalk walk --no-such-option".
    const bool requirement = dynamic_cast<const CLI::RequiredError*>(&e) || dynamic_cast<const CLI::ExcludesError*>(&e);
    if (dynamic_cast<const CLI::ExtrasError*>(&e) || (requirement && !app.remaining().empty())) {
      const std::vector<std::string> rest = app.remaining();
      for (const std::string& word : rest)
        if (word.size() > 1 && word[0] == '-')
          throw UsageError(Prefix() + "expected one of the options" + KnownOptions() + ", got unknown option " +
                           QuoteInput(word));
      if (!rest.empty())
        throw UsageError(Prefix() + "expected one of the options" + KnownOptions() + ", got " + QuoteInput(rest[0]) +
                         ", which no option takes");
    }
    if (requirement) {
      for (const Decl& d : decls)
        if (!d.required.empty() && d.option->count() == 0) Fail(d.name, d.required, "nothing");
      for (const auto& [a, b] : exclusive)
        if (Get(a).option->count() > 0 && Get(b).option->count() > 0) Fail(a, "either --" + a + " or --" + b, "both");
    }
    throw UsageError(Prefix() + what);  // any other CLI11 error, in its own words
  }
};

CommandLine::CommandLine(const std::string& command, const std::string& synopsis, const std::string& summary)
    : impl_(std::make_unique<Impl>(command, synopsis, summary)) {
  impl_->app.set_help_flag("--help,-h", "this help");
  Impl* impl = impl_.get();  // stable: the Impl never moves
  impl_->app.formatter_fn([impl](const CLI::App*, std::string, CLI::AppFormatMode) { return impl->HelpText(); });
}

CommandLine::~CommandLine() = default;
CommandLine::CommandLine(CommandLine&&) noexcept = default;
CommandLine& CommandLine::operator=(CommandLine&&) noexcept = default;

CommandLine& CommandLine::AddText(const std::string& name, const std::string& value_name, const std::string& help) {
  impl_->Add(name, value_name, help, Kind::kText).check(NonEmpty());
  return *this;
}

CommandLine& CommandLine::AddNumber(const std::string& name, const std::string& value_name, const std::string& help,
                                    double min, double max) {
  impl_->Add(name, value_name, help, Kind::kNumber).check(NumberIn(min, max));
  return *this;
}

CommandLine& CommandLine::AddInteger(const std::string& name, const std::string& value_name, const std::string& help,
                                     long long min, long long max) {
  impl_->Add(name, value_name, help, Kind::kInteger).check(IntegerIn(min, max));
  return *this;
}

CommandLine& CommandLine::AddChoice(const std::string& name, const std::string& value_name, const std::string& help,
                                    const std::vector<std::string>& choices) {
  impl_->Add(name, value_name, help, Kind::kChoice).check(OneOf(choices));
  return *this;
}

CommandLine& CommandLine::AddNumberAndPath(const std::string& name, const std::string& value_names,
                                           const std::string& help, double min, double max) {
  CLI::Option& o = impl_->Add(name, value_names, help, Kind::kNumberAndPath);
  o.type_size(2);
  o.check(NumberIn(min, max).application_index(0));
  o.check(NonEmpty().application_index(1));
  return *this;
}

CommandLine& CommandLine::AddFlag(const std::string& name, const std::string& help) {
  impl_->Add(name, "", help, Kind::kFlag);
  return *this;
}

CommandLine& CommandLine::Required(const std::string& expected) {
  if (impl_->decls.empty()) throw std::logic_error("CommandLine::Required before any option");
  impl_->decls.back().required = expected;
  impl_->decls.back().option->required();
  return *this;
}

CommandLine& CommandLine::Exclusive(const std::string& a, const std::string& b) {
  impl_->Get(a).option->excludes(impl_->Get(b).option);
  impl_->exclusive.emplace_back(a, b);
  return *this;
}

void CommandLine::Parse(const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    impl_->app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    throw HelpRequested();
  } catch (const CLI::Error& e) {
    // CLI11 checks values before it looks at --help; naowalk's help wins over every error.
    const CLI::Option* help = impl_->app.get_help_ptr();
    if (help && help->count() > 0) throw HelpRequested();
    impl_->Translate(e);
  }
}

std::string CommandLine::Help() const { return impl_->HelpText(); }
const std::string& CommandLine::command() const { return impl_->command; }
const std::string& CommandLine::summary() const { return impl_->summary; }

bool CommandLine::Declares(const std::string& name) const { return impl_->Find(name) != nullptr; }

bool CommandLine::Has(const std::string& name) const { return impl_->Get(name).option->count() > 0; }

bool CommandLine::Flag(const std::string& name) const {
  const Decl& d = impl_->Get(name);
  if (d.kind != Kind::kFlag) throw std::logic_error("naowalk " + impl_->command + ": --" + name + " is not a flag");
  return d.option->count() > 0;
}

std::optional<std::string> CommandLine::OptionalString(const std::string& name) const {
  const Decl& d = impl_->Get(name);
  if (d.kind == Kind::kFlag || d.option->results().empty()) return std::nullopt;
  return d.option->results().front();
}

std::string CommandLine::String(const std::string& name, const std::string& fallback) const {
  return OptionalString(name).value_or(fallback);
}

double CommandLine::Number(const std::string& name, double fallback) const {
  const auto s = OptionalString(name);
  return s ? *ParseNumber(*s) : fallback;  // checked by NumberIn when parsed
}

long long CommandLine::Integer(const std::string& name, long long fallback) const {
  const auto s = OptionalString(name);
  return s ? *ParseInteger(*s) : fallback;  // checked by IntegerIn when parsed
}

std::string CommandLine::Path(const std::string& name) const {
  const Decl& d = impl_->Get(name);
  if (d.kind != Kind::kNumberAndPath)
    throw std::logic_error("naowalk " + impl_->command + ": --" + name + " takes no path");
  return d.option->results().size() == 2 ? d.option->results()[1] : "";
}

void CommandLine::Fail(const std::string& name, const std::string& expected, const std::string& got) const {
  impl_->Fail(name, expected, got);
}

}  // namespace naowalk::common
