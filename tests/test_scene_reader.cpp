// io/scene_reader: values, defaults, resolved-scene round trip, overrides, and one malformed scene per
// rule in tests/data/bad_scenes/ (each names the expected message in its first line).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "io/scene_reader.hpp"

namespace fs = std::filesystem;
using namespace stribeck;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string kData = std::string(STRIBECK_SOURCE_DIR) + "/tests/data";
const std::string kGood = kData + "/good_scene.toml";

// Field-by-field equality, so a round trip that loses or changes any value fails (exact, not approximate:
// the resolved scene is meant to be lossless).
auto tie(const ParticlesSection& s) {
  return std::tie(s.count, s.box, s.volume_fraction, s.radii, s.volume_shares, s.seed, s.min_gap, s.configuration,
                  s.checkpoint);
}
auto tie(const FlowSection& s) { return std::tie(s.shear_rate, s.strain, s.steady_from); }
auto tie(const TimeSection& s) {
  return std::tie(s.scheme, s.max_displacement, s.dt, s.retry_failed_steps, s.max_steps, s.sliding,
                  s.fixed_point_passes, s.newton_iterations, s.newton_tolerance, s.newton_geometry, s.newton_damping);
}
auto tie(const LubricationParameters& s) { return std::tie(s.regularization, s.cutoff); }
auto tie(const ExponentialRepulsionParameters& s) {
  return std::tie(s.force, s.length, s.onset, s.range, s.derjaguin);
}
auto tie(const VanDerWaalsParameters& s) { return std::tie(s.strength, s.epsilon, s.offset, s.range); }
auto tie(const AsperityContactParameters& s) {
  return std::tie(s.normal, s.kn, s.asperity_height, s.delta_c, s.kt, s.friction, s.mu, s.mu_min, s.mu_max,
                  s.log_a, s.log_b);
}
auto tie(const SolverSection& s) {
  return std::tie(s.backend, s.ordering, s.supernodal, s.threads, s.residual_limit);
}
auto tie(const NeighbourSection& s) { return std::tie(s.skin); }
auto tie(const OutputSection& s) { return std::tie(s.directory, s.sample_every, s.snapshot_every); }
auto tie(const StressSection& s) { return std::tie(s.einstein); }

template <class S>
bool same(const S& a, const S& b) {
  return tie(a) == tie(b);
}
// An interaction section of two scenes: both off, or both on with the same values.
template <class S>
bool same_section(const Scene& a, const Scene& b, const std::string& name) {
  const S* x = a.interactions.find<S>(name);
  const S* y = b.interactions.find<S>(name);
  return (x == nullptr) == (y == nullptr) && (!x || same(*x, *y));
}

void require_same_values(const Scene& a, const Scene& b) {
  CHECK(same(a.particles, b.particles));
  CHECK(same(a.flow, b.flow));
  CHECK(same(a.time, b.time));
  CHECK(same(a.neighbour, b.neighbour));
  CHECK(same(a.solver, b.solver));
  CHECK(same(a.output, b.output));
  CHECK(same(a.stress, b.stress));
  CHECK(same_section<LubricationParameters>(a, b, "lubrication"));
  CHECK(same_section<ExponentialRepulsionParameters>(a, b, "repulsion"));
  CHECK(same_section<ExponentialRepulsionParameters>(a, b, "nondlvo"));
  CHECK(same_section<VanDerWaalsParameters>(a, b, "vdw"));
  CHECK(same_section<AsperityContactParameters>(a, b, "contact"));
}

void require_round_trip(const Scene& scene) {
  INFO(scene.resolved_toml);
  const Scene again = parse_scene(scene.resolved_toml, "resolved.toml");
  CHECK(again.resolved_toml == scene.resolved_toml);
  require_same_values(scene, again);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e.what();
  }
  FAIL_CHECK("no SceneError thrown");
  return "";
}

}  // namespace

