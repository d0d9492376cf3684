#include "tools/loop/golden_run.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "tools/common/summary.h"

namespace naowalk::loop {
namespace {

using common::FormatDouble;

constexpr const char* kTitle = "# naowalk golden run";
constexpr const char* kSummaryKeys[] = {"fell", "steps", "sim_time_s", "trajectory_hash"};

std::string Quoted(const std::string& s) {
  constexpr size_t kMaxShown = 60;
  return "\"" + (s.size() > kMaxShown ? s.substr(0, kMaxShown) + "..." : s) + "\"";
}

// Reports one line of the file.
struct LineError {
  const std::string& source;
  size_t line;
  [[noreturn]] void operator()(const std::string& expected, const std::string& got) const {
    throw std::runtime_error(source + ":" + std::to_string(line) + ": expected " + expected + ", got " + got);
  }
};

bool ParseFinite(const std::string& field, double* value) {
  if (field.empty() || std::isspace(static_cast<unsigned char>(field[0]))) return false;
  char* end = nullptr;
  *value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(*value);
}

void ParseSummaryLine(const std::string& key, const std::string& value, const LineError& fail, GoldenRun* run) {
  if (key == "fell") {
    if (value != "true" && value != "false") fail("fell: true or false", Quoted(value));
    run->fell = value == "true";
  } else if (key == "steps") {
    bool digits = !value.empty() && value.size() <= 18;
    for (char c : value) digits = digits && std::isdigit(static_cast<unsigned char>(c));
    if (!digits) fail("steps: a non-negative integer", Quoted(value));
    run->steps = std::strtoll(value.c_str(), nullptr, 10);
  } else if (key == "sim_time_s") {
    if (!ParseFinite(value, &run->sim_time_s) || run->sim_time_s < 0)
      fail("sim_time_s: a non-negative number", Quoted(value));
  } else {  // trajectory_hash
    bool hex = !value.empty() && value.size() <= 16;
    for (char c : value) hex = hex && std::isxdigit(static_cast<unsigned char>(c));
    if (!hex) fail("trajectory_hash: 1 to 16 hex digits", Quoted(value));
    run->trajectory_hash = std::strtoull(value.c_str(), nullptr, 16);
  }
}

std::string ColumnHeader() {
  std::string header;
  for (const char* c : kGoldenColumns) header += std::string(header.empty() ? "" : ",") + c;
  return header;
}

}  // namespace

GoldenRun ParseGoldenRun(const std::string& text, const std::string& source) {
  GoldenRun run;
  bool seen[std::size(kSummaryKeys)] = {};
  bool have_columns = false;
  const std::string columns = ColumnHeader();
  size_t line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const LineError fail{source, line_number};
    if (line.find('\0') != std::string::npos) fail("text", "a NUL byte");

    if (line_number == 1) {
      if (line != kTitle) fail(Quoted(kTitle) + " (a golden file written by naowalk walk --golden)", Quoted(line));
      continue;
    }
    if (!have_columns) {
      if (line.rfind("# ", 0) == 0) {
        const size_t colon = line.find(": ", 2);
        const std::string key = colon == std::string::npos ? line.substr(2) : line.substr(2, colon - 2);
        size_t k = 0;
        while (k < std::size(kSummaryKeys) && key != kSummaryKeys[k]) ++k;
        if (k == std::size(kSummaryKeys) || colon == std::string::npos)
          fail("a summary line \"# <fell|steps|sim_time_s|trajectory_hash>: <value>\"", Quoted(line));
        if (seen[k]) fail("one \"# " + key + ":\" line", "a second one");
        seen[k] = true;
        ParseSummaryLine(key, line.substr(colon + 2), fail, &run);
        continue;
      }
      for (size_t k = 0; k < std::size(kSummaryKeys); ++k)
        if (!seen[k]) fail("a \"# " + std::string(kSummaryKeys[k]) + ":\" line before the columns", Quoted(line));
      if (line != columns) fail("the column header " + Quoted(columns), Quoted(line));
      have_columns = true;
      continue;
    }

    GoldenRun::Row row{};
    size_t field_start = 0;
    for (size_t c = 0; c < row.size(); ++c) {
      const size_t comma = line.find(',', field_start);
      const bool last = c + 1 == row.size();
      if (!last && comma == std::string::npos)
        fail(std::to_string(row.size()) + " comma-separated numbers", std::to_string(c + 1));
      if (last && comma != std::string::npos) fail(std::to_string(row.size()) + " comma-separated numbers", "more");
      const std::string field = line.substr(field_start, last ? std::string::npos : comma - field_start);
      if (!ParseFinite(field, &row[c])) fail(std::string(kGoldenColumns[c]) + ": a finite number", Quoted(field));
      field_start = comma + 1;
    }
    if (!run.rows.empty() && !(row[0] > run.rows.back()[0]))
      fail("t greater than the previous row's " + FormatDouble(run.rows.back()[0]), FormatDouble(row[0]));
    run.rows.push_back(row);
  }
  if (line_number == 0) throw std::runtime_error(source + ": expected a golden run, got an empty file");
  if (!have_columns)
    throw std::runtime_error(source + ": expected the summary lines and the column header " + Quoted(columns) +
                             ", got the end of the file");
  return run;
}

std::string GoldenRunToText(const GoldenRun& run) {
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(run.trajectory_hash));
  std::string out = std::string(kTitle) + "\n# fell: " + (run.fell ? "true" : "false") +
                    "\n# steps: " + std::to_string(run.steps) + "\n# sim_time_s: " + FormatDouble(run.sim_time_s) +
                    "\n# trajectory_hash: " + hash + "\n" + ColumnHeader() + "\n";
  for (const GoldenRun::Row& row : run.rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      out += FormatDouble(row[c]);
      out += c + 1 < row.size() ? "," : "\n";
    }
  }
  return out;
}

std::optional<std::string> FirstGoldenDifference(const GoldenRun& golden, const GoldenRun& run, double tolerance) {
  auto bits = [](double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof(b));
    return b;
  };
  if (golden.fell != run.fell)
    return std::string("fell: golden ") + (golden.fell ? "true" : "false") + ", got " + (run.fell ? "true" : "false");
  if (golden.steps != run.steps)
    return "steps: golden " + std::to_string(golden.steps) + ", got " + std::to_string(run.steps);
  for (size_t i = 0; i < std::min(golden.rows.size(), run.rows.size()); ++i) {
    for (size_t c = 0; c < kGoldenColumns.size(); ++c) {
      const double g = golden.rows[i][c], r = run.rows[i][c];
      const bool same = tolerance == 0.0 ? bits(g) == bits(r) : std::abs(g - r) <= tolerance;
      if (!same)
        return "tick " + std::to_string(i) + " (t = " + FormatDouble(golden.rows[i][0]) + " s): " + kGoldenColumns[c] +
               ": golden " + FormatDouble(g) + ", got " + FormatDouble(r);
    }
  }
  if (golden.rows.size() != run.rows.size())
    return "expected " + std::to_string(golden.rows.size()) + " ticks, got " + std::to_string(run.rows.size());
  if (tolerance == 0.0 && golden.trajectory_hash != run.trajectory_hash) {
    char g[17], r[17];
    std::snprintf(g, sizeof(g), "%016llx", static_cast<unsigned long long>(golden.trajectory_hash));
    std::snprintf(r, sizeof(r), "%016llx", static_cast<unsigned long long>(run.trajectory_hash));
    return std::string("trajectory_hash: golden ") + g + ", got " + r;
  }
  return std::nullopt;
}

}  // namespace naowalk::loop
