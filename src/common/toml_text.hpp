#pragma once
// TOML text as gaitevo reads it (configuration and course files): one message for a syntax
// error, wherever the text comes from.
#include <string>

#include <toml++/toml.h>

namespace gaitevo {

// Parses `text`; throws ConfigError "ORIGIN: TOML syntax error at line N: WHAT" (config.cpp).
toml::table parse_toml(const std::string& text, const std::string& origin);

}  // namespace gaitevo