TEST_CASE("the good scene parses with the values it states", "[scene]") {
  const Scene s = read_scene(kGood);
  CHECK(s.source == kGood);

  CHECK(s.particles.count == 0);
  CHECK(s.particles.box == std::array<double, 3>{15, 15, 15});
  CHECK(s.particles.volume_fraction == 0.57);
  CHECK(s.particles.radii == std::vector<double>{1.0, 1.4});
  CHECK(s.particles.volume_shares == std::vector<double>{0.5, 0.5});
  CHECK(s.particles.seed == 42);
  CHECK(s.particles.configuration.empty());

  CHECK(s.flow.shear_rate == 0.05);
  CHECK(s.flow.strain == 4.0);
  CHECK(s.flow.steady_from == 1.5);

  CHECK(s.time.scheme == Scheme::implicit);
  CHECK(s.time.max_displacement == 2e-3);
  CHECK(s.time.dt == 0.0);
  CHECK(s.time.max_steps == 5000000);

  CHECK(s.solver.backend == SolverBackend::cholmod);
  CHECK(s.solver.ordering == Ordering::metis);
  CHECK_FALSE(s.solver.supernodal);
  CHECK(s.solver.threads == 2);
  CHECK(s.solver.residual_limit == 1e-8);

  CHECK(s.output.directory == "runs/good");
  CHECK(s.output.sample_every == 0.02);
  CHECK(s.output.snapshot_every == 0.5);

  REQUIRE(s.interactions.has("lubrication"));
  CHECK(s.interactions.find<LubricationParameters>("lubrication")->regularization == 1e-3);
  CHECK(s.interactions.find<LubricationParameters>("lubrication")->cutoff == 0.5);

  REQUIRE(s.interactions.has("repulsion"));
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("repulsion")->force == 1.0);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("repulsion")->length == 0.05);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("repulsion")->onset == 0.02);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("repulsion")->range == Approx(0.52));  // onset + 10 length
  CHECK_FALSE(s.interactions.find<ExponentialRepulsionParameters>("repulsion")->derjaguin);

  REQUIRE(s.interactions.has("nondlvo"));
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("nondlvo")->force == 20.0);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("nondlvo")->length == 1e-3);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("nondlvo")->onset == 0.01);
  CHECK(s.interactions.find<ExponentialRepulsionParameters>("nondlvo")->range == 0.02);

  REQUIRE(contact_section(s));
  CHECK(contact_section(s)->normal == NormalLaw::hertz);
  CHECK(contact_section(s)->kn == 2000.0);
  CHECK(contact_section(s)->delta_c == Approx(5e-4));
  CHECK(contact_section(s)->kt == 0.0);  // default: k_n / δ_c, computed by the contact law
  CHECK(contact_section(s)->friction == FrictionLaw::brizmer);
  CHECK(contact_section(s)->mu_min == 0.0);
  CHECK(contact_section(s)->mu_max == 0.8);
  CHECK(s.time.fixed_point_passes == 2);

  CHECK_FALSE(s.interactions.has("vdw"));  // named with enabled = false
}

TEST_CASE("the iterative solve's tolerance follows the step unless given, and the limit follows the tolerance",
          "[scene]") {
  const auto solver = [](const std::string& more) {
    return parse_scene("[particles]\ncount = 314\n" + more, "tolerances.toml").solver;
  };
  // The default step solves once per step: the looser tolerance (docs/performance.md §3.3).
  CHECK(solver("").rtol == kLinearisedStepRtol);
  CHECK(solver("").residual_limit == kLinearisedStepRtol);
  // Schemes that iterate on the solution keep the reference tolerance.
  for (const std::string time : {"newton_iterations = 2", "fixed_point_passes = 1", "sliding = \"implicit\"",
                                 "tolerance = 1e-3", "contact_step = \"consistent\"", "scheme = \"explicit\""}) {
    INFO(time);
    const SolverSection v = solver("[time]\n" + time + "\n");
    CHECK(v.rtol == kReferenceRtol);
    CHECK(v.residual_limit == kReferenceRtol);
  }
  // A given tolerance sets the limit (never below the reference); a given limit caps the tolerance.
  CHECK(solver("[solver]\nrtol = 1e-5\n").residual_limit == 1e-5);
  CHECK(solver("[solver]\nrtol = 1e-12\n").residual_limit == kReferenceRtol);
  CHECK(solver("[solver]\nresidual_limit = 1e-7\n").rtol == 1e-7);
  CHECK(solver("[solver]\nresidual_limit = 1e-7\n[time]\nnewton_iterations = 1\n").rtol == kReferenceRtol);
  // Both given, out of order: refused naming the key, as before.
  CHECK_THROWS_WITH(solver("[solver]\nrtol = 1e-5\nresidual_limit = 1e-6\n"),
                    Catch::Matchers::Contains("solver.rtol = 1e-05") &&
                        Catch::Matchers::Contains("must be <= solver.residual_limit (1e-06)"));
}

