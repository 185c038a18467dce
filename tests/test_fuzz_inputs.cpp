// A deterministic mutation fuzz of every kind of input (docs/input-guarantees.md): the bundled scenes, the
// scan files, a configuration file and a checkpoint, each mutated a few hundred times with a fixed seed.
// Most mutants go through the readers in process — every one must give a valid result or the reader's own
// error with a message, never another exception; an accepted scene must hold no NaN or infinity and read
// back to itself; a damaged checkpoint must never be restored. A few dozen go through the binary, where
// `stribeck check` must exit 0 or 2 (never a signal, never a hang) and `run` must refuse a damaged
// checkpoint with exit 2. The same seed gives the same mutants, so a failure reproduces.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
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

namespace fs = std::filesystem;
using namespace stribeck;
using stribeck::testing::run_stribeck;
using stribeck::testing::slurp;

namespace {

const std::string kSource = STRIBECK_SOURCE_DIR;
constexpr std::uint64_t kSeed = 0x5717BECC;

// splitmix64: a tiny generator whose sequence is the same on every platform and standard library.
struct Random {
  std::uint64_t state;
  explicit Random(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::size_t(next() % n); }
};

// Text that readers have stumbled on: numbers at and past the limits of their types, non-finite values,
// control characters, TOML structure, other files and keys that change what else is read.
const std::vector<std::string> kTokens = {
    "0", "-1", "1e999", "-1e999", "1e-400", "4e-320", "nan", "inf", "-inf", "2.2250738585072014e-308",
    "123456789012345678901234567890", "9223372036854775807", "-9223372036854775808", "0x7fffffffffffffff",
    "0b11111111111111111111111111111111111111111111111111111111111111111", "1_000", "0.74", "0.75", "1e300",
    "\\u0000", "\\u0001", "\"", "'", "=", "[", "]", "[[", "{", "}", ",", ".", "\n", "#", "\"\"\"", "\\",
    "true", "[particles]", "[contact]", "[vdw]", "[repulsion]", "[[particles]]", "enabled = false",
    "configuration = \"start.txt\"", "configuration = \"/\"", "configuration = \"/dev/zero\"",
    "checkpoint = \"parent.bin\"", "checkpoint = \"/proc/self/mem\"", "base = \"x.toml\"", "count = 100000000",
    "box = 1e200", "box = [1, 1, 1]", "length = 1e-20", "kn = 1e308", "delta_c = 1e-300", "strain = 1e-300",
    std::string(300, 'x'), "1979-05-27T07:32:00Z"};

std::string mutate(std::string s, Random& r) {
  const int edits = 1 + int(r.below(3));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = r.below(s.size() + 1);
    switch (r.below(8)) {
      case 0:  // one bit
        if (!s.empty()) s[std::min(at, s.size() - 1)] ^= char(1u << r.below(8));
        break;
      case 1:  // one byte, any value
        if (!s.empty()) s[std::min(at, s.size() - 1)] = char(r.below(256));
        break;
      case 2:  // a span deleted
        s.erase(std::min(at, s.size()), 1 + r.below(16));
        break;
      case 3: {  // a span copied elsewhere
        const std::string span = s.substr(r.below(s.size() + 1), 1 + r.below(64));
        s.insert(r.below(s.size() + 1), span);
        break;
      }
      case 4:  // a token inserted
        s.insert(at, kTokens[r.below(kTokens.size())]);
        break;
      case 5: {  // a number replaced by a token
        const std::size_t digit = s.find_first_of("0123456789", at);
        if (digit == std::string::npos) break;
        const std::size_t end = s.find_first_not_of("0123456789.eE-+_", digit);
        s.replace(digit, (end == std::string::npos ? s.size() : end) - digit, kTokens[r.below(20)]);
        break;
      }
      case 6: {  // a line duplicated
        const std::size_t begin = s.rfind('\n', at == 0 ? 0 : at - 1);
        const std::size_t from = begin == std::string::npos ? 0 : begin + 1;
        const std::size_t end = s.find('\n', from);
        const std::string line = s.substr(from, end == std::string::npos ? std::string::npos : end - from + 1);
        s.insert(r.below(s.size() + 1), line);
        break;
      }
      default:  // cut short
        s.resize(at);
    }
  }
  return s;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stribeck_fuzz_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

bool holds_non_finite(const std::string& toml) {
  std::istringstream lines(toml);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos || line.find('"') != std::string::npos) continue;  // strings may say anything
    const std::string value = line.substr(eq + 3);
    if (value.find("nan") != std::string::npos || value.find("inf") != std::string::npos) return true;
  }
  return false;
}

// Tallies and the first few failures, each with the mutant kept on disk to reproduce it.
struct Findings {
  std::string directory;
  int mutants = 0, accepted = 0, refused = 0;
  std::vector<std::string> failures;
  double slowest = 0;

