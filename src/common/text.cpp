#include "text.hpp"

#include <charconv>
#include <cstdio>
#include <system_error>

#include <nlohmann/json.hpp>

namespace gaitevo {

std::string format_shortest(double v) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", has 24 characters
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc()) return format_g17(v);  // cannot happen with 32 bytes
  return std::string(buf, r.ptr);
}

std::string format_g17(double v) { return format_g(v, 17); }

std::string format_g(double v, int significant) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string as_toml_float(std::string text) {
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

bool is_utf8(const std::string& text) {
  try {
    return !nlohmann::json(text).dump().empty();  // the JSON writer's own UTF-8 check
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

}  // namespace gaitevo