TEST_CASE("omitted sections and keys take the documented defaults", "[scene]") {
  const Scene s = parse_scene("[particles]\ncount = 314\n", "minimal.toml");
  Scene d;  // the struct defaults are the documented ones (docs/scenes.md), but for the tolerances set by the step
  d.solver.rtol = d.solver.residual_limit = kLinearisedStepRtol;
  CHECK(s.particles.count == 314);
  CHECK(s.particles.box == std::array<double, 3>{0, 0, 0});
  CHECK(same(s.flow, d.flow));
  CHECK(same(s.time, d.time));
  CHECK(same(s.neighbour, d.neighbour));
  CHECK(same(s.solver, d.solver));
  CHECK(same(s.output, d.output));
  CHECK(same(s.stress, d.stress));
  CHECK_FALSE(s.interactions.has("lubrication"));
  CHECK_FALSE(s.interactions.has("repulsion"));
  CHECK_FALSE(s.interactions.has("nondlvo"));
  CHECK_FALSE(s.interactions.has("vdw"));
  CHECK_FALSE(contact_section(s));

  SECTION("an empty interaction section enables it with its defaults") {
    const Scene e = parse_scene("[particles]\ncount = 314\n[lubrication]\n[repulsion]\n[nondlvo]\n[vdw]\n[contact]\n",
                                "empty_sections.toml");
    REQUIRE(e.interactions.has("lubrication"));
    CHECK(same(*e.interactions.find<LubricationParameters>("lubrication"), LubricationParameters{}));
    REQUIRE(e.interactions.has("repulsion"));
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("repulsion")->force == 1.0);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("repulsion")->length == 0.04);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("repulsion")->onset == 0.02);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("repulsion")->range == Approx(0.42));
    REQUIRE(e.interactions.has("nondlvo"));
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("nondlvo")->force == 10.0);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("nondlvo")->length == 1e-3);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("nondlvo")->onset == 0.01);
    CHECK(e.interactions.find<ExponentialRepulsionParameters>("nondlvo")->range == 0.02);
    REQUIRE(e.interactions.has("vdw"));
    CHECK(same(*e.interactions.find<VanDerWaalsParameters>("vdw"), VanDerWaalsParameters{}));
    REQUIRE(contact_section(e));
    CHECK(contact_section(e)->delta_c == Approx(0.05 * 0.01));
    CHECK(contact_section(e)->kt == 0.0);
    CHECK(contact_section(e)->friction == FrictionLaw::log_decay);
    CHECK(contact_section(e)->log_a == Approx(1.0 / 3.0));
  }

  SECTION("radii without volume_shares get equal shares") {
    const Scene e = parse_scene("[particles]\ncount = 30\nradii = [1, 1.2, 1.4]\n", "three.toml");
    REQUIRE(e.particles.volume_shares.size() == 3);
    CHECK(e.particles.volume_shares[0] == Approx(1.0 / 3.0));
  }

  SECTION("smooth spheres: delta_c given directly") {
    const Scene e = parse_scene("[particles]\ncount = 30\n[contact]\nasperity_height = 0\ndelta_c = 1e-4\n", "smooth.toml");
    REQUIRE(contact_section(e));
    CHECK(contact_section(e)->asperity_height == 0.0);
    CHECK(contact_section(e)->delta_c == 1e-4);
  }
}

