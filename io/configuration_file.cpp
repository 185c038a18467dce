#include "io/configuration_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "geometry/lees_edwards_box.hpp"

namespace stribeck {

namespace {

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

bool is_ignored(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

// Exactly four finite numbers; the classic locale keeps '.' the decimal point whatever the user's locale.
bool parse_particle(const std::string& line, Vec3& x, double& radius) {
  std::istringstream in(line);
  in.imbue(std::locale::classic());
  double v[4];
  for (double& value : v)
    if (!(in >> value) || !std::isfinite(value)) return false;
  std::string rest;
  if (in >> rest) return false;
  x = Vec3(v[0], v[1], v[2]);
  radius = v[3];
  return true;
}

}  // namespace

Configuration read_configuration_file(const std::string& path, const Vec3& box) {
  if (!(box.minCoeff() > 0.0 && box.allFinite()))
    throw std::runtime_error(path + ": the box sides must be positive to read a configuration");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open configuration file");

  const LeesEdwardsBox periodic(box);
  Configuration config;
  config.box = box;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (is_ignored(line)) continue;
    Vec3 x;
    double radius;
    if (!parse_particle(line, x, radius))
      fail_at(path, number, "expected four numbers \"x y z radius\", got \"" + line + "\"");
    if (!(radius > 0.0)) fail_at(path, number, "radius must be positive, got \"" + line + "\"");
    config.positions.push_back(periodic.wrap(x));
    config.radii.push_back(radius);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (config.radii.empty()) throw std::runtime_error(path + ": no particles in configuration file");
  return config;
}

void write_configuration_file(const std::string& path, const Configuration& config) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write configuration file");
  out.imbue(std::locale::classic());
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "# x y z radius; box " << config.box.x() << ' ' << config.box.y() << ' ' << config.box.z() << '\n';
  for (std::size_t i = 0; i < config.radii.size(); ++i) {
    const Vec3& x = config.positions[i];
    out << x.x() << ' ' << x.y() << ' ' << x.z() << ' ' << config.radii[i] << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace stribeck
