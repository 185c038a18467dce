#include "io/scan_file.hpp"
#include "io/toml_text.hpp"

#include <toml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "io/scene_reader.hpp"
#include "io/slurm_section.hpp"
#include "io/toml_numbers.hpp"
#include "io/toml_parse.hpp"
#include "io/user_path.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;
using Value = toml::value;

// Beyond this a point directory name nears the 255-byte file-name limit of common file systems.
constexpr std::size_t kMaxNameLength = 200;
constexpr int kMaxJobs = 1024;
// The product of the lists is built in memory before anything runs; past this it is a mistake, not a scan.
constexpr std::size_t kMaxPoints = 100000;

// ------------------------------------------------------------------------------------------------
// Value text. Overrides must read back as the same TOML value; labels must be short and file-name safe.



bool is_plain_value(const Value& v) {
  switch (v.type()) {
    case toml::value_t::boolean:
    case toml::value_t::integer:
    case toml::value_t::floating:
    case toml::value_t::string: return true;
    case toml::value_t::array:
      return std::all_of(v.as_array().begin(), v.as_array().end(), [](const Value& x) { return is_plain_value(x); });
    default: return false;
  }
}

std::string toml_text(const Value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return v.as_boolean() ? "true" : "false";
    case toml::value_t::integer: return std::to_string(v.as_integer());
    case toml::value_t::floating: {
      // A float must stay a float ("2.0", not "2"): integer-only keys reject floats and the other way round.
      std::string s = shortest(v.as_floating());
      if (s.find_first_of(".en") == std::string::npos) s += ".0";
      return s;
    }
    case toml::value_t::string: return toml_quote(v.as_string().str);
    case toml::value_t::array: {
      std::string out = "[";
      for (const Value& x : v.as_array()) out += (out.size() > 1 ? ", " : "") + toml_text(x);
      return out + "]";
    }
    case toml::value_t::table: {  // rejected, but shown as written
      std::map<std::string, const Value*> sorted;
      for (const auto& [k, x] : v.as_table()) sorted[k] = &x;
      std::string out = "{";
      for (const auto& [k, x] : sorted) out += (out.size() > 1 ? ", " : " ") + k + " = " + toml_text(*x);
      return out + (sorted.empty() ? "}" : " }");
    }
    default: {  // dates and times are rejected; shown as TOML wrote them
      std::string s = toml::format(v);
      while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
      return s;
    }
  }
}

std::string label_text(const Value& v) {
  switch (v.type()) {
    case toml::value_t::floating: return shortest(v.as_floating());
    case toml::value_t::string: return v.as_string().str;
    case toml::value_t::array: {
      std::string out;
      for (const Value& x : v.as_array()) out += (out.empty() ? "" : ",") + label_text(x);
      return out;
    }
    default: return toml_text(v);
  }
}

std::string file_name_safe(const std::string& s) {
  std::string out;
  for (unsigned char ch : s) {
    const bool safe = std::isalnum(ch) || std::string("._+,-").find(static_cast<char>(ch)) != std::string::npos;
    out += safe ? static_cast<char>(ch) : '_';
  }
  return out;
}

bool is_bare_key(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char ch) { return std::isalnum(ch) || ch == '_' || ch == '-'; });
}

bool is_section_key(const std::string& key) {
  const auto dot = key.find('.');
  return dot != std::string::npos && is_bare_key(key.substr(0, dot)) && is_bare_key(key.substr(dot + 1));
}

// ------------------------------------------------------------------------------------------------
// The three key tables.

