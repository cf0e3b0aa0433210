#pragma once
// CSV as gaitevo writes it (stats.csv, timing.csv): one header line, then rows of fields
// separated by commas, no quoting. Read by `gaitevo report`, `gaitevo summary` and a resumed
// `gaitevo evolve`.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gaitevo {

struct CsvRow {
  int line = 0;                     // 1-based line number in the text
  std::string text;                 // the line as written (without the line break)
  std::vector<std::string> fields;  // trimmed of spaces, tabs and '\r'
};

struct CsvTable {
  std::optional<CsvRow> header;  // the first non-blank line; none when the text is blank
  std::vector<CsvRow> rows;      // every later non-blank line

  // Index of the header's column `name`, or -1.
  int column(std::string_view name) const;
};

// Splits `text` into lines ('\n', '\r\n') and fields (','); blank lines are skipped; a
// trailing comma gives an empty last field. Never throws: callers check what they need.
CsvTable parse_csv(std::string_view text);
// parse_csv of a file's content; throws DataError when it cannot be read.
CsvTable read_csv(const std::string& path);

// A whole field as a number (std::from_chars: "1.5", "-2e-3", "inf", "nan"); nullopt when
// it is empty, has anything else in it, or overflows.
std::optional<double> parse_number(std::string_view field);

}  // namespace gaitevo