TEST_CASE("the resolved scene reads back to the identical scene", "[scene]") {
  SECTION("good scene") {
    const Scene s = read_scene(kGood);
    CHECK_THAT(s.resolved_toml, Contains("[contact]") && Contains("kt = 4000000.0") &&
                                    Contains("box = [15.0, 15.0, 15.0]") && Contains("ordering = \"metis\""));
    CHECK_THAT(s.resolved_toml, !Contains("[vdw]") && !Contains("enabled"));
    require_round_trip(s);
  }
  SECTION("defaults only") { require_round_trip(parse_scene("[particles]\ncount = 314\n", "minimal.toml")); }
  SECTION("every interaction, awkward values") {
    const Scene s = parse_scene(
        "[particles]\nbox = [12.5, 13, 0.1]\nradii = [1, 1.2, 1.4]\nvolume_shares = [0.2, 0.3, 0.5]\n"
        "configuration = \"start.xyz\"\nseed = 0\n"
        "[flow]\nshear_rate = 0.1\nstrain = 3.3\nsteady_from = 0.7\n"
        "[time]\nscheme = \"explicit\"\ndt = 1e-7\n"
        "[output]\ndirectory = \"runs/with \\\"quotes\\\"\\tand tab\"\n"
        "[lubrication]\n[repulsion]\nderjaguin = true\nrange = 0.3\n[nondlvo]\n[vdw]\noffset = 0\n"
        "[contact]\nnormal = \"linear\"\nkt = 123.456\nlog_b = -0.123456789012345\nmu_min = 0.1\n",
        "cases/awkward.toml");
    CHECK(s.particles.configuration == (fs::absolute("cases") / "start.xyz").lexically_normal().string());
    CHECK(s.output.directory == "runs/with \"quotes\"\tand tab");
    REQUIRE(contact_section(s));
    CHECK(contact_section(s)->kt == 123.456);
    require_round_trip(s);
  }
}

TEST_CASE("overrides change values and enable sections", "[scene]") {
  SECTION("values of every type, bare and quoted strings") {
    const Scene s = read_scene(kGood, {"flow.shear_rate=2.5", "solver.ordering=amd", "time.scheme=\"explicit\"",
                                       "solver.threads = 1", "stress.einstein=true", "output.directory=runs/x y",
                                       "particles.radii=[1, 2]", "flow.shear_rate=3"});
    CHECK(s.flow.shear_rate == 3.0);  // the later override wins
    CHECK(s.solver.ordering == Ordering::amd);
    CHECK(s.time.scheme == Scheme::explicit_);
    CHECK(s.solver.threads == 1);
    CHECK(s.stress.einstein);
    CHECK(s.output.directory == "runs/x y");
    CHECK(s.particles.radii == std::vector<double>{1, 2});
    require_round_trip(s);
  }
  SECTION("a string key takes the text verbatim even when it looks like a number") {
    const Scene s = read_scene(kGood, {"output.directory=2024"});
    CHECK(s.output.directory == "2024");
  }
  SECTION("box as a number or an array") {
    const Scene cubic = parse_scene("[particles]\ncount = 314\n", "x.toml", {"particles.count=0", "particles.box=15"});
    CHECK(cubic.particles.box == std::array<double, 3>{15, 15, 15});
    const Scene b = read_scene(kGood, {"particles.box=[15,15,20]"});
    CHECK(b.particles.box == std::array<double, 3>{15, 15, 20});
  }
  SECTION("naming a key enables an interaction; enabled=false disables one") {
    const Scene s = read_scene(kGood, {"vdw.enabled=true", "contact.enabled=false"});
    REQUIRE(s.interactions.has("vdw"));
    CHECK(s.interactions.find<VanDerWaalsParameters>("vdw")->strength == 2e-3);
    CHECK_FALSE(contact_section(s));
    const Scene m = parse_scene("[particles]\ncount = 314\n", "x.toml", {"nondlvo.force=5"});
    REQUIRE(m.interactions.has("nondlvo"));
    CHECK(m.interactions.find<ExponentialRepulsionParameters>("nondlvo")->force == 5.0);
    CHECK(m.interactions.find<ExponentialRepulsionParameters>("nondlvo")->range == 0.02);
  }
  SECTION("an override value is validated like a file value") {
    const std::string msg = message_of([] { read_scene(kGood, {"flow.shear_rate=-1"}); });
    CHECK_THAT(msg, Contains("good_scene.toml") && Contains("flow.shear_rate = -1") &&
                        Contains("override 'flow.shear_rate=-1'") && Contains("must be > 0"));
    const std::string bad_choice = message_of([] { read_scene(kGood, {"solver.ordering=colamd"}); });
    CHECK_THAT(bad_choice, Contains("solver.ordering = \"colamd\"") && Contains("\"amd\", \"metis\""));
    const std::string bad_geometry = message_of([] { read_scene(kGood, {"time.newton_geometry=curved"}); });
    CHECK_THAT(bad_geometry, Contains("time.newton_geometry = \"curved\"") && Contains("\"linear\", \"exact\""));
    const std::string bad_damping = message_of([] { read_scene(kGood, {"time.newton_damping=armijo"}); });
    CHECK_THAT(bad_damping, Contains("time.newton_damping = \"armijo\"") && Contains("\"halving\", \"line_search\""));
  }
}