struct Entry {
  std::string key;  // section.key
  const Value* value;
  std::tuple<unsigned, unsigned> at;  // line and column in the file
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& message) const { throw ScanError(source_ + ": " + message); }

  // Quoted ("flow.strain" = 2) and dotted (flow.strain = 2) keys both name flow.strain. toml11 keeps no order,
  // so entries are sorted by their place in the file: the grid's first key varies slowest, as written.
  std::vector<Entry> entries(const Value& root, const std::string& table) const {
    std::vector<Entry> out;
    const auto& top = root.as_table();
    const auto it = top.find(table);
    if (it == top.end()) return out;
    if (!it->second.is_table())
      fail(table + " = " + toml_text(it->second) + ": must be a section [" + table + "] of \"section.key\" = " +
           (table == "set" ? "value" : "[values]") + " lines");
    return entries_in(it->second, "[" + table + "]", {});
  }

  // The scene keys of one table, `where` naming it in messages ("[set]", "[[case]] ref"); keys in `skip` (a
  // case's name) are not scene keys.
  std::vector<Entry> entries_in(const Value& t, const std::string& where, const std::set<std::string>& skip) const {
    std::vector<Entry> out;
    flatten(t, "", where, skip, out);
    std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.at < b.at; });
    std::set<std::string> seen;
    for (const Entry& e : out)
      if (!seen.insert(e.key).second) fail(where + " " + e.key + " is given twice");
    return out;
  }

  void check_value(const std::string& where, const std::string& key, const Value& v, const Value& shown) const {
    if (!is_plain_value(v))
      fail(where + " " + key + " = " + toml_text(shown) + ": values must be numbers, strings, booleans or " +
           "lists of them");
    check_fits(where, key, v, shown);
  }

  // A number toml11 could not hold (io/toml_numbers.hpp) would reach the points clamped, as a valid value.
  void check_fits(const std::string& where, const std::string& key, const Value& v, const Value& shown) const {
    if (v.is_array()) {
      for (const Value& x : v.as_array()) check_fits(where, key, x, shown);
      return;
    }
    if (const std::string why = number_misfit(v); !why.empty())
      fail(where + " " + key + " = " + toml_text(shown) + ": " + number_text(v) + " " + why);
  }

 private:
  void flatten(const Value& t, const std::string& prefix, const std::string& where, const std::set<std::string>& skip,
               std::vector<Entry>& out) const {
    for (const auto& [k, v] : t.as_table()) {
      const std::string key = prefix.empty() ? k : prefix + "." + k;
      if (prefix.empty() && skip.count(k)) continue;
      if (v.is_table()) {
        flatten(v, key, where, skip, out);
        continue;
      }
      if (!is_section_key(key))
        fail(where + " key \"" + key + "\": must be a scene key section.key, e.g. \"flow.shear_rate\"");
      const auto loc = v.location();
      out.push_back({key, &v, {loc.line(), loc.column()}});
    }
  }

  std::string source_;
};

ScanValue scan_value(const Value& v) {
  ScanValue s;
  s.toml = toml_text(v);
  s.label = label_text(v);
  if (v.is_integer()) s.number = static_cast<double>(v.as_integer());
  if (v.is_floating()) s.number = v.as_floating();
  return s;
}

ScanColumnKind column_kind(const std::vector<const Value*>& values) {
  const bool integers = std::all_of(values.begin(), values.end(), [](const Value* v) { return v->is_integer(); });
  const bool numbers = std::all_of(values.begin(), values.end(),
                                   [](const Value* v) { return v->is_integer() || v->is_floating(); });
  return integers ? ScanColumnKind::integer : numbers ? ScanColumnKind::real : ScanColumnKind::text;
}

// Key labels drop the section unless two varied keys would then look alike (repulsion.force, nondlvo.force).
std::vector<std::string> key_labels(const std::vector<std::string>& keys) {
  std::map<std::string, int> uses;
  auto short_of = [](const std::string& k) { return k.substr(k.find('.') + 1); };
  for (const auto& k : keys) ++uses[short_of(k)];
  std::vector<std::string> labels;
  for (const auto& k : keys) labels.push_back(uses[short_of(k)] > 1 ? k : short_of(k));
  return labels;
}

}  // namespace

// The scene keys whose values are paths (the path() fields of io/scene_reader.cpp but output.directory, which
// the scan sets itself; a test checks the two lists against each other).
const std::vector<std::string>& scan_path_keys() {
  static const std::vector<std::string> keys{"particles.configuration", "particles.checkpoint"};
  return keys;
}

