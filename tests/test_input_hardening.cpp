// Input that must not hurt (docs/input-guarantees.md): one test per way a mutation fuzz once got bad input
// past the readers — a damaged checkpoint resumed, a crash on a long name, numbers clamped instead of
// refused, NUL characters in paths, files `check` never looked at, overlapping particles that exhausted
// memory, an error that blamed the wrong key, and a scan file mistaken for a scene. Each states the
// expected outcome: exit 2 or a SceneError naming the file and the key.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "binary_runner.hpp"
#include "run/initial_configuration.hpp"
#include "engine/observables.hpp"
#include "run/run_checkpoint.hpp"
#include "engine/simulation.hpp"
#include "core/binary_archive.hpp"
#include "io/configuration_file.hpp"
#include "io/scan_file.hpp"
#include "io/scene_reader.hpp"
#include "io/toml_parse.hpp"

namespace fs = std::filesystem;
using namespace stribeck;
using stribeck::testing::run_stribeck;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string kSource = STRIBECK_SOURCE_DIR;
const std::string kRestartScene = kSource + "/tests/data/restart_scene.toml";
const std::string kGoodScene = kSource + "/tests/data/good_scene.toml";
const std::string kHuge = "123456789012345678901234567890";

std::string fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stribeck_hardening_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The message of the `Error` that `f` throws; "" when it throws nothing, and "another exception: ..." for any
// other exception, so that a filesystem_error or a bad_alloc fails the Contains checks.
template <class Error>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("another exception: ") + e.what();
  }
  return "";
}

std::string scene_error(const std::function<void()>& f) { return error_of<SceneError>(f); }

// A scene of the restart test's 60 particles over a short strain, in `dir`.
std::vector<std::string> short_run(const std::string& dir) {
  return {"output.directory=" + dir, "flow.strain=0.03", "flow.steady_from=0", "output.checkpoint_every=0.01"};
}

std::vector<std::string> with_sets(std::vector<std::string> head, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    head.push_back("--set");
    head.push_back(o);
  }
  return head;
}

// Offsets of the archive's first fields: the magic string, the scene text, the Lees–Edwards offset, then
// the length of the positions. The same in every format that starts with the magic and the scene.
std::uint64_t positions_length_offset(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::int64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  std::uint64_t at = sizeof n + std::uint64_t(n);
  in.seekg(std::streamoff(at));
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  return at + sizeof n + std::uint64_t(n) + sizeof(double);
}

void patch(const std::string& path, std::uint64_t offset, const std::function<void(char*, std::size_t)>& edit,
           std::size_t bytes) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::vector<char> buffer(bytes);
  f.seekg(std::streamoff(offset));
  f.read(buffer.data(), std::streamsize(bytes));
  edit(buffer.data(), bytes);
  f.seekp(std::streamoff(offset));
  f.write(buffer.data(), std::streamsize(bytes));
}

}  // namespace

TEST_CASE("a checkpoint damaged after it was written is refused by name, never resumed", "[input][checkpoint]") {
  // The state of a run after 30 steps, as the checkpoint of a run of each directory's scene that has no
  // summary yet: the same `run` command would resume it.
  const Scene first = read_scene(kRestartScene, short_run(fresh_directory("checkpoint_damaged")));
  Simulation sim(first, initial_configuration(first));
  for (int k = 0; k < 30; ++k) sim.step();
  const ObservableRecorder rec(contact_section(first)->asperity_height);
  const std::string file = "/" + std::string(kCheckpointFile);

  struct Damage {
    std::string name;
    std::function<void(const std::string&)> apply;
  };
  const std::vector<Damage> damages = {
      {"one bit flipped 8 bytes from the end",
       [](const std::string& p) { patch(p, fs::file_size(p) - 8, [](char* b, std::size_t) { b[0] ^= 0x10; }, 1); }},
      {"16 bytes inverted in the middle",
       [](const std::string& p) {
         patch(p, fs::file_size(p) / 2,
               [](char* b, std::size_t n) { for (std::size_t k = 0; k < n; ++k) b[k] = char(~b[k]); }, 16);
       }},
      {"the positions' length set to 2^34 - 1", [](const std::string& p) {
         const std::int64_t huge = (std::int64_t(1) << 34) - 1;
         patch(p, positions_length_offset(p), [&](char* b, std::size_t) { std::memcpy(b, &huge, sizeof huge); }, 8);
       }}};
  {  // the control: the same checkpoint undamaged is resumed, and the short run completes
    const std::string dir = fresh_directory("checkpoint_damaged");
    write_checkpoint(read_scene(kRestartScene, short_run(dir)), sim, rec, Schedule{});
    const auto r = run_stribeck(with_sets({"run", kRestartScene, "--no-progress"}, short_run(dir)));
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(nlohmann::json::parse(stribeck::testing::slurp(dir + "/summary.json")).value("resumed_from_checkpoint", false));
    fs::remove_all(dir);
  }
  for (const Damage& d : damages) {
    INFO(d.name);
    const std::string dir = fresh_directory("checkpoint_damaged");
    write_checkpoint(read_scene(kRestartScene, short_run(dir)), sim, rec, Schedule{});
    REQUIRE(fs::file_size(dir + file) > 1000);
    d.apply(dir + file);
    const auto r = run_stribeck(with_sets({"run", kRestartScene, "--no-progress"}, short_run(dir)));
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(dir + file) && Contains("damaged") && Contains("output.directory elsewhere"));
    CHECK_THAT(r.err, !Contains("bad_alloc") && !Contains("residual"));
    CHECK_FALSE(fs::exists(dir + "/summary.json"));  // nothing ran
    fs::remove_all(dir);
  }
}