  void fail(const std::string& kind, const std::string& mutant, const std::string& what) {
    const std::string kept = directory + "/failure_" + std::to_string(failures.size()) + "_" + kind;
    write_file(kept, mutant);
    failures.push_back(kind + " mutant kept in " + kept + ": " + what);
  }
  // Runs one in-process read; `read` returns "" for an accepted input or why an accepted one is wrong.
  template <class Expected>
  void check(const std::string& kind, const std::string& mutant, const std::function<std::string()>& read) {
    ++mutants;
    const auto start = std::chrono::steady_clock::now();
    try {
      const std::string wrong = read();
      if (wrong.empty()) ++accepted;
      else fail(kind, mutant, "accepted but " + wrong);
    } catch (const Expected& e) {
      ++refused;
      if (std::string(e.what()).empty()) fail(kind, mutant, "refused without a message");
    } catch (const std::exception& e) {
      fail(kind, mutant, std::string("unexpected exception: ") + e.what());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    slowest = std::max(slowest, seconds);
    if (seconds > 2.0) fail(kind, mutant, "took " + std::to_string(seconds) + " s");
  }
};

std::vector<std::string> bundled_scenes() {
  std::vector<std::string> out;
  for (const std::string& dir : {kSource + "/cases", kSource + "/cases/paper"})
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".toml") out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A scene that names a configuration file and a checkpoint, so that mutants reach both readers.
std::string scene_naming_files() {
  return "[particles]\nbox = 15\nconfiguration = \"start.txt\"\ncheckpoint = \"parent.bin\"\n\n"
         "[flow]\nshear_rate = 1.0\nstrain = 0.5\nsteady_from = 0.1\n\n[repulsion]\nlength = 0.02\n\n"
         "[contact]\nkn = 1e4\nfriction = \"constant\"\nmu = 0.5\n\n[output]\ndirectory = \"out\"\n";
}

// The state of the restart test's 60 particles after 20 steps, as a checkpoint in `dir`.
void write_tiny_checkpoint(const std::string& dir) {
  const Scene scene = read_scene(kSource + "/tests/data/restart_scene.toml", {"output.directory=" + dir});
  Simulation sim(scene, initial_configuration(scene));
  for (int k = 0; k < 20; ++k) sim.step();
  write_checkpoint(scene, sim, ObservableRecorder(contact_section(scene)->asperity_height), Schedule{});
}

}  // namespace

