// RUN_DIR/stats.csv, read for the fitness curve; every problem named with file and line.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "errors.hpp"
#include "fsutil.hpp"
#include "report.hpp"

namespace gaitevo {
namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A whole cell as a number (nan and inf included); false when it is not one.
bool parse_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && errno != ERANGE;
}

}  // namespace

nlohmann::json read_stats_csv(const std::string& path) {
  const std::string text = read_file(path);
  std::vector<std::pair<int, std::string>> lines;  // (line number, text) of non-blank lines
  {
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (!trim(line).empty()) lines.emplace_back(n, line);
    }
  }
  if (lines.empty()) throw DataError(path + ": the file is empty (no header, no generations)");

  const std::vector<std::string> columns = split_fields(lines[0].second);
  std::set<std::string> seen;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].empty())
      throw DataError(path + " line " + std::to_string(lines[0].first) + ": column " +
                      std::to_string(c + 1) + " of the header has no name");
    if (!seen.insert(columns[c]).second)
      throw DataError(path + " line " + std::to_string(lines[0].first) + ": column '" + columns[c] +
                      "' appears twice in the header");
  }
  const std::vector<std::string> required = {"generation", "best_fitness", "mean_fitness"};
  std::vector<std::size_t> required_at;
  for (const auto& name : required) {
    std::size_t c = 0;
    while (c < columns.size() && columns[c] != name) ++c;
    if (c == columns.size())
      throw DataError(path + ": the header has no '" + name +
                      "' column (it needs generation, best_fitness, " +
                      "mean_fitness; found: " + lines[0].second + ")");
    required_at.push_back(c);
  }
  if (lines.size() == 1) throw DataError(path + ": no generations, only the header");

  nlohmann::json rows = nlohmann::json::array();
  double previous_generation = -1;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto& [line_no, line] = lines[i];
    const std::string where = path + " line " + std::to_string(line_no);
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != columns.size())
      throw DataError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                      std::to_string(columns.size()));
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double v = 0;
      const bool is_number = parse_number(fields[c], v);
      const bool needed = c == required_at[0] || c == required_at[1] || c == required_at[2];
      if (needed && (!is_number || !std::isfinite(v)))
        throw DataError(where + ", column " + columns[c] + ": '" + fields[c] +
                        "' is not a finite number");
      if (is_number)
        row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
      else
        row.push_back(fields[c]);
    }
    const double g = row[required_at[0]].get<double>();
    if (g != std::floor(g) || g < 0)
      throw DataError(where + ", column generation: '" + fields[required_at[0]] +
                      "' is not a whole number >= 0");
    if (g <= previous_generation)
      throw DataError(where + ": generation " + fields[required_at[0]] +
                      " does not follow generation " +
                      std::to_string(static_cast<long long>(previous_generation)));
    previous_generation = g;
    row[required_at[0]] = static_cast<long long>(g);
    rows.push_back(std::move(row));
  }
  return {{"columns", columns}, {"rows", std::move(rows)}};
}

}  // namespace gaitevo
