// Configurations in other codes' formats (io/configuration_formats.hpp, `stribeck convert`): round trips of
// Stribeck's and LF-DEM's files, the frame mapping, the Lees–Edwards offset, the LAMMPS export, bad input, and a
// run started from a converted sheared state at a non-integer strain.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "binary_runner.hpp"
#include "geometry/lees_edwards_box.hpp"
#include "io/configuration_file.hpp"
#include "io/configuration_formats.hpp"
#include "io/h5md_reader.hpp"

using namespace stribeck;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using stribeck::testing::run_stribeck;

namespace {

std::string fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stribeck-formats-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three spheres in a non-cubic box, one of them near the y boundary, with an offset that is not a whole period.
Configuration sample_configuration() {
  Configuration c;
  c.box = Vec3(10.5, 12.25, 9.0);
  c.positions = {Vec3(1.0 / 3.0, 0.1, 2.0), Vec3(5.123456789012345, 6.5, 4.25), Vec3(9.9, 12.2, 8.75)};
  c.radii = {1.0, 1.4, 1.0};
  c.lees_edwards_offset = 3.141592653589793;
  c.strain = 0.37;
  return c;
}

void require_same(const Configuration& a, const Configuration& b) {
  CHECK((a.box.array() == b.box.array()).all());
  REQUIRE(a.radii.size() == b.radii.size());
  for (std::size_t i = 0; i < a.radii.size(); ++i) {
    INFO("particle " << i);
    CHECK((a.positions[i].array() == b.positions[i].array()).all());
    CHECK(a.radii[i] == b.radii[i]);
  }
  CHECK(a.lees_edwards_offset == b.lees_edwards_offset);
  CHECK(a.strain == b.strain);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

const std::string kLfdemHeader = "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy\n";

}  // namespace

TEST_CASE("Stribeck's configuration file keeps box, offset and strain, bit for bit", "[config]") {
  const std::string dir = fresh_directory("stribeck");
  const Configuration c = sample_configuration();
  write_configuration_file(dir + "/c.txt", c);
  const std::string text = read_text(dir + "/c.txt");
  CHECK_THAT(text, Contains("# box = 10.5 12.25 9\n") && Contains("# lees_edwards_offset = 3.1415926535897931\n") &&
                       Contains("# strain = 0.37\n"));
  require_same(read_configuration_file(dir + "/c.txt", Vec3(0, 0, 0)), c);
  require_same(read_configuration_file(dir + "/c.txt", c.box), c);
  SECTION("a box that differs from the file's is refused") {
    CHECK_THAT(error_of([&] { read_configuration_file(dir + "/c.txt", Vec3(10, 10, 10)); }),
               Contains(dir + "/c.txt") && Contains("differs from particles.box"));
  }
  SECTION("an old file without the header reads with offset 0") {
    write_text(dir + "/old.txt", "# x y z radius; box 10 10 10\n1 1 1 1\n5 5 5 1.4\n");
    const Configuration old = read_configuration_file(dir + "/old.txt", Vec3(10, 10, 10));
    CHECK(old.lees_edwards_offset == 0);
    CHECK(old.strain == 0);
    CHECK_THAT(error_of([&] { read_configuration_file(dir + "/old.txt", Vec3(0, 0, 0)); }), Contains("no \"# box"));
  }
  SECTION("a malformed header names its line") {
    write_text(dir + "/bad.txt", "# box = 10 10\n1 1 1 1\n");
    CHECK_THAT(error_of([&] { read_configuration_file(dir + "/bad.txt", Vec3(0, 0, 0)); }),
               Contains(dir + "/bad.txt:1") && Contains("three positive numbers"));
    write_text(dir + "/bad.txt", "# box = 10 10 10\n# lees_edwards_offset = nan\n1 1 1 1\n");
    CHECK_THAT(error_of([&] { read_configuration_file(dir + "/bad.txt", Vec3(0, 0, 0)); }),
               Contains(dir + "/bad.txt:2") && Contains("one finite number"));
  }
  SECTION("overlaps are judged across the sheared boundary") {
    // Two spheres touching only through the image shifted by the offset: 0.5 apart in x across y.
    write_text(dir + "/sheared.txt", "# box = 10 10 10\n# lees_edwards_offset = 3\n2.0 9.9 5 1\n9.0 0.1 5 1\n");
    CHECK_THAT(error_of([&] { read_configuration_file(dir + "/sheared.txt", Vec3(0, 0, 0)); }),
               Contains("lines 3 and 4") && Contains("overlap"));
    write_text(dir + "/sheared.txt", "# box = 10 10 10\n# lees_edwards_offset = 0\n2.0 9.9 5 1\n9.0 0.1 5 1\n");
    CHECK_NOTHROW(read_configuration_file(dir + "/sheared.txt", Vec3(0, 0, 0)));
  }
  fs::remove_all(dir);
}

TEST_CASE("LF-DEM's configuration maps onto Stribeck's frame and back", "[config]") {
  const std::string dir = fresh_directory("lfdem");
  SECTION("round trip, bit for bit") {
    const Configuration c = sample_configuration();
    write_lfdem_configuration(dir + "/c.dat", c);
    require_same(read_lfdem_configuration(dir + "/c.dat"), c);
    // LF-DEM's frame in the file: box (lx, ly, lz) = (L_x, L_z, L_y), the first particle (x, z, y).
    std::istringstream lines(read_text(dir + "/c.dat"));
    std::string names, values, first;
    std::getline(lines, names);
    std::getline(lines, values);
    std::getline(lines, first);
    CHECK(names == "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy strain");
    CHECK_THAT(values, Contains("# 2 1 ") && Contains(" 10.5 9 12.25 ") && Contains(" 3.1415926535897931 0 0.37"));
    CHECK(first == "0.33333333333333331 2 0.10000000000000001 1");
  }
  SECTION("a known particle and a pair across the sheared boundary land where LF-DEM has them") {
    // LF-DEM: flow x, vorticity y, gradient z; lz = 14, dispx = 2.5. The pair B - A = (-2.4, 0, -13.8) is, by
    // LF-DEM's rule (z < -lz/2: z += lz, x += dispx), the separation (0.1, 0, 0.2).
    write_text(dir + "/k.dat", kLfdemHeader + "# 2 0 0.001 10 12 14 0.001 0 2.5 0\n4.0 5.0 13.9 0.05\n1.6 5.0 0.1 0.05\n");
    const Configuration c = read_lfdem_configuration(dir + "/k.dat");
    CHECK((c.box.array() == Vec3(10, 14, 12).array()).all());
    CHECK((c.positions[0].array() == Vec3(4.0, 13.9, 5.0).array()).all());
    CHECK(c.lees_edwards_offset == 2.5);
    LeesEdwardsBox box(c.box);
    box.set_offset(c.lees_edwards_offset);
    const MinimumImage m = box.separation(c.positions[0], c.positions[1]);
    CHECK(m.d.x() == Approx(0.1).margin(1e-12));
    CHECK(m.d.y() == Approx(0.2).margin(1e-12));
    CHECK(m.d.z() == Approx(0.0).margin(1e-12));
    CHECK(m.shift == 1);
  }
  SECTION("what Stribeck cannot represent is refused, naming the file and line") {
    write_text(dir + "/b.dat", kLfdemHeader + "# 1 0 0.001 10 12 14 0.001 0 2.5 1.5\n1 1 1 1\n");
    CHECK_THAT(error_of([&] { read_lfdem_configuration(dir + "/b.dat"); }), Contains(dir + "/b.dat:2") && Contains("dispy"));
    write_text(dir + "/b.dat", kLfdemHeader + "# 1 0 0.001 10 0 14 0.001 0 0 0\n1 1 1 1\n");
    CHECK_THAT(error_of([&] { read_lfdem_configuration(dir + "/b.dat"); }), Contains("two-dimensional"));
    write_text(dir + "/b.dat", "# np1 np2 vf ly lz\n# 1 0 0.1 12 14\n1 1 1 1\n");
    CHECK_THAT(error_of([&] { read_lfdem_configuration(dir + "/b.dat"); }), Contains(dir + "/b.dat:1") && Contains("no lx"));
    write_text(dir + "/b.dat", kLfdemHeader + "# 1 0 0.001 10 12 14 0.001 0 0 0\n1 1 1 1 7\n");
    CHECK_THAT(error_of([&] { read_lfdem_configuration(dir + "/b.dat"); }),
               Contains(dir + "/b.dat:3") && Contains("four numbers"));
  }
  fs::remove_all(dir);
}

TEST_CASE("the LAMMPS data file holds the offset as the tilt of a triclinic box", "[config]") {
  const std::string dir = fresh_directory("lammps");
  Configuration c = sample_configuration();
  write_lammps_data(dir + "/c.data", c);
  const std::string text = read_text(dir + "/c.data");
  // Δ = 3.14 < L_x/2 stays; each x is moved into the tilted cell [xy y/L_y, xy y/L_y + L_x).
  CHECK_THAT(text, Contains("3 atoms\n2 atom types\n") && Contains("0 10.5 xlo xhi\n") &&
                       Contains("3.1415926535897931 0 0 xy xz yz\n") && Contains("Atoms # sphere\n\n") &&
                       Contains("\n2 2 2.7999999999999998 1 5.1234567890123452 6.5 4.25\n"));
  // The third particle, y = 12.2 near the top, sits left of its cell's start 3.1416·12.2/12.25 = 3.129: x = 9.9 fits.
  CHECK_THAT(text, Contains("\n3 1 2 1 9.9000000000000004 12.199999999999999 8.75\n"));
  // The first, y = 0.1, cell from 0.0256: x = 1/3 stays.
  CHECK_THAT(text, Contains("\n1 1 2 1 0.33333333333333331 0.10000000000000001 2\n"));
  c.lees_edwards_offset = 8.0;  // > L_x/2: written as 8 - 10.5
  write_lammps_data(dir + "/d.data", c);
  CHECK_THAT(read_text(dir + "/d.data"), Contains("-2.5 0 0 xy xz yz\n"));
  fs::remove_all(dir);
}

TEST_CASE("stribeck convert: formats from names or flags, bad input refused with nothing written", "[config]") {
  const std::string dir = fresh_directory("convert");
  write_configuration_file(dir + "/c.txt", sample_configuration());
  auto r = run_stribeck({"convert", dir + "/c.txt", dir + "/c.dat"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("3 particles") && Contains("(lfdem, from stribeck)"));
  r = run_stribeck({"convert", dir + "/c.dat", dir + "/back.conf", "--to", "stribeck"});
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("particles.box = [10.5, 12.25, 9.0]"));
  require_same(read_configuration_file(dir + "/back.conf", Vec3(0, 0, 0)), sample_configuration());
  SECTION("an existing output is kept unless --force") {
    r = run_stribeck({"convert", dir + "/c.txt", dir + "/c.dat"});
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(dir + "/c.dat") && Contains("--force"));
    CHECK(run_stribeck({"convert", dir + "/c.txt", dir + "/c.dat", "--force"}).code == 0);
  }
  SECTION("bad input: exit 2, the file named, no output") {
    write_text(dir + "/bad.dat", kLfdemHeader + "# 1 0 0.001 10 12 14 0.001 0 0 3\n1 1 1 1\n");
    r = run_stribeck({"convert", dir + "/bad.dat", dir + "/out.txt"});
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(dir + "/bad.dat:2") && Contains("dispy"));
    r = run_stribeck({"convert", dir + "/c.txt", dir + "/out.xyz"});
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("out.xyz") && Contains("--to"));
    r = run_stribeck({"convert", dir + "/c.data", dir + "/out.txt", "--from", "lammps"});
    CHECK(r.code == 2);
    r = run_stribeck({"convert", dir + "/c.txt", dir + "/out.txt", "--to", "gsd"});
    CHECK(r.code == 2);
    for (const auto& entry : fs::directory_iterator(dir))
      CHECK(entry.path().filename().string().rfind("out", 0) != 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("a run starts from a converted sheared state at a non-integer strain with its offset", "[config][run]") {
  const std::string dir = fresh_directory("restart");
  // Lubrication alone at a fixed step: the motion is a function of the positions and the offset only, so a run
  // from the converted file and one branched from the checkpoint must move alike.
  write_text(dir + "/scene.toml",
             "[particles]\ncount = 40\nvolume_fraction = 0.4\nseed = 5\n[flow]\nshear_rate = 1.0\nstrain = 0.37\n"
             "steady_from = 0\n[time]\nmax_displacement = 0.01\n[lubrication]\n[output]\nsnapshot_every = 0.1\n");
  auto r = run_stribeck({"run", dir + "/scene.toml", "--no-progress", "--set", "output.directory=" + dir + "/a"}, 300);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const LastFrame a = read_last_frame(dir + "/a/results.h5");
  REQUIRE(a.frame.strain >= 0.37);
  REQUIRE(a.frame.offset > 0.01 * a.box.x());  // a sheared state: the offset is not a whole period
  REQUIRE(a.frame.offset < 0.99 * a.box.x());
  // results.h5 -> LF-DEM -> Stribeck, every value kept.
  REQUIRE(run_stribeck({"convert", dir + "/a/results.h5", dir + "/a.dat"}).code == 0);
  REQUIRE(run_stribeck({"convert", dir + "/a.dat", dir + "/a.txt"}).code == 0);
  const Configuration converted = read_configuration_file(dir + "/a.txt", Vec3(0, 0, 0));
  CHECK(converted.lees_edwards_offset == a.frame.offset);
  CHECK(converted.strain == a.frame.strain);
  for (std::size_t i = 0; i < a.radii.size(); ++i) CHECK((converted.positions[i].array() == a.frame.x[i].array()).all());

  std::ostringstream box_text;
  box_text.precision(17);
  box_text << "particles.box=[" << a.box.x() << "," << a.box.y() << "," << a.box.z() << "]";
  const std::string box = box_text.str();
  const std::vector<std::string> common = {"--no-progress", "--set", "flow.strain=0.02", "--set", "time.dt=1e-3",
                                           "--set", "solver.reuse_factor_iterations=0"};
  auto run_from = [&](const std::string& name, std::vector<std::string> settings) {
    std::vector<std::string> args = {"run", dir + "/scene.toml", "--set", "output.directory=" + dir + "/" + name};
    args.insert(args.end(), common.begin(), common.end());
    for (const auto& s : settings) {
      args.push_back("--set");
      args.push_back(s);
    }
    return run_stribeck(args, 300);
  };
  // The box in the file is the run's to the last bit; the scene's must agree with it to 1e-12.
  r = run_from("b", {"particles.count=0", box, "particles.configuration=" + dir + "/a.txt"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run_from("c", {"particles.checkpoint=" + dir + "/a/checkpoint.bin"});
  REQUIRE(r.code == 0);
  const LastFrame b = read_last_frame(dir + "/b/results.h5"), c = read_last_frame(dir + "/c/results.h5");
  const auto b_first = read_position_frames(dir + "/b/results.h5", 1);
  CHECK(b_first[0].offset == a.frame.offset);
  REQUIRE(b.frame.step == c.frame.step);
  CHECK(b.frame.offset == Approx(c.frame.offset).margin(1e-12));
  double largest = 0;
  for (std::size_t i = 0; i < b.frame.x.size(); ++i) largest = std::max(largest, (b.frame.x[i] - c.frame.x[i]).norm());
  CHECK(largest < 1e-9);

  // The same file at offset 0 is another state: refused (images overlap) or moving differently.
  std::string text = read_text(dir + "/a.txt");
  const auto at = text.find("# lees_edwards_offset = ");
  text.replace(at, text.find('\n', at) - at, "# lees_edwards_offset = 0");
  write_text(dir + "/zero.txt", text);
  r = run_from("d", {"particles.count=0", box, "particles.configuration=" + dir + "/zero.txt"});
  if (r.code == 0) {
    const LastFrame d = read_last_frame(dir + "/d/results.h5");
    double moved = 0;
    for (std::size_t i = 0; i < d.frame.x.size(); ++i) moved = std::max(moved, (d.frame.x[i] - c.frame.x[i]).norm());
    CHECK(moved > 1e-6);
  } else {
    CHECK(r.code == 2);
  }
  fs::remove_all(dir);
}
