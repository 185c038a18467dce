// The one way Stribeck parses TOML text (scenes, scan files, --set values). toml11 3.7 reads a 0b integer by
// doubling a signed 64-bit place value once per digit, which overflows (undefined behaviour) from the 63rd
// digit on, before any check of ours can see the value. Such literals are refused here, from the text, before
// toml11 reads it (docs/input-guarantees.md); everything else is toml11's.
#pragma once

#include <stdexcept>
#include <string>

#include <toml.hpp>

namespace stribeck {

// Thrown for a literal refused before parsing; what() names the source, line and literal.
struct TomlLiteralError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The first 0b integer literal of `text` (outside strings and comments) with more than `kMaxBinaryDigits`
// digits, as "line L: 0b…", or "" when there is none.
inline constexpr int kMaxBinaryDigits = 62;
std::string overlong_binary_literal(const std::string& text);

// Why such a literal is refused, for the messages that name it.
std::string overlong_binary_reason();

// toml::parse of `text`, after refusing overlong binary literals (TomlLiteralError); toml11's own syntax
// errors pass through unchanged.
toml::value parse_toml(const std::string& text, const std::string& source);

}  // namespace stribeck