TEST_CASE("a size field larger than the file is refused before anything is allocated for it", "[input][checkpoint]") {
  const std::string dir = fresh_directory("archive_length");
  const std::string path = dir + "/lengths.bin";
  {
    ArchiveWriter out(path);
    out.put(std::int64_t((std::int64_t(1) << 34) - 1));  // a length that a 16 GiB guard passes; 24 bytes each
    out.put(1.0);
    out.commit();
  }
  ArchiveReader in(path);
  CHECK_THAT(error_of<std::runtime_error>([&] { in.get_vec3s(); }), Contains(path) && Contains("bytes left"));
  fs::remove_all(dir);
}

TEST_CASE("a checkpoint of an older format is refused, naming the file and its format", "[input][checkpoint]") {
  const std::string dir = fresh_directory("old_format");
  const std::string path = dir + "/checkpoint.bin";
  {
    std::ofstream out(path, std::ios::binary);
    const std::string old = "STRIBECK-CHECKPOINT-4";
    const std::int64_t n = static_cast<std::int64_t>(old.size());
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    out.write(old.data(), n);
    out.write("0123456789abcdef", 16);
  }
  CHECK_THAT(error_of<std::runtime_error>([&] { ArchiveReader in(path); }),
             Contains(path) && Contains("this version") && Contains("STRIBECK-CHECKPOINT-4"));
  fs::remove_all(dir);
}

TEST_CASE("a file name too long for the file system is bad input, not a crash", "[input]") {
  const std::string name = std::string(256, 'c');
  SECTION("particles.checkpoint, in process") {
    CHECK_THAT(scene_error([&] { read_scene(kRestartScene, {"particles.checkpoint=" + name}); }),
               Contains("particles.checkpoint") && Contains("255 bytes"));
  }
  SECTION("output.directory, in process") {
    CHECK_THAT(scene_error([&] { read_scene(kRestartScene, {"output.directory=runs/" + name}); }),
               Contains("output.directory") && Contains("255 bytes"));
  }
  SECTION("through stribeck check") {
    const auto r = run_stribeck({"check", kRestartScene, "--set", "particles.checkpoint=" + name});
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("particles.checkpoint"));
  }
}

TEST_CASE("numbers that do not fit their type are refused naming the key, not clamped", "[input]") {
  struct Case {
    std::string override_text, key, shown;
  };
  const std::vector<Case> cases = {
      {"particles.seed=" + kHuge, "particles.seed", kHuge},
      {"particles.radii=[1.0, " + kHuge + "]", "particles.radii", kHuge},
      {"flow.strain=" + kHuge, "flow.strain", kHuge},
      {"flow.shear_rate=-" + kHuge, "flow.shear_rate", "-" + kHuge},
      {"contact.kn=" + kHuge, "contact.kn", kHuge},
      {"contact.kn=0x1_0000_0000_0000_0000", "contact.kn", "0x1_0000_0000_0000_0000"},
      {"flow.strain=1e999", "flow.strain", "1e999"},
      {"particles.radii=[1.0, 1e400]", "particles.radii", "1e400"},
      {"flow.shear_rate=1e-400", "flow.shear_rate", "1e-400"},
      {"contact.kn=4e-320", "contact.kn", "4e-320"},
  };
  for (const Case& c : cases) {
    INFO(c.override_text);
    CHECK_THAT(scene_error([&] { read_scene(kGoodScene, {c.override_text}); }),
               Contains(c.key) && Contains(c.shown) && (Contains("64-bit integer") || Contains("double")));
  }
  // The same in the file itself, and the largest integer that fits is still a valid seed.
  CHECK_THAT(scene_error([] { parse_scene("[particles]\ncount = 10\nseed = " + kHuge + "\n", "big.toml"); }),
             Contains("big.toml") && Contains("particles.seed = " + kHuge));
  CHECK(parse_scene("[particles]\ncount = 10\nseed = 9223372036854775807\n", "max.toml").particles.seed ==
        9223372036854775807UL);

  SECTION("scan grid lists") {
    const std::string scan = "base = \"../good_scene.toml\"\noutput = \"runs/x\"\n[grid]\n\"flow.shear_rate\" = [0.1, " +
                             kHuge + "]\n";
    CHECK_THAT(error_of<ScanError>([&] { parse_scan(scan, kSource + "/tests/data/scans/huge.toml"); }),
               Contains("huge.toml") && Contains("flow.shear_rate") && Contains(kHuge));
  }
}

