// RUN_DIR/stats.csv, read for the fitness curve; every problem named with file and line.
#include <cmath>
#include <set>

#include "csv.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "report.hpp"
#include "text.hpp"

namespace gaitevo {

nlohmann::json read_stats_csv(const std::string& path) { return stats_csv_json(read_file(path), path); }

nlohmann::json stats_csv_json(const std::string& text, const std::string& path) {
  // The report embeds every cell in JSON (found by the stats_csv fuzzer).
  if (!is_utf8(text)) throw DataError(path + ": not UTF-8 text (a binary or damaged file?)");
  const CsvTable table = parse_csv(text);
  if (!table.header) throw DataError(path + ": the file is empty (no header, no generations)");
  const CsvRow& header = *table.header;
  const std::vector<std::string>& columns = header.fields;
  std::set<std::string> seen;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].empty())
      throw DataError(path + " line " + std::to_string(header.line) + ": column " +
                      std::to_string(c + 1) + " of the header has no name");
    if (!seen.insert(columns[c]).second)
      throw DataError(path + " line " + std::to_string(header.line) + ": column '" + columns[c] +
                      "' appears twice in the header");
  }
  const std::vector<std::string> required = {"generation", "best_fitness", "mean_fitness"};
  std::vector<std::size_t> required_at;
  for (const auto& name : required) {
    const int c = table.column(name);
    if (c < 0)
      throw DataError(path + ": the header has no '" + name +
                      "' column (it needs generation, best_fitness, " +
                      "mean_fitness; found: " + header.text + ")");
    required_at.push_back(static_cast<std::size_t>(c));
  }
  if (table.rows.empty()) throw DataError(path + ": no generations, only the header");

  nlohmann::json rows = nlohmann::json::array();
  double previous_generation = -1;
  for (const CsvRow& line : table.rows) {
    const std::string where = path + " line " + std::to_string(line.line);
    const std::vector<std::string>& fields = line.fields;
    if (fields.size() != columns.size())
      throw DataError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                      std::to_string(columns.size()));
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::optional<double> v = parse_number(fields[c]);
      const bool needed = c == required_at[0] || c == required_at[1] || c == required_at[2];
      if (needed && !(v && std::isfinite(*v)))
        throw DataError(where + ", column " + columns[c] + ": '" + fields[c] +
                        "' is not a finite number");
      if (v)
        row.push_back(std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr));
      else
        row.push_back(fields[c]);
    }
    const double g = row[required_at[0]].get<double>();
    if (g != std::floor(g) || g < 0 || g > 1e15)
      throw DataError(where + ", column generation: '" + fields[required_at[0]] +
                      "' is not a whole number in [0, 1e15]");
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
