// Named cases ([[case]]), the command line's --set, --output and --base, and relative paths in scan files: the
// points they make (parse_scan), what they refuse, and end to end through the binary (tiny points).
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "binary_runner.hpp"
#include "io/scan_file.hpp"
#include "scan_support.hpp"

namespace fs = std::filesystem;
using namespace stribeck;
using Catch::Matchers::Contains;
using stribeck::testing::run_stribeck;

namespace {

// A temporary directory of this file's tests.
struct TempDir : testing::TempDir {
  explicit TempDir(const std::string& name) : testing::TempDir("stribeck_test_scan_cases_", name) {}
};
using testing::kTinyScene;
using testing::read_file;
using testing::write_file;

// A scan file with the tiny scene beside it, its output in dir/out.
fs::path make_scan(const fs::path& dir, const std::string& body) {
  write_file(dir / "tiny.toml", kTinyScene);
  write_file(dir / "scan.toml", "base = \"tiny.toml\"\noutput = \"" + (dir / "out").string() + "\"\n" + body);
  return dir / "scan.toml";
}

// The scan's message for a file, or "(accepted)".
std::string refusal(const std::string& text, const ScanCommandLine& command_line = {}) {
  try {
    validate_points(parse_scan(text, std::string(STRIBECK_SOURCE_DIR) + "/tests/data/scans/inline.toml",
                               command_line));
  } catch (const ScanError& e) {
    return e.what();
  }
  return "(accepted)";
}

using testing::read_csv;

std::vector<std::string> csv_header(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

std::string status_of(const fs::path& point) {
  std::ifstream in(point / "summary.json");
  if (!in) return "(no summary.json)";
  return nlohmann::json::parse(in).value("status", "");
}

// A list-of-strings attribute of scan.h5's root, or {"(missing)"}.
std::vector<std::string> h5_strings(const fs::path& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {"(missing)"};
  std::vector<std::string> out{"(missing)"};
  if (H5Aexists(f, name) > 0) {
    const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
    const hid_t space = H5Aget_space(a);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);  // as written: HDF5 converts no strings between character sets
    const hssize_t n = H5Sget_simple_extent_type(space) == H5S_NULL ? 0 : H5Sget_simple_extent_npoints(space);
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    out.clear();
    if (n > 0 && H5Aread(a, type, p.data()) >= 0)
      for (char* c : p) {
        out.emplace_back(c ? c : "");
        H5free_memory(c);
      }
    H5Tclose(type);
    H5Sclose(space);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

bool h5_has(const fs::path& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  const bool has = H5Lexists(f, name, H5P_DEFAULT) > 0;
  H5Fclose(f);
  return has;
}

const std::string kHead = "base = \"../good_scene.toml\"\noutput = \"runs/x\"\n";

}  // namespace

TEST_CASE("scan cases are one more axis, the slowest, and name their points case=<name>", "[scan]") {
  const ScanFile s = parse_scan(kHead + R"([set]
"flow.strain" = 2.0
"time.max_displacement" = 1e-3
[grid]
"flow.shear_rate" = [0.1, 1.0]
[zip]
"particles.seed" = [1, 2]
[[case]]
name = "ref_d1e-4"
"time.max_displacement" = 1e-4
[[case]]
name = "newton2"
time.newton_iterations = 2
)",
                                std::string(STRIBECK_SOURCE_DIR) + "/tests/data/scans/inline.toml");
  CHECK(s.cases == std::vector<std::string>{"ref_d1e-4", "newton2"});
  CHECK(s.varied_keys == std::vector<std::string>{"flow.shear_rate", "particles.seed"});
  REQUIRE(s.points.size() == 8);
  CHECK(s.points[0].name == "case=ref_d1e-4__shear_rate=0.1__seed=1");
  CHECK(s.points[1].name == "case=ref_d1e-4__shear_rate=0.1__seed=2");
  CHECK(s.points[3].name == "case=ref_d1e-4__shear_rate=1__seed=2");
  CHECK(s.points[4].name == "case=newton2__shear_rate=0.1__seed=1");
  CHECK(s.points[7].name == "case=newton2__shear_rate=1__seed=2");
  CHECK(s.points[0].case_name == "ref_d1e-4");
  CHECK(s.points[7].case_name == "newton2");
  CHECK(s.points[7].directory == "runs/x/case=newton2__shear_rate=1__seed=2");
  // The case overrides [set]; a key it leaves out keeps [set]'s value.
  CHECK(s.points[0].overrides == std::vector<std::string>{"flow.strain=2.0", "time.max_displacement=0.0001",
                                                          "flow.shear_rate=0.1", "particles.seed=1",
                                                          "output.directory=\"runs/x/" + s.points[0].name + "\""});
  CHECK(s.points[7].overrides == std::vector<std::string>{"flow.strain=2.0", "time.max_displacement=0.001",
                                                          "time.newton_iterations=2", "flow.shear_rate=1.0",
                                                          "particles.seed=2",
                                                          "output.directory=\"runs/x/" + s.points[7].name + "\""});
  const std::vector<Scene> scenes = validate_points(s);
  REQUIRE(scenes.size() == 8);
  CHECK(scenes[0].time.max_displacement == 1e-4);
  CHECK(scenes[0].time.newton_iterations == 0);
  CHECK(scenes[7].time.max_displacement == 1e-3);
  CHECK(scenes[7].time.newton_iterations == 2);

  // Cases alone are a scan too: one point per case.
  const ScanFile only = parse_scan(kHead + "[[case]]\nname = \"a\"\n\"flow.strain\" = 1.0\n[[case]]\nname = \"b\"\n",
                                   std::string(STRIBECK_SOURCE_DIR) + "/tests/data/scans/inline.toml");
  REQUIRE(only.points.size() == 2);
  CHECK(only.points[0].name == "case=a");
  CHECK(only.points[1].name == "case=b");
  CHECK(only.points[1].overrides == std::vector<std::string>{"output.directory=\"runs/x/case=b\""});
}

TEST_CASE("scan cases: a key also varied by [grid] or [zip], and bad or repeated names, are refused", "[scan]") {
  const std::string in_grid = refusal(kHead + R"([grid]
"flow.shear_rate" = [0.1, 1.0]
[[case]]
name = "fine"
"flow.shear_rate" = 0.5
)");
  CHECK_THAT(in_grid, Contains("inline.toml") && Contains("[[case]] fine sets flow.shear_rate, which [grid] varies"));
  CHECK_THAT(refusal(kHead + "[zip]\n\"particles.seed\" = [1, 2]\n[[case]]\nname = \"s\"\nparticles.seed = 3\n"),
             Contains("[[case]] s sets particles.seed, which [zip] varies"));

  const std::string twice = refusal(kHead + "[[case]]\nname = \"a\"\n[[case]]\nname = \"a\"\n");
  CHECK_THAT(twice, Contains("inline.toml") && Contains("[[case]] a: the name is given to two cases"));
  for (const std::string bad : {"\"\"", "\"a/b\"", "\"..\"", "\"a b\"", "\"x=1\"", "3"}) {
    INFO(bad);
    CHECK_THAT(refusal(kHead + "[[case]]\nname = " + bad + "\n"),
               Contains("[[case]] number 1: name = " + bad + ": must be a non-empty string of letters, digits"));
  }
  CHECK_THAT(refusal(kHead + "[[case]]\n\"flow.strain\" = 1.0\n"), Contains("[[case]] number 1: name is missing"));
  CHECK_THAT(refusal(kHead + "[case]\nname = \"a\"\n"), Contains("must be [[case]] tables"));
  CHECK_THAT(refusal(kHead + "[[case]]\nname = \"a\"\nstrain = 1.0\n"),
             Contains("[[case]] a key \"strain\": must be a scene key section.key"));
  CHECK_THAT(refusal(kHead + "[[case]]\nname = \"a\"\n\"output.directory\" = \"x\"\n"),
             Contains("[[case]] a output.directory: the scan sets it"));
  // A bad value in a case is the scene reader's to refuse, naming the point.
  CHECK_THAT(refusal(kHead + "[[case]]\nname = \"neg\"\n\"flow.shear_rate\" = -1.0\n"),
             Contains("point case=neg:") && Contains("flow.shear_rate"));
  CHECK(refusal(kHead + "[[case]]\nname = \"A-1.5_x+y\"\n") == "(accepted)");
}

TEST_CASE("scan --set applies after [set] and is refused for a varied key, --output replaces output", "[scan]") {
  const std::string body = kHead + R"([set]
"flow.strain" = 2.0
[grid]
"flow.shear_rate" = [0.1, 1.0]
[[case]]
name = "a"
"time.max_displacement" = 1e-4
)";
  const std::string source = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/scans/inline.toml";
  const ScanFile s = parse_scan(body, source, {{"flow.strain=3.0", "particles.seed=7"}, "elsewhere/out", ""});
  REQUIRE(s.points.size() == 2);
  CHECK(s.output == "elsewhere/out");
  CHECK(s.points[0].directory == "elsewhere/out/case=a__shear_rate=0.1");
  CHECK(s.command_line_set == std::vector<std::string>{"flow.strain=3.0", "particles.seed=7"});
  CHECK(s.points[0].overrides ==
        std::vector<std::string>{"flow.strain=3.0", "particles.seed=7", "time.max_displacement=0.0001",
                                 "flow.shear_rate=0.1", "output.directory=\"elsewhere/out/case=a__shear_rate=0.1\""});
  const std::vector<Scene> scenes = validate_points(s);
  CHECK(scenes[1].flow.strain == 3.0);
  CHECK(scenes[1].particles.seed == 7);

