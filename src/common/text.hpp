#pragma once
// Numbers as text: one function per convention of gaitevo's files and messages; and the
// check that text read from a file may go into JSON.
#include <string>

namespace gaitevo {

// The shortest decimal that reads back to the same double, bit for bit (std::to_chars):
// 0.9 -> "0.9", 1e-5 -> "1e-05", 3.0 -> "3". Configuration files (to_toml, run.toml,
// `gaitevo config`) and messages.
std::string format_shortest(double v);

// printf's "%.17g": also reads back bit for bit, but not the shortest (0.9 ->
// "0.90000000000000002"). stats.csv, and the model text the model fingerprint hashes,
// which must not change for existing genomes.
std::string format_g17(double v);

// printf's "%.<significant>g": rounded, for titles and traces (trace CSV: 9 digits).
std::string format_g(double v, int significant);

// `text` of a number as a TOML float: ".0" appended when it has neither '.', an exponent,
// "inf" nor "nan" ("3" -> "3.0", "1e-05" and "0.9" unchanged).
std::string as_toml_float(std::string text);

// Whether `text` is valid UTF-8, as every string that goes into JSON (genome files, the
// report) must be; loaders refuse other text with a DataError instead of failing later.
bool is_utf8(const std::string& text);

}  // namespace gaitevo
