// Scene rules that matter when comparing with other codes: what `check` shows with a configuration file, the
// averaging window of a shortened run, and when contact.delta_c must be given.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "binary_runner.hpp"
#include "io/configuration_file.hpp"
#include "io/scene_reader.hpp"
#include "physics/asperity_contact.hpp"

namespace fs = std::filesystem;
using namespace stribeck;
using Catch::Matchers::Contains;

namespace {

const std::string kDefaultScene = std::string(STRIBECK_SOURCE_DIR) + "/cases/default.toml";

std::string fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stribeck-compat-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "test.toml", overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

const AsperityContactParameters& contact(const Scene& s) {
  return *s.interactions.find<AsperityContactParameters>("contact");
}

}  // namespace

TEST_CASE("check shows the volume fraction of a configuration file, not the unused key", "[scene][config]") {
  const std::string dir = fresh_directory("check_phi");
  Configuration c;
  c.box = Vec3(10, 10, 10);
  c.positions = {Vec3(1, 1, 1), Vec3(5, 5, 5)};
  c.radii = {1.0, 1.4};
  write_configuration_file(dir + "/start.txt", c);
  const double phi = volume_fraction(c);
  write_text(dir + "/scene.toml", "[particles]\nbox = 10\nconfiguration = \"start.txt\"\n");
  const Scene scene = read_scene(dir + "/scene.toml");
  CHECK(scene.particles.configuration_volume_fraction == Approx(phi).epsilon(1e-15));
  CHECK_THAT(scene.resolved_toml, Contains("volume_fraction = 0.5  # not used: particles.configuration sets phi"));
  // The resolved scene reads back to itself.
  write_text(dir + "/resolved.toml", scene.resolved_toml);
  CHECK(read_scene(dir + "/resolved.toml").resolved_toml == scene.resolved_toml);
  // Without the file read (parse_scene), the line still says the key does not apply.
  CHECK_THAT(parse_scene("[particles]\nbox = 10\nconfiguration = \"start.txt\"\n", dir + "/x.toml").resolved_toml,
             Contains("# not used: particles.configuration sets phi"));
  const auto r = stribeck::testing::run_stribeck({"check", dir + "/scene.toml"});
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("# the particles of particles.configuration fill phi = 0.0"));
  fs::remove_all(dir);
}

TEST_CASE("a shortened strain takes the file's averaging window along as a fraction of the run", "[scene][run]") {
  // cases/default.toml: strain = 3, steady_from = 1.
  SECTION("--set flow.strain=0.05 averages over the last two thirds") {
    const Scene s = read_scene(kDefaultScene, {"flow.strain=0.05"});
    CHECK(s.flow.strain == 0.05);
    CHECK(s.flow.steady_from == Approx(0.05 / 3).epsilon(1e-15));
    CHECK_THAT(s.resolved_toml, Contains("steady_from = 0.01666"));
  }
  SECTION("a shortened run whose window still fits keeps it") {
    CHECK(read_scene(kDefaultScene, {"flow.strain=2"}).flow.steady_from == 1.0);
  }
  SECTION("the file alone is unchanged, and so is a steady_from given on the command line") {
    CHECK(read_scene(kDefaultScene).flow.steady_from == 1.0);
    CHECK_THROWS_WITH(read_scene(kDefaultScene, {"flow.strain=0.05", "flow.steady_from=1"}),
                      Contains("flow.steady_from = 1.0 (from override 'flow.steady_from=1')") &&
                          Contains("must be >= 0 and < flow.strain (0.05)"));
  }
  SECTION("a file whose own window is past its strain is still refused") {
    CHECK_THAT(scene_error("[particles]\ncount = 10\n[flow]\nstrain = 2\nsteady_from = 2\n", {"flow.strain=1"}),
               Contains("flow.steady_from = 2.0: must be >= 0 and < flow.strain (1)"));
  }
  SECTION("the file's strain taken from the default when the file gives none") {
    const Scene s = parse_scene("[particles]\ncount = 10\n[flow]\nsteady_from = 1.5\n", "t.toml", {"flow.strain=1"});
    CHECK(s.flow.steady_from == Approx(0.75).epsilon(1e-15));  // 1.5 of the default 2
  }
}

TEST_CASE("contact.delta_c is demanded for smooth spheres only where a law uses it", "[scene][contact]") {
  const std::string base = "[particles]\ncount = 10\n[contact]\nasperity_height = 0\n";
  SECTION("the linear law with kt and a friction law without X needs none") {
    for (const char* friction : {"none", "constant", "exponential"}) {
      const Scene s = parse_scene(base + "normal = \"linear\"\nkt = 50\nfriction = \"" + friction + "\"\n", "t.toml");
      CHECK(contact(s).delta_c == 0);
      CHECK(contact(s).spring_stiffness() == 50);
      CHECK_THAT(s.resolved_toml, Contains("delta_c = 0.0"));
      CHECK(parse_scene(s.resolved_toml, "resolved.toml").resolved_toml == s.resolved_toml);
    }
  }
  SECTION("the Hertz law, the default kt and the X laws need it, and the message states the rule") {
    for (const std::string& extra : {std::string("normal = \"hertz\"\nkt = 50\nfriction = \"none\"\n"),
                                     std::string("normal = \"linear\"\nfriction = \"none\"\n"),
                                     std::string("normal = \"linear\"\nkt = 50\nfriction = \"log_decay\"\n"),
                                     std::string("normal = \"linear\"\nkt = 50\nfriction = \"brizmer\"\n")}) {
      INFO(extra);
      const std::string e = scene_error(base + extra);
      CHECK_THAT(e, Contains("test.toml") && Contains("contact.delta_c") &&
                        Contains("unless normal = \"linear\", kt > 0 is given and friction is \"none\", "
                                 "\"constant\" or \"exponential\""));
      CHECK_THAT(scene_error(base + extra + "delta_c = 0\n"), Contains("contact.delta_c = 0.0: contact.delta_c is used by"));
    }
  }
  SECTION("given, it is kept") {
    CHECK(contact(parse_scene(base + "delta_c = 1e-4\n", "t.toml")).delta_c == 1e-4);
  }
}