  CHECK_THAT(refusal(body, {{"flow.shear_rate=0.5"}, "", ""}),
             Contains("inline.toml") && Contains("--set flow.shear_rate=0.5: [grid] varies flow.shear_rate"));
  CHECK_THAT(refusal(body, {{"time.max_displacement=1e-2"}, "", ""}),
             Contains("--set time.max_displacement=1e-2: [[case]] a sets time.max_displacement"));
  CHECK_THAT(refusal(body, {{"strain"}, "", ""}), Contains("--set 'strain': expected section.key=value"));
  CHECK_THAT(refusal(body, {{"output.directory=x"}, "", ""}), Contains("use --output instead"));
  CHECK_THAT(refusal(body, {{"flow.strain=-1"}, "", ""}),
             Contains("point case=a__shear_rate=0.1:") && Contains("flow.strain"));
}

TEST_CASE("scan paths in [set], [grid] and cases are relative to the scan file, --set paths to here", "[scan]") {
  TempDir tmp("paths");
  // Eight particles on a lattice in a box of 10; the scene has no count, so the file must be found.
  write_file(tmp.path / "data" / "lattice.txt",
             "2.5 2.5 2.5 1\n7.5 2.5 2.5 1\n2.5 7.5 2.5 1\n7.5 7.5 2.5 1\n"
             "2.5 2.5 7.5 1\n7.5 2.5 7.5 1\n2.5 7.5 7.5 1\n7.5 7.5 7.5 1\n");
  write_file(tmp.path / "data" / "other.txt", "2.5 2.5 2.5 1\n7.5 7.5 7.5 1\n");
  write_file(tmp.path / "scans" / "box.toml",
             "[particles]\nbox = 10\n[flow]\nstrain = 0.02\nsteady_from = 0.0\n[output]\nsample_every = 0.005\n"
             "snapshot_every = 0.01\n[lubrication]\n[repulsion]\n");
  const fs::path file = tmp.path / "scans" / "scan.toml";
  write_file(file, "base = \"box.toml\"\noutput = \"" + (tmp.path / "out").string() + "\"\n" + R"([set]
"particles.configuration" = "../data/lattice.txt"
[[case]]
name = "lattice"
[[case]]
name = "other"
"particles.configuration" = "../data/other.txt"
[grid]
"flow.shear_rate" = [0.1]
)");
  const std::string lattice = (tmp.path / "data" / "lattice.txt").lexically_normal().string();
  const std::string other = (tmp.path / "data" / "other.txt").lexically_normal().string();
  const ScanFile s = read_scan_file(file.string());
  REQUIRE(s.points.size() == 2);
  CHECK(s.points[0].overrides.front() == "particles.configuration=\"" + lattice + "\"");
  // The case's value replaces [set]'s.
  CHECK(s.points[1].overrides.front() == "particles.configuration=\"" + other + "\"");
  CHECK(std::count(s.points[1].overrides.begin(), s.points[1].overrides.end(),
                   "particles.configuration=\"" + lattice + "\"") == 0);
  const std::vector<Scene> scenes = validate_points(s);
  CHECK(scenes[0].particles.configuration == lattice);
  CHECK(scenes[1].particles.configuration == other);

  // A path in a [grid] list, likewise; its label in the point name stays as written.
  write_file(tmp.path / "scans" / "grid.toml",
             "base = \"box.toml\"\noutput = \"o\"\n[grid]\n\"particles.configuration\" = [\"../data/other.txt\"]\n");
  const ScanFile g = read_scan_file((tmp.path / "scans" / "grid.toml").string());
  REQUIRE(g.points.size() == 1);
  CHECK(g.points[0].name == "configuration=.._data_other.txt");
  CHECK(g.points[0].overrides.front() == "particles.configuration=\"" + other + "\"");

  // On the command line a path is relative to the working directory, quoted or not.
  const ScanFile c = read_scan_file(file.string(), {{"particles.checkpoint=some/checkpoint.bin"}, "", ""});
  const std::string here = (fs::current_path() / "some/checkpoint.bin").lexically_normal().string();
  CHECK(c.command_line_set == std::vector<std::string>{"particles.checkpoint=\"" + here + "\""});
  const ScanFile q = read_scan_file(file.string(), {{"particles.checkpoint=\"some/checkpoint.bin\""}, "", ""});
  CHECK(q.command_line_set == c.command_line_set);

  // Through the binary, from another working directory than the scan file's: the run finds the files.
  const auto r = run_stribeck({"scan", file.string()}, 120);
  INFO(r.out << r.err);
  CHECK(r.code == 0);
  CHECK(status_of(tmp.path / "out" / "case=lattice__shear_rate=0.1") == "completed");
  CHECK(status_of(tmp.path / "out" / "case=other__shear_rate=0.1") == "completed");
  CHECK_THAT(read_file(tmp.path / "out" / "case=other__shear_rate=0.1" / "scene.toml"),
             Contains("configuration = \"" + other + "\""));
}

