// docs/scenes.md cannot go stale: every key that a schema of io/scene_reader.cpp declares appears in the
// reference as `key` under its section's heading, and the reference names no key the schemas do not have.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "io/scan_file.hpp"
#include "physics/interaction_registry.hpp"

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The run's sections, from the schema functions of io/scene_reader.cpp: `s.name = "section";` then field
// makers `kind("key", ...`; the interactions' sections, from their registrations.
std::map<std::string, std::set<std::string>> schema_keys(const std::string& source) {
  std::map<std::string, std::set<std::string>> keys;
  const std::regex section(R"re(s\.name = "([a-z_]+)";)re");
  const std::regex field(R"re(\b(real|reals|integer|flag|choice|text|path)\("([a-z_0-9]+)")re");
  const std::regex custom(R"re(^\s*[a-z_]+\.key = "([a-z_0-9]+)";)re");  // a field with a parser of its own
  std::string current;
  std::istringstream lines(source);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, section)) current = m[1];
    else if (!current.empty() && std::regex_search(line, m, field)) keys[current].insert(m[2]);
    else if (!current.empty() && std::regex_search(line, m, custom)) keys[current].insert(m[1]);
  }
  // Every interaction section (one that is off unless named) also takes `enabled`.
  for (const auto& entry : stribeck::interaction_entries()) {
    auto& section_keys = keys[entry.section.name];
    for (const auto& k : entry.section.keys) section_keys.insert(k.key);
    section_keys.insert("enabled");
  }
  return keys;
}

// section → the `key` names in the first column of the tables under its "## [section]" heading(s).
std::map<std::string, std::set<std::string>> documented_keys(const std::string& doc) {
  std::map<std::string, std::set<std::string>> keys;
  const std::regex heading(R"re(^#+ .*\[([a-z_]+)\])re");
  const std::regex row(R"re(^\| `([a-z_0-9]+)` \|)re");
  std::string current;
  std::istringstream lines(doc);
  const std::regex any_heading(R"re(^#+ )re");  // a heading without [section] ends the section's tables
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) current = m[1];
    else if (std::regex_search(line, any_heading)) current.clear();
    else if (!current.empty() && std::regex_search(line, m, row)) keys[current].insert(m[1]);
  }
  return keys;
}

// The text of docs/scenes.md under "## Scan files", up to the next heading of that level.
std::string scan_section(const std::string& doc) {
  const auto start = doc.find("\n## Scan files\n");
  if (start == std::string::npos) return "";
  const auto end = doc.find("\n## ", start + 1);
  return doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
}
}  // namespace

TEST_CASE("docs/scenes.md lists exactly the keys the scene schemas declare", "[docs]") {
  const std::string root = STRIBECK_SOURCE_DIR;
  const auto schema = schema_keys(read_text(root + "/io/scene_reader.cpp"));
  const auto docs = documented_keys(read_text(root + "/docs/scenes.md"));
  REQUIRE(schema.size() >= 8);
  for (const auto& [section, keys] : schema) {
    for (const std::string& key : keys) {
      INFO("[" << section << "] " << key);
      CHECK(docs.count(section) == 1);
      if (docs.count(section)) CHECK(docs.at(section).count(key) == 1);
    }
  }
  for (const auto& [section, keys] : docs) {
    REQUIRE(schema.count(section) == 1);
    for (const std::string& key : keys) {
      INFO("documented [" << section << "] " << key);
      CHECK(schema.at(section).count(key) == 1);
    }
  }
}

// The scan file's keys and the scan command's options, likewise: each top-level key or table of a scan file is a
// row `key`, `[table]` or `[[table]]` of the table under "## Scan files".
TEST_CASE("docs/scenes.md lists exactly the keys a scan file takes, and the scan's options", "[docs]") {
  const std::string section = scan_section(read_text(std::string(STRIBECK_SOURCE_DIR) + "/docs/scenes.md"));
  REQUIRE(!section.empty());
  std::set<std::string> documented;
  const std::regex row(R"re(^\| `\[{0,2}([a-z_]+)\]{0,2}` \|)re");
  std::istringstream lines(section);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) documented.insert(m[1]);
  }
  const std::set<std::string> keys(stribeck::scan_file_keys().begin(), stribeck::scan_file_keys().end());
  CHECK(documented == keys);
  for (const char* option : {"--jobs", "--dry-run", "--set", "--output", "--base"}) {
    INFO(option);
    CHECK(section.find(option) != std::string::npos);
  }
}

TEST_CASE("docs/slurm.md lists exactly the keys of a [slurm] section", "[docs]") {
  const std::string doc = read_text(std::string(STRIBECK_SOURCE_DIR) + "/docs/slurm.md");
  const auto start = doc.find("\n## The [slurm] section\n");
  REQUIRE(start != std::string::npos);
  const std::string section = doc.substr(start, doc.find("\n## ", start + 1) - start);
  std::set<std::string> documented;
  const std::regex row(R"re(^\| `([a-z_]+)` \|)re");
  std::istringstream lines(section);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) documented.insert(m[1]);
  }
  CHECK(documented == std::set<std::string>(stribeck::slurm_keys().begin(), stribeck::slurm_keys().end()));
}
