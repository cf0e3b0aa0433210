// Fuzz target: stats.csv as `gaitevo report` reads it (stats_csv_json), the CSV reader it
// shares with `summary`, and timing.csv as a resume truncates it (timing_csv_truncate).
#include "csv.hpp"
#include "harness.hpp"
#include "report.hpp"
#include "run_folder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitevo;
  const std::string text = fuzz::text_of(data, size);
  fuzz::accepted([&] {
    const nlohmann::json j = stats_csv_json(text, "fuzz");
    fuzz::require(!j["rows"].empty(), "an accepted stats.csv has rows");
    j.dump();
  });
  const CsvTable t = parse_csv(text);
  for (const CsvRow& r : t.rows) fuzz::require(!r.fields.empty(), "a row has fields");
  const std::string timing = timing_csv_truncate(text, 3);
  fuzz::require(timing.rfind(timing_csv_header(), 0) == 0, "a truncated timing.csv keeps its header");
  return 0;
}