const std::vector<std::string>& scan_file_keys() {
  static const std::vector<std::string> keys{"base", "output", "jobs", "set", "grid", "zip", "case", "slurm"};
  return keys;
}

namespace {

bool is_path_key(const std::string& key) {
  const auto& keys = scan_path_keys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// A relative path made absolute against `dir` ("" for the working directory), so that the point's run, which
// takes its overrides as typed where it runs, reads the file the scan means.
std::string absolute_path(const std::string& path, const fs::path& dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  std::error_code ec;
  const fs::path joined = dir / path;
  const fs::path absolute = fs::absolute(joined, ec);
  return (ec ? joined : absolute).lexically_normal().string();
}

// The override text of a value from the scan file: a path key's relative path resolved against the scan file.
std::string override_text(const std::string& key, const Value& v, const fs::path& scan_dir) {
  if (is_path_key(key) && v.is_string()) return toml_quote(absolute_path(v.as_string().str, scan_dir));
  return toml_text(v);
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A --set value as the scene reader takes it (TOML, or else the text as a string), for a path key: the path
// typed on the command line is relative to the working directory, as with `stribeck run --set`.
std::string command_line_path(const std::string& text) {
  std::string path = text;
  try {
    const Value doc = parse_toml("v = " + text, "--set");
    if (doc.as_table().count("v") && doc.as_table().at("v").is_string()) path = doc.as_table().at("v").as_string().str;
  } catch (const std::exception&) {
    // not a TOML value: the text is the path
  }
  return toml_quote(absolute_path(path, ""));
}

// Case names become part of directory names: plain characters only, so that no name needs quoting in a shell
// or escapes the scan's output directory.
bool is_safe_case_name(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.' || ch == '+';
  });
}

struct Case {
  std::string name;
  std::vector<Entry> entries;
};

}  // namespace

