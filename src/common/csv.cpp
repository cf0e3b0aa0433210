#include "csv.hpp"

#include <charconv>
#include <system_error>

#include <boost/algorithm/string/classification.hpp>
#include <boost/algorithm/string/split.hpp>
#include <boost/algorithm/string/trim.hpp>

#include "fsutil.hpp"

namespace gaitevo {

int CsvTable::column(std::string_view name) const {
  if (!header) return -1;
  for (std::size_t i = 0; i < header->fields.size(); ++i)
    if (header->fields[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable parse_csv(std::string_view text) {
  const auto blank = boost::is_any_of(" \t\r");
  std::vector<std::string> lines;
  boost::split(lines, text, boost::is_any_of("\n"));
  CsvTable table;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string line = boost::trim_right_copy_if(lines[i], boost::is_any_of("\r"));
    if (boost::trim_copy_if(line, blank).empty()) continue;
    CsvRow row;
    row.line = static_cast<int>(i) + 1;
    boost::split(row.fields, line, boost::is_any_of(","));
    for (std::string& f : row.fields) boost::trim_if(f, blank);
    row.text = std::move(line);
    if (table.header)
      table.rows.push_back(std::move(row));
    else
      table.header = std::move(row);
  }
  return table;
}

CsvTable read_csv(const std::string& path) { return parse_csv(read_file(path)); }

std::optional<double> parse_number(std::string_view field) {
  double v = 0;
  const char* end = field.data() + field.size();
  const std::from_chars_result r = std::from_chars(field.data(), end, v);
  if (field.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

}  // namespace gaitevo
