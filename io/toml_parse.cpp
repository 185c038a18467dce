#include "io/toml_parse.hpp"

#include <cctype>
#include <sstream>

namespace stribeck {

namespace {

bool starts_with_at(const std::string& s, std::size_t at, const char* word) {
  return s.compare(at, std::char_traits<char>::length(word), word) == 0;
}

// Index just past the string that opens at `at` (one of " ' """ '''), or s.size() if it never closes.
std::size_t past_string(const std::string& s, std::size_t at) {
  const char quote = s[at];
  const bool multi = starts_with_at(s, at, quote == '"' ? "\"\"\"" : "'''");
  const bool escapes = quote == '"';
  std::size_t i = at + (multi ? 3 : 1);
  while (i < s.size()) {
    if (escapes && s[i] == '\\') {
      i += 2;
      continue;
    }
    if (!multi && s[i] == '\n') return i;  // an unclosed one-line string: toml11 will say so
    if (s[i] == quote && (!multi || starts_with_at(s, i, quote == '"' ? "\"\"\"" : "'''")))
      return i + (multi ? 3 : 1);
    ++i;
  }
  return s.size();
}

bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':' || c == '+';
}

}  // namespace

std::string overlong_binary_literal(const std::string& text) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const std::size_t end = past_string(text, i);
      for (std::size_t k = i; k < end; ++k) line += text[k] == '\n';
      i = end;
    } else if (c == '0' && i + 1 < text.size() && text[i + 1] == 'b' && (i == 0 || !is_word_char(text[i - 1]))) {
      std::size_t end = i + 2;
      int digits = 0;
      while (end < text.size() && (text[end] == '0' || text[end] == '1' || text[end] == '_'))
        digits += text[end++] != '_';
      if (digits > kMaxBinaryDigits) return "line " + std::to_string(line) + ": " + text.substr(i, end - i);
      i = end;
    } else {
      ++i;
    }
  }
  return "";
}

std::string overlong_binary_reason() {
  return "a binary integer of more than " + std::to_string(kMaxBinaryDigits) +
         " digits is not read (the TOML parser overflows on it); write the value in decimal";
}

toml::value parse_toml(const std::string& text, const std::string& source) {
  if (const std::string found = overlong_binary_literal(text); !found.empty())
    throw TomlLiteralError(source + ": " + found + ": " + overlong_binary_reason());
  std::istringstream in(text);
  return toml::parse(in, source);
}

}  // namespace stribeck
