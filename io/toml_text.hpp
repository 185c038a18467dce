// TOML spellings of values, shared by the scene reader (resolved scenes, messages), the scan reader
// (overrides that must read back as the same value) and the command line.
#pragma once
#include <string>

namespace stribeck {

// Shortest decimal text that reads back to exactly x.
std::string shortest(double x);
// As shortest(), but always TOML float syntax ("2.0", not "2"), so integers and floats stay distinct.
std::string toml_float(double x);
// A TOML basic string carrying s verbatim (quotes, backslashes and control characters escaped).
std::string toml_quote(const std::string& s);

}  // namespace stribeck
