// Fuzz target: the robustness cache beside a genome (FILE.robustness.json), as
// `robustness` and the report use it. The harness writes the expected "key" into an input
// object, or the cache would never match and its content never be read.
#include "battery.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitevo;
  const std::string text = fuzz::text_of(data, size);
  static const nlohmann::ordered_json key = battery_key(Config{}, {0.5, 0.25}, "ode");
  std::string keyed = text;
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_object()) {
    j["key"] = key;
    keyed = j.dump();
  }
  for (const std::string* t : {&text, static_cast<const std::string*>(&keyed)}) {
    fuzz::accepted([&] {
      if (const auto b = battery_cache_from_text(*t, key)) {
        battery_table(*b);                        // robustness prints it
        fuzz::require(!nlohmann::json::parse(b->dump()).is_null(), "the cache re-parses");  // the report embeds it
      }
    });
  }
  return 0;
}