TEST_CASE("mutated inputs give a valid result or a clear refusal, never a crash, a hang or a NaN", "[fuzz][input]") {
  const auto start = std::chrono::steady_clock::now();
  Random r(kSeed);
  Findings found;
  found.directory = fresh_directory("inputs");
  const std::string& dir = found.directory;
  const std::string configuration = slurp(kSource + "/tests/data/phi057_kn1e5_sheared.txt");
  write_file(dir + "/start.txt", configuration);
  write_tiny_checkpoint(dir);
  fs::rename(dir + "/checkpoint.bin", dir + "/parent.bin");
  const std::string checkpoint = slurp(dir + "/parent.bin");

  // Scenes: the bundled ones and one that names files, through read_scene as `check` reads them.
  std::vector<std::string> scenes;
  for (const std::string& path : bundled_scenes()) scenes.push_back(slurp(path));
  scenes.push_back(scene_naming_files());
  std::vector<std::string> kept_for_binary;
  for (std::size_t s = 0; s < scenes.size(); ++s)
    for (int k = 0; k < 150; ++k) {
      const std::string mutant = mutate(scenes[s], r);
      const std::string path = dir + "/scene.toml";
      write_file(path, mutant);
      found.check<SceneError>("scene", mutant, [&] {
        const Scene scene = read_scene(path);
        if (holds_non_finite(scene.resolved_toml)) return std::string("its resolved scene holds nan or inf");
        if (parse_scene(scene.resolved_toml, path).resolved_toml != scene.resolved_toml)
          return std::string("its resolved scene does not read back to itself");
        return std::string();
      });
      if (k % 50 == 7) kept_for_binary.push_back(mutant);
    }

  // Scan files, against the bundled scenes they name; points are resolved when there are few.
  std::vector<std::string> scans;
  for (const auto& entry : fs::directory_iterator(kSource + "/cases/scans"))
    if (entry.path().extension() == ".toml") scans.push_back(entry.path().string());
  std::sort(scans.begin(), scans.end());
  for (const std::string& path : scans) {
    const std::string text = slurp(path);
    for (int k = 0; k < 60; ++k) {
      const std::string mutant = mutate(text, r);
      found.check<ScanError>("scan", mutant, [&] {
        const ScanFile scan = parse_scan(mutant, path);
        if (scan.points.size() <= 12) validate_points(scan);
        return std::string();
      });
    }
  }

  // The configuration file: accepted mutants must be wrapped, finite and free of overlaps (checked here
  // pair by pair, independently of the reader's cell list).
  const Vec3 box(15, 15, 15);
  for (int k = 0; k < 300; ++k) {
    const std::string mutant = mutate(configuration, r);
    const std::string path = dir + "/configuration.txt";
    write_file(path, mutant);
    found.check<std::runtime_error>("configuration", mutant, [&] {
      const Configuration c = read_configuration_file(path, box);
      for (std::size_t i = 0; i < c.radii.size(); ++i) {
        const Vec3& x = c.positions[i];
        if (!(c.radii[i] > 0 && std::isfinite(c.radii[i]) && x.allFinite() && x.minCoeff() >= 0 &&
              (x.array() < box.array()).all()))
          return "particle " + std::to_string(i) + " is outside the box or not finite";
        for (std::size_t j = i + 1; j < c.radii.size(); ++j) {
          Vec3 d = c.positions[j] - x;
          for (int a = 0; a < 3; ++a) d[a] -= box[a] * std::round(d[a] / box[a]);
          if (d.norm() < c.radii[i] + c.radii[j])
            return "particles " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
        }
      }
      return std::string();
    });
  }

  // The checkpoint: a mutant that differs from the file written must never be restored.
  const Scene restart = read_scene(kSource + "/tests/data/restart_scene.toml", {"output.directory=" + dir});
  Simulation target(restart, initial_configuration(restart));
  ObservableRecorder recorder(contact_section(restart)->asperity_height);
  {
    write_file(dir + "/checkpoint.bin", checkpoint);  // the control: the file as written is restored
    Schedule schedule;
    CHECK(restore_checkpoint(restart, target, recorder, schedule));
  }
  for (int k = 0; k < 300; ++k) {
    const std::string mutant = mutate(checkpoint, r);
    if (mutant == checkpoint) continue;
    write_file(dir + "/checkpoint.bin", mutant);
    found.check<std::runtime_error>("checkpoint", mutant, [&] {
      Schedule schedule;
      return restore_checkpoint(restart, target, recorder, schedule) ? "a damaged checkpoint was restored"
                                                                     : "no checkpoint was found";
    });
  }
  fs::remove(dir + "/checkpoint.bin");

  // Archives with a valid checksum but lengths of any size: every read is bounded by the bytes left.
  for (int k = 0; k < 200; ++k) {
    const std::string path = dir + "/lengths.bin";
    {
      ArchiveWriter out(path);
      for (std::size_t n = r.below(6); n > 0; --n)
        out.put(std::int64_t(r.below(2) ? std::int64_t(r.next()) : std::int64_t(r.below(64))));
      out.commit();
    }
    found.check<ArchiveError>("lengths", slurp(path), [&] {
      ArchiveReader in(path);
      for (int read = 0; read < 4; ++read) switch (r.below(6)) {
          case 0: in.get_string(); break;
          case 1: in.get_doubles(); break;
          case 2: in.get_vec3s(); break;
          case 3: in.get_vector(); break;
          case 4: in.get_map(); break;
          default: in.get_vector_map();
        }
      return std::string();
    });
  }
  const double in_process = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Through the binary: `check` on some of the scene mutants, `run` on damaged checkpoints.
  int binary_runs = 0;
  for (const std::string& mutant : kept_for_binary) {
    const std::string path = dir + "/binary_scene.toml";
    write_file(path, mutant);
    const auto result = run_stribeck({"check", path}, 20);
    ++binary_runs;
    if (result.signalled || result.timed_out || (result.code != 0 && result.code != 2))
      found.fail("binary_scene", mutant, "stribeck check ended with " + std::to_string(result.code) +
                                             (result.timed_out ? " (timed out)" : "") + ": " + result.err);
    else if (result.code == 0 && holds_non_finite(result.out))
      found.fail("binary_scene", mutant, "stribeck check accepted nan or inf");
    else if (result.code == 2 && result.err.find("stribeck: ") != 0)
      found.fail("binary_scene", mutant, "exit 2 without a message: " + result.err);
  }
  const std::string restart_scene = kSource + "/tests/data/restart_scene.toml";
  for (int k = 0; k < 8; ++k) {
    const std::string run_dir = fresh_directory("damaged_run");
    write_tiny_checkpoint(run_dir);
    const std::string file = run_dir + "/checkpoint.bin";
    const std::string intact = slurp(file);
    std::string damaged = intact;
    while (damaged == intact) damaged = mutate(intact, r);
    write_file(file, damaged);
    const auto result = run_stribeck({"run", restart_scene, "--no-progress", "--set", "output.directory=" + run_dir}, 30);
    ++binary_runs;
    if (result.code != 2 || result.err.find(file) == std::string::npos)
      found.fail("binary_checkpoint", damaged, "stribeck run ended with " + std::to_string(result.code) + ": " + result.err);
    fs::remove_all(run_dir);
  }

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "fuzz: " << found.mutants << " mutants in process (" << found.accepted << " accepted, " << found.refused
            << " refused; slowest " << found.slowest << " s) in " << in_process << " s, " << binary_runs
            << " through the binary; " << seconds << " s in all\n";
  for (const std::string& f : found.failures) FAIL_CHECK(f);
  CHECK(found.failures.empty());
  CHECK(found.refused > found.mutants / 10);  // the mutations do reach the checks
  CHECK(found.accepted > found.mutants / 20);  // and do not only break the syntax
  if (found.failures.empty()) fs::remove_all(dir);
}