TEST_CASE("a step setting written under [contact], where it used to be, is refused naming its key in [time]", "[scene]") {
  for (const auto& [old_key, new_key] : std::vector<std::pair<std::string, std::string>>{
           {"contact.newton_iterations", "time.newton_iterations"},
           {"contact.fixed_point_passes", "time.fixed_point_passes"},
           {"contact.sliding", "time.sliding"},
           {"contact.step", "time.contact_step"},
           {"contact.consistent_jacobian", "time.consistent_jacobian"}}) {
    INFO(old_key);
    const std::string from_override = message_of([&] { read_scene(kGood, {old_key + "=2"}); });
    CHECK_THAT(from_override, Contains(old_key) && Contains("write it as " + new_key) && Contains("override"));
    const std::string key = old_key.substr(old_key.find('.') + 1);
    const std::string from_file = message_of([&] {
      parse_scene("[particles]\ncount = 10\n[contact]\n" + key + " = 1\n", "old.toml");
    });
    CHECK_THAT(from_file, Contains("old.toml") && Contains(old_key) && Contains(new_key));
  }
}

TEST_CASE("malformed overrides are rejected, naming the override", "[scene]") {
  struct Case {
    std::string override_text, expect;
  };
  const std::vector<Case> cases = {
      {"flow.shear_rate", "override 'flow.shear_rate': expected section.key=value"},
      {"shear_rate=1", "override 'shear_rate=1': expected section.key=value"},
      {"flow.shear.rate=1", "override 'flow.shear.rate=1': expected section.key=value"},
      {".shear_rate=1", "override '.shear_rate=1': expected section.key=value"},
      {"solver.foo=1", "unknown key solver.foo (from override 'solver.foo=1'); allowed keys of [solver]: backend"},
      {"flows.shear_rate=1", "unknown section [flows] (from override 'flows.shear_rate=1')"},
      {"flow.enabled=false", "unknown key flow.enabled"},
  };
  for (const auto& c : cases) {
    INFO(c.override_text);
    const std::string msg = message_of([&] { read_scene(kGood, {c.override_text}); });
    CHECK_THAT(msg, Contains(c.expect) && Contains("good_scene.toml"));
  }
}

TEST_CASE("a missing scene file is reported", "[scene]") {
  const std::string missing = kData + "/no_such_scene.toml";
  CHECK_THAT(message_of([&] { read_scene(missing); }), Contains("cannot open scene file '" + missing + "'"));
  CHECK_THAT(message_of([&] { read_scene(kData); }), Contains("cannot open scene file"));
}

TEST_CASE("syntax errors carry toml11's line information", "[scene]") {
  const std::string msg = message_of([] { parse_scene("[flow]\nshear_rate = 1\nstrain = = 2\n", "cases/x.toml"); });
  CHECK_THAT(msg, StartsWith("cases/x.toml: TOML syntax error") && Contains(" 3 | strain = = 2"));
}

TEST_CASE("every malformed scene is rejected with its expected message", "[scene]") {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kData + "/bad_scenes"))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 12);

  for (const auto& file : files) {
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    INFO(file.filename().string());
    REQUIRE(first.rfind(tag, 0) == 0);
    const std::string expect = first.substr(tag.size());
    const std::string msg = message_of([&] { read_scene(file.string()); });
    CHECK_THAT(msg, Contains(expect) && Contains(file.filename().string()));
  }
}

TEST_CASE("a run shortened below the default averaging start averages over its second half", "[scene]") {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("stribeck_short_" + std::to_string(getpid()) + ".toml")).string();
  std::ofstream(path) << "[particles]\ncount = 20\nvolume_fraction = 0.3\n[flow]\nshear_rate = 1.0\n";
  // Unset, the default start (1) follows a strain below it; given, it is the user's and is checked.
  CHECK(read_scene(path, {"flow.strain=0.05"}).flow.steady_from == 0.025);
  CHECK(read_scene(path, {"flow.strain=3"}).flow.steady_from == 1.0);
  CHECK_THROWS_WITH(read_scene(path, {"flow.strain=0.05", "flow.steady_from=1"}),
                    Catch::Contains("steady_from") && Catch::Contains("< flow.strain"));
  std::filesystem::remove(path);
}
