// Fuzz target: `--set section.key=value` overrides (apply_override), one per NUL-separated
// piece of the input, then validate() as the commands do; accepted ones must round-trip.
#include "config.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitevo;
  const std::string text = fuzz::text_of(data, size);
  fuzz::accepted([&] {
    Config c;
    std::size_t at = 0;
    while (at <= text.size()) {
      const std::size_t end = std::min(text.find('\0', at), text.size());
      apply_override(c, text.substr(at, end - at));
      at = end + 1;
    }
    validate(c);
    const std::string toml = to_toml(c);
    fuzz::require(to_toml(parse_config(toml, "again")) == toml, "an overridden configuration round-trips");
  });
  return 0;
}