TEST_CASE("binary integers too long for the TOML parser are refused from their text, before it reads them", "[input]") {
  // toml11 doubles a signed place value per 0b digit, which overflows from the 63rd digit on (undefined
  // behaviour, found by the sanitizer build's fuzz test); the reader must refuse such a literal unread.
  const std::string ones63 = "0b" + std::string(63, '1');
  CHECK_THAT(scene_error([&] { parse_scene("[particles]\ncount = 10\nseed = " + ones63 + "\n", "bin.toml"); }),
             Contains("bin.toml") && Contains("line 3") && Contains("binary integer"));
  CHECK_THAT(scene_error([&] { read_scene(kGoodScene, {"particles.seed=" + ones63}); }),
             Contains("particles.seed") && Contains("binary integer"));
  const std::string scan =
      "base = \"../good_scene.toml\"\noutput = \"runs/x\"\n[grid]\n\"particles.seed\" = [1, " + ones63 + "]\n";
  CHECK_THAT(error_of<ScanError>([&] { parse_scan(scan, kSource + "/tests/data/scans/bin.toml"); }),
             Contains("bin.toml") && Contains("line 4") && Contains("binary integer"));
  // 62 digits are read, underscores do not count, and the same text in a string or a comment is no literal.
  CHECK(parse_scene("[particles]\ncount = 10\nseed = 0b" + std::string(62, '1') + "\n", "b62.toml").particles.seed ==
        (std::uint64_t(1) << 62) - 1);
  CHECK(overlong_binary_literal("a = 0b" + std::string(31, '1') + "_" + std::string(31, '0')) == "");
  CHECK(overlong_binary_literal("s = \"" + ones63 + "\" # " + ones63 + "\nt = '''\n" + ones63 + "'''\n") == "");
  CHECK(overlong_binary_literal("s = \"\\\"\"\nx = [\n 1,\n" + ones63 + "]") == "line 4: " + ones63);
}

TEST_CASE("control characters in paths are refused naming the key", "[input]") {
  for (const std::string key : {"configuration", "checkpoint"}) {
    INFO(key);
    const std::string text = "[particles]\nbox = 15\n" + key + " = \"start\\u0000.xyz\"\n";
    CHECK_THAT(scene_error([&] { parse_scene(text, "nul.toml"); }),
               Contains("particles." + key) && Contains("control character"));
  }
  CHECK_THAT(scene_error([] { parse_scene("[particles]\ncount = 10\n[output]\ndirectory = \"out\\u0001\"\n", "x.toml"); }),
             Contains("output.directory") && Contains("control character"));
  const std::string scan = "base = \"../good_scene.toml\\u0000\"\noutput = \"runs/x\"\n[grid]\n\"flow.strain\" = [1, 2]\n";
  CHECK_THAT(error_of<ScanError>([&] { parse_scan(scan, kSource + "/tests/data/scans/nul.toml"); }),
             Contains("base") && Contains("control character"));

  SECTION("run creates no stray directory") {
    const std::string dir = fresh_directory("nul_directory");
    const std::string scene = dir + "/scene.toml";
    write_text(scene, "[particles]\ncount = 60\n[flow]\nstrain = 0.01\nsteady_from = 0\n[output]\ndirectory = \"" + dir +
                          "/out\\u0000tail\"\n");
    const auto r = run_stribeck({"run", scene, "--no-progress"});
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("output.directory"));
    CHECK_FALSE(fs::exists(dir + "/out"));
    fs::remove_all(dir);
  }
}