TEST_CASE("scan end to end: cases, --set and --output, and a rerun with another --set is refused", "[scan]") {
  TempDir tmp("e2e");
  const fs::path file = make_scan(tmp.path, R"(jobs = 2
[set]
"flow.strain" = 0.03
[[case]]
name = "slow"
"flow.shear_rate" = 0.1
[[case]]
name = "fast"
"flow.shear_rate" = 1.0
)");
  const fs::path moved = tmp.path / "moved";
  const auto first = run_stribeck({"scan", file.string(), "--set", "flow.strain=0.02", "--output", moved.string()}, 120);
  INFO(first.out << first.err);
  REQUIRE(first.code == 0);
  CHECK_THAT(first.out, Contains("2 points, 2 run now"));
  CHECK(!fs::exists(tmp.path / "out"));
  CHECK(status_of(moved / "case=slow") == "completed");
  CHECK(status_of(moved / "case=fast") == "completed");
  CHECK_THAT(read_file(moved / "case=fast" / "scene.toml"), Contains("strain = 0.02"));
  const std::vector<std::string> header = csv_header(moved / "scan.csv");
  REQUIRE(header.size() > 3);
  CHECK(header[0] == "point");
  CHECK(header[1] == "case");
  CHECK(header[2] == "status");
  const auto rows = read_csv(moved / "scan.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("case") == "slow");
  CHECK(rows[1].at("case") == "fast");
  CHECK(rows[1].at("point") == "case=fast");
  CHECK(rows[1].at("status") == "completed");
  // scan.h5 has the same columns and records what the command line added.
  CHECK(h5_has(moved / "scan.h5", "case"));
  CHECK(h5_strings(moved / "scan.h5", "set") == std::vector<std::string>{"flow.strain=0.02"});
  CHECK(h5_strings(moved / "scan.h5", "cases") == std::vector<std::string>{"slow", "fast"});
  CHECK(h5_strings(moved / "scan.h5", "varied_keys").empty());

  const auto again = run_stribeck({"scan", file.string(), "--set", "flow.strain=0.02", "--output", moved.string()});
  CHECK(again.code == 0);
  CHECK_THAT(again.out, Contains("2 points, 0 run now, 2 already completed"));

  // Another --set asks for other scenes: the completed points are not taken for them, nor overwritten.
  const auto before = fs::last_write_time(moved / "case=fast" / "summary.json");
  const auto changed = run_stribeck({"scan", file.string(), "--set", "flow.strain=0.025", "--output", moved.string()});
  CHECK(changed.code == 2);
  CHECK_THAT(changed.err, Contains("completed with a different scene") &&
                              Contains("flow.strain = 0.02 there, 0.025 now"));
  CHECK(fs::last_write_time(moved / "case=fast" / "summary.json") == before);

  // A --set of a key a case varies: exit code 2, nothing written.
  const fs::path never = tmp.path / "never";
  const auto refused =
      run_stribeck({"scan", file.string(), "--set", "flow.shear_rate=0.5", "--output", never.string()});
  CHECK(refused.code == 2);
  CHECK_THAT(refused.err, Contains("scan.toml") && Contains("[[case]] slow sets flow.shear_rate"));
  CHECK(!fs::exists(never));
}

TEST_CASE("scan --base replaces the scan file's base, relative to the working directory", "[scan]") {
  TempDir tmp("base");
  const fs::path file = make_scan(tmp.path, "[[case]]\nname = \"a\"\n");
  write_file(tmp.path / "other.toml", std::string(kTinyScene) + "[contact]\n");
  const ScanFile s = read_scan_file(file.string(), {{}, "", (tmp.path / "other.toml").string()});
  CHECK(s.base == (tmp.path / "other.toml").string());
  CHECK_THAT(refusal(kHead + "[[case]]\nname = \"a\"\n", {{}, "", "no/such/scene.toml"}),
             Contains("--base no/such/scene.toml: no such scene file"));
}

// scan_path_keys() must name every path key of the scene schemas (but output.directory, which the scan sets):
// one it missed would reach a point relative to the working directory instead of the scan file.
TEST_CASE("scan path keys are the scene schemas' path keys", "[scan]") {
  std::ifstream in(std::string(STRIBECK_SOURCE_DIR) + "/io/scene_reader.cpp");
  std::ostringstream text;
  text << in.rdbuf();
  const std::regex section(R"re(s\.name = "([a-z_]+)";)re");
  const std::regex field(R"re(\bpath\("([a-z_0-9]+)")re");
  std::set<std::string> schema;
  std::string current;
  std::istringstream lines(text.str());
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, section)) current = m[1];
    else if (!current.empty() && std::regex_search(line, m, field)) schema.insert(current + "." + std::string(m[1]));
  }
  REQUIRE(schema.count("output.directory") == 1);
  schema.erase("output.directory");
  const std::set<std::string> scan(scan_path_keys().begin(), scan_path_keys().end());
  CHECK(scan == schema);
}
