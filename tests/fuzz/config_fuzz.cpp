// Fuzz target: configuration files (parse_config), and the documented round trip
// parse_config(to_toml(c)) == c.
#include "config.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitevo;
  const std::string text = fuzz::text_of(data, size);
  fuzz::accepted([&] {
    const Config c = parse_config(text, "fuzz");
    const std::string toml = to_toml(c);
    fuzz::require(to_toml(parse_config(toml, "again")) == toml, "to_toml reads back to the same configuration");
    model_fingerprint(c);
  });
  return 0;
}