TEST_CASE("check reads every file the scene names, as run would", "[input]") {
  const std::string dir = fresh_directory("named_files");
  const std::string scene = dir + "/scene.toml";
  write_text(scene, "[particles]\nbox = 15\nconfiguration = \"start.txt\"\n[flow]\nstrain = 0.01\nsteady_from = 0\n");
  SECTION("a configuration file that does not exist") {
    CHECK_THAT(scene_error([&] { read_scene(scene); }), Contains("particles.configuration") && Contains("no such file"));
    const auto r = run_stribeck({"check", scene});
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(dir + "/start.txt"));
  }
  SECTION("a configuration path that is a directory") {
    fs::create_directories(dir + "/start.txt");
    CHECK_THAT(scene_error([&] { read_scene(scene); }), Contains("particles.configuration") && Contains("directory"));
    CHECK(run_stribeck({"check", scene}).code == 2);
  }
  SECTION("a checkpoint that is not one") {
    write_text(dir + "/fake.bin", "not a checkpoint");
    CHECK_THAT(scene_error([&] { read_scene(kRestartScene, {"particles.checkpoint=" + dir + "/fake.bin"}); }),
               Contains("particles.checkpoint") && Contains(dir + "/fake.bin") && Contains("this version"));
  }
  fs::remove_all(dir);
}

TEST_CASE("overlapping or coincident particles in a configuration file are refused at read time", "[input]") {
  const std::string dir = fresh_directory("overlaps");
  const std::string config = dir + "/start.txt";
  const Vec3 box(15, 15, 15);

  SECTION("ten thousand copies of one line: refused quickly, naming lines 1 and 2") {
    std::string text;
    for (int k = 0; k < 10000; ++k) text += "5 5 5 1\n";
    write_text(config, text);
    const auto start = std::chrono::steady_clock::now();
    CHECK_THAT(error_of<std::runtime_error>([&] { read_configuration_file(config, box); }),
               Contains(config) && Contains("volume fraction") && Contains("lines 1 and 2") && Contains("coincident"));
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 2.0);
  }
  SECTION("a pair that overlaps across the periodic boundary") {
    write_text(config, "# x y z a\n7 7 7 1\n0.5 5 5 1\n14.6 5 5 1\n");
    CHECK_THAT(error_of<std::runtime_error>([&] { read_configuration_file(config, box); }),
               Contains(config) && Contains("lines 3 and 4") && Contains("overlap"));
  }
  SECTION("a sphere wider than the box") {
    write_text(config, "7 7 7 8\n");
    CHECK_THAT(error_of<std::runtime_error>([&] { read_configuration_file(config, box); }),
               Contains(config) && Contains("line 1") && Contains("own periodic image"));
  }
  SECTION("through the scene: check and run exit 2 naming the file, and run creates no directory") {
    write_text(config, "2 2 2 1\n3.5 2 2 1\n9 9 9 1.4\n");
    const std::string scene = dir + "/scene.toml";
    write_text(scene, "[particles]\nbox = 15\nconfiguration = \"start.txt\"\n[flow]\nstrain = 0.01\nsteady_from = 0\n"
                      "[output]\ndirectory = \"" + dir + "/out\"\n");
    CHECK_THAT(scene_error([&] { read_scene(scene); }), Contains("particles.configuration") && Contains("lines 1 and 2"));
    const auto checked = run_stribeck({"check", scene});
    CHECK(checked.code == 2);
    const auto ran = run_stribeck({"run", scene, "--no-progress"});
    INFO(ran.err);
    CHECK(ran.code == 2);
    CHECK_THAT(ran.err, Contains(config) && Contains("lines 1 and 2") && Contains("base spheres 0 and 1"));
    CHECK_FALSE(fs::exists(dir + "/out"));
  }
  SECTION("particles outside the box are wrapped, and check says so") {
    write_text(config, "2 2 2 1\n-3 7 7 1\n9 20 9 1.4\n");
    const Configuration c = read_configuration_file(config, box);
    CHECK(c.positions[1].isApprox(Vec3(12, 7, 7)));
    const std::string scene = dir + "/scene.toml";
    write_text(scene, "[particles]\nbox = 15\nconfiguration = \"start.txt\"\n");
    const auto r = run_stribeck({"check", scene});
    CHECK(r.code == 0);
    CHECK_THAT(r.err, Contains("warning") && Contains(config) && Contains("2 particles outside the box") &&
                          Contains("line 2"));
  }
  fs::remove_all(dir);
}

TEST_CASE("a repulsion length too small for its derived range blames repulsion.length", "[input]") {
  for (const std::string length : {"1e-320", "1e-20"}) {
    INFO(length);
    const std::string msg = scene_error([&] { read_scene(kGoodScene, {"repulsion.length=" + length}); });
    CHECK_THAT(msg, Contains("repulsion.length = ") && Contains("(from override 'repulsion.length=" + length + "')"));
    CHECK_THAT(msg, !Contains("repulsion.range = 0.02"));
  }
}

TEST_CASE("a scan file given to check or run points to stribeck scan", "[input]") {
  const std::string scan = kSource + "/cases/scans/flow_curve_phi057_reduced.toml";
  CHECK_THAT(scene_error([&] { read_scene(scan); }), Contains("scan file") && Contains("stribeck scan " + scan));
  const auto r = run_stribeck({"check", scan});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("stribeck scan"));
}