ScanFile parse_scan(const std::string& toml_text_in, const std::string& source, const ScanCommandLine& command_line) {
  Reader r(source);
  Value root;
  try {
    root = parse_toml(toml_text_in, source);
  } catch (const TomlLiteralError& e) {  // names the source and line already
    throw ScanError(e.what());
  } catch (const std::exception& e) {  // toml::syntax_error, with line and column
    throw ScanError(source + ": TOML syntax error: " + e.what());
  }

  const std::set<std::string> allowed(scan_file_keys().begin(), scan_file_keys().end());
  std::map<std::string, const Value*> top;  // sorted, so the first problem reported does not depend on hashing
  for (const auto& [k, v] : root.as_table()) top[k] = &v;
  for (const auto& [k, v] : top)
    if (!allowed.count(k))
      r.fail("unknown " + std::string(v->is_table() ? "section [" + k + "]" : "top-level key " + k) +
             "; allowed: base, output, jobs, [set], [grid], [zip], [[case]], [slurm]");

  ScanFile scan;
  scan.source = source;
  const fs::path scan_dir = fs::path(source).parent_path();
  std::error_code ec;
  if (!command_line.base.empty()) {
    // --base: a scene named on the command line, relative to the working directory; the file's base is unused.
    if (const std::string problem = path_problem(command_line.base); !problem.empty())
      r.fail("--base " + command_line.base + ": " + problem);
    scan.base = fs::path(command_line.base).lexically_normal().string();
    if (!fs::is_regular_file(scan.base, ec)) r.fail("--base " + command_line.base + ": no such scene file");
  } else {
    if (!top.count("base")) r.fail("base is missing: give the scene file to scan, relative to the scan file");
    const Value& base = *top.at("base");
    if (!base.is_string() || base.as_string().str.empty())
      r.fail("base = " + toml_text(base) + ": must be the scene file (a non-empty string), relative to the scan file");
    if (const std::string problem = path_problem(base.as_string().str); !problem.empty())
      r.fail("base = " + toml_text(base) + ": " + problem);
    fs::path base_path(base.as_string().str);
    if (base_path.is_relative()) base_path = scan_dir / base_path;
    scan.base = base_path.lexically_normal().string();
    if (!fs::is_regular_file(scan.base, ec))
      r.fail("base = " + toml_text(base) + ": no such scene file (looked for '" + scan.base + "')");
  }

  if (!command_line.output.empty()) {
    if (const std::string problem = path_problem(command_line.output); !problem.empty())
      r.fail("--output " + command_line.output + ": " + problem);
    scan.output = command_line.output;
  } else {
    if (!top.count("output")) r.fail("output is missing: give the directory that receives one directory per point");
    const Value& output = *top.at("output");
    if (!output.is_string() || output.as_string().str.empty())
      r.fail("output = " + toml_text(output) + ": must be a directory (a non-empty string)");
    if (const std::string problem = path_problem(output.as_string().str); !problem.empty())
      r.fail("output = " + toml_text(output) + ": " + problem);
    scan.output = output.as_string().str;
  }

  if (top.count("jobs")) {
    const Value& jobs = *top.at("jobs");
    if (const std::string why = number_misfit(jobs); !why.empty()) r.fail("jobs = " + number_text(jobs) + ": " + why);
    if (!jobs.is_integer() || jobs.as_integer() < 1 || jobs.as_integer() > kMaxJobs)
      r.fail("jobs = " + toml_text(jobs) + ": must be an integer from 1 to " + std::to_string(kMaxJobs));
    scan.jobs = static_cast<int>(jobs.as_integer());
  }

  // [slurm] changes where the points run, never what they compute: it is no part of their scenes.
  if (top.count("slurm")) scan.slurm = read_slurm_section(*top.at("slurm"), source);
  apply_slurm_flags(scan.slurm, command_line.slurm, source);

  const std::vector<Entry> set = r.entries(root, "set"), grid = r.entries(root, "grid"), zip = r.entries(root, "zip");
  std::map<std::string, std::string> table_of;
  const std::pair<const char*, const std::vector<Entry>*> tables[] = {{"set", &set}, {"grid", &grid}, {"zip", &zip}};
  for (const auto& [table, entries] : tables)
    for (const Entry& e : *entries) {
      if (e.key == "output.directory")
        r.fail("[" + std::string(table) + "] output.directory: the scan sets it, to " + scan.output +
               "/<point name>; change output instead");
      if (auto [it, fresh] = table_of.emplace(e.key, table); !fresh)
        r.fail(e.key + " is given in both [" + it->second + "] and [" + table + "]; give each key once");
    }

  // [[case]]: named sets of keys, one more axis. A case's key may override [set], but a key a case sets and a
  // grid or zip varies would have two values at one point.
  std::vector<Case> cases;
  std::map<std::string, std::vector<std::string>> cases_of_key;  // key -> the cases that set it
  if (top.count("case")) {
    const Value& list = *top.at("case");
    const bool tables_only = list.is_array() && !list.as_array().empty() &&
                             std::all_of(list.as_array().begin(), list.as_array().end(),
                                         [](const Value& x) { return x.is_table(); });
    if (!tables_only)
      r.fail("case = " + toml_text(list) + ": must be [[case]] tables, each with name = \"...\" and " +
             "\"section.key\" = value lines");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.as_array().size(); ++i) {
      const Value& t = list.as_array()[i];
      const std::string which = "[[case]] number " + std::to_string(i + 1);
      const auto name_it = t.as_table().find("name");
      if (name_it == t.as_table().end())
        r.fail(which + ": name is missing; give each case name = \"...\", the start of its points' directory names");
      const Value& name = name_it->second;
      if (!name.is_string() || !is_safe_case_name(name.as_string().str))
        r.fail(which + ": name = " + toml_text(name) + ": must be a non-empty string of letters, digits and " +
               "_ - . + (it names directories)");
      Case c;
      c.name = name.as_string().str;
      if (!names.insert(c.name).second) r.fail("[[case]] " + c.name + ": the name is given to two cases; make them unique");
      const std::string where = "[[case]] " + c.name;
      c.entries = r.entries_in(t, where, {"name"});
      for (const Entry& e : c.entries) {
        if (e.key == "output.directory")
          r.fail(where + " output.directory: the scan sets it, to " + scan.output + "/<point name>; change output " +
                 "instead");
        if (auto it = table_of.find(e.key); it != table_of.end() && it->second != "set")
          r.fail(where + " sets " + e.key + ", which [" + it->second + "] varies; give a varied key in one place " +
                 "(in every case, or in [" + it->second + "])");
        r.check_value(where, e.key, *e.value, *e.value);
        cases_of_key[e.key].push_back(c.name);
      }
      cases.push_back(std::move(c));
    }
  }

  // [set], then --set: the fixed part of every point, one override per key.
  std::vector<std::pair<std::string, std::string>> fixed;  // key, override
  for (const Entry& e : set) {
    r.check_value("[set]", e.key, *e.value, *e.value);
    fixed.emplace_back(e.key, e.key + "=" + override_text(e.key, *e.value, scan_dir));
  }
  for (const std::string& o : command_line.set) {
    const auto eq = o.find('=');
    const std::string key = trimmed(o.substr(0, eq));
    if (eq == std::string::npos || !is_section_key(key))
      r.fail("--set '" + o + "': expected section.key=value, e.g. flow.shear_rate=0.5");
    if (key == "output.directory")
      r.fail("--set " + o + ": the scan sets output.directory, to <output>/<point name>; use --output instead");
    if (auto it = table_of.find(key); it != table_of.end() && it->second != "set")
      r.fail("--set " + o + ": [" + it->second + "] varies " + key + "; a key set on the command line must not " +
             "also be varied (edit the scan file instead)");
    if (auto it = cases_of_key.find(key); it != cases_of_key.end())
      r.fail("--set " + o + ": [[case]] " + it->second.front() + " sets " + key + "; a key set on the command line " +
             "must not also be varied (edit the scan file instead)");
    const std::string text = trimmed(o.substr(eq + 1));
    const std::string override = key + "=" + (is_path_key(key) ? command_line_path(text) : text);
    scan.command_line_set.push_back(override);
    auto it = std::find_if(fixed.begin(), fixed.end(), [&](const auto& f) { return f.first == key; });
    if (it == fixed.end()) fixed.emplace_back(key, override);
    else it->second = override;
  }

  auto list_of = [&](const std::string& table, const Entry& e) {
    if (!e.value->is_array() || e.value->as_array().empty())
      r.fail("[" + table + "] " + e.key + " = " + toml_text(*e.value) +
             ": must be a non-empty list of values, e.g. [0.1, 1.0]");
    std::vector<const Value*> values;
    for (const Value& v : e.value->as_array()) {
      r.check_value("[" + table + "]", e.key, v, *e.value);
      values.push_back(&v);
    }
    return values;
  };

  // Axes of the product: one per grid key, and the zip lists together as one more.
  std::vector<std::vector<std::vector<const Value*>>> axes;  // axis -> position -> value per key of the axis
  for (const Entry& e : grid) {
    scan.varied_keys.push_back(e.key);
    const auto values = list_of("grid", e);
    scan.kinds.push_back(column_kind(values));
    std::vector<std::vector<const Value*>> axis;
    for (const Value* v : values) axis.push_back({v});
    axes.push_back(axis);
  }
  if (!zip.empty()) {
    std::vector<std::vector<const Value*>> lists;
    for (const Entry& e : zip) {
      scan.varied_keys.push_back(e.key);
      lists.push_back(list_of("zip", e));
      scan.kinds.push_back(column_kind(lists.back()));
      if (lists.back().size() != lists.front().size())
        r.fail("[zip] lists must have equal lengths: " + zip.front().key + " has " +
               std::to_string(lists.front().size()) + " values, " + e.key + " has " +
               std::to_string(lists.back().size()));
    }
    std::vector<std::vector<const Value*>> axis(lists.front().size());
    for (std::size_t i = 0; i < axis.size(); ++i)
      for (const auto& list : lists) axis[i].push_back(list[i]);
    axes.push_back(axis);
  }
  if (axes.empty() && cases.empty())
    r.fail("no [grid] or [zip] lists and no [[case]]: nothing to scan (run a single scene with stribeck run)");
  std::size_t total = std::max<std::size_t>(cases.size(), 1);
  for (const auto& axis : axes) {
    total *= axis.size();
    if (total > kMaxPoints)
      r.fail("the lists make more than " + std::to_string(kMaxPoints) + " points; split the scan into smaller ones");
  }
  for (const Case& c : cases) scan.cases.push_back(c.name);

  const std::vector<std::string> labels = key_labels(scan.varied_keys);
  std::map<std::string, std::size_t> point_of_name;
  // Without cases, one pass with no case; with them, the cases vary slowest.
  for (std::size_t ci = 0; ci < std::max<std::size_t>(cases.size(), 1); ++ci) {
    const Case* c = cases.empty() ? nullptr : &cases[ci];
    std::set<std::string> case_keys;
    if (c)
      for (const Entry& e : c->entries) case_keys.insert(e.key);
    std::vector<std::size_t> index(axes.size(), 0);
    while (true) {
      ScanPoint p;
      std::vector<const Value*> raw;  // the values as written, one per varied key
      for (std::size_t a = 0; a < axes.size(); ++a)
        for (const Value* v : axes[a][index[a]]) {
          raw.push_back(v);
          p.values.push_back(scan_value(*v));
        }
      for (const auto& [key, override] : fixed)
        if (!case_keys.count(key)) p.overrides.push_back(override);
      if (c) {
        p.case_name = c->name;
        p.name = "case=" + c->name;
        for (const Entry& e : c->entries) p.overrides.push_back(e.key + "=" + override_text(e.key, *e.value, scan_dir));
      }
      for (std::size_t k = 0; k < p.values.size(); ++k) {
        p.name += (p.name.empty() ? "" : "__") + labels[k] + "=" + file_name_safe(p.values[k].label);
        p.overrides.push_back(scan.varied_keys[k] + "=" + override_text(scan.varied_keys[k], *raw[k], scan_dir));
      }
      if (p.name.size() > kMaxNameLength)
        r.fail("point " + p.name + ": the directory name is longer than " + std::to_string(kMaxNameLength) +
               " characters; vary fewer keys or use shorter values");
      if (auto [it, fresh] = point_of_name.emplace(p.name, scan.points.size()); !fresh)
        r.fail("two points share the directory name " + p.name + " (values that differ only in characters not " +
               "allowed in file names, or a value listed twice)");
      p.directory = (fs::path(scan.output) / p.name).string();
      p.overrides.push_back("output.directory=" + toml_quote(p.directory));
      scan.points.push_back(std::move(p));

      std::size_t a = axes.size();
      while (a > 0 && ++index[a - 1] == axes[a - 1].size()) index[--a] = 0;
      if (a == 0) break;
    }
  }
  return scan;
}

ScanFile read_scan_file(const std::string& path, const ScanCommandLine& command_line) {
  std::error_code ec;
  std::ifstream in;
  if (!fs::is_directory(path, ec)) in.open(path, std::ios::binary);
  if (!in.is_open()) throw ScanError("cannot open scan file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scan(text.str(), path, command_line);
}

std::vector<Scene> validate_points(const ScanFile& scan) {
  std::vector<Scene> scenes;
  for (const ScanPoint& p : scan.points) {
    try {
      scenes.push_back(read_scene(scan.base, p.overrides));
    } catch (const SceneError& e) {
      throw ScanError(scan.source + ": point " + p.name + ": " + e.what());
    }
  }
  return scenes;
}

}  // namespace stribeck
