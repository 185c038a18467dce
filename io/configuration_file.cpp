#include "io/configuration_file.hpp"

#include <cmath>
#include <fstream>
#include <optional>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "geometry/lees_edwards_box.hpp"
#include "io/configuration_checks.hpp"
#include "io/toml_text.hpp"

namespace stribeck {

namespace {

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

// Farther out, x - L floor(x/L) keeps fewer than ~40 of a double's 53 bits: more likely a wrong column or
// box than an image.
constexpr double kMaxImagesOutside = 1000;

std::string box_text(const Vec3& box) {
  return "[0, " + shortest(box.x()) + ") x [0, " + shortest(box.y()) + ") x [0, " + shortest(box.z()) + ")";
}

bool inside(const Vec3& x, const Vec3& box) {
  return x.x() >= 0 && x.y() >= 0 && x.z() >= 0 && x.x() < box.x() && x.y() < box.y() && x.z() < box.z();
}

// Lines first ("lines 3 and 8: ..."): the file is what the user edits.
std::string overlap_text(const Configuration& c, const std::vector<int>& lines, const OverlappingPair& p) {
  if (p.i == p.j)
    return "line " + std::to_string(lines[p.i]) + ": a sphere of radius " + shortest(c.radii[p.i]) +
           " is wider than the box side " + shortest(c.box.minCoeff()) + " and overlaps its own periodic image";
  const double contact = c.radii[p.i] + c.radii[p.j];
  return "lines " + std::to_string(lines[p.i]) + " and " + std::to_string(lines[p.j]) + ": the base spheres " +
         std::to_string(p.i) + " and " + std::to_string(p.j) + " (counted from 0, as a run counts them) overlap" +
         (p.distance == 0 ? " (coincident centres)" : "") + ": centre distance " + shortest(p.distance) +
         " under the periodic box, less than the sum of their radii " + shortest(contact) +
         "; an initial configuration must not overlap (start from a run's checkpoint.bin to continue a state)";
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

// "# key = value ..." with key one of the header keys; false for any other comment.
bool header_line(const std::string& line, std::string& key, std::vector<double>& values, bool& malformed) {
  const auto hash = line.find('#');
  const auto eq = line.find('=');
  if (eq == std::string::npos) return false;
  std::istringstream name(line.substr(hash + 1, eq - hash - 1));
  std::string extra;
  if (!(name >> key) || (name >> extra)) return false;
  if (key != "box" && key != "lees_edwards_offset" && key != "strain") return false;
  std::istringstream in(line.substr(eq + 1));
  in.imbue(std::locale::classic());
  values.clear();
  std::string word;
  malformed = false;
  while (in >> word) {
    double v = 0;
    std::istringstream number(word);
    number.imbue(std::locale::classic());
    if (!(number >> v) || !number.eof() || !std::isfinite(v)) malformed = true;
    values.push_back(v);
  }
  if (values.size() != (key == "box" ? 3u : 1u)) malformed = true;
  return true;
}

bool same_box(const Vec3& a, const Vec3& b) { return ((a - b).array().abs() <= 1e-12 * b.array().abs()).all(); }

}  // namespace

void check_configuration(Configuration& config, const std::string& path, const std::vector<int>& lines_given,
                         std::string* wrapped, bool sheared_state) {
  const Vec3& box = config.box;
  if (!(box.minCoeff() > 0.0 && box.allFinite()))
    throw std::runtime_error(path + ": the box sides must be positive to read a configuration");
  if (config.radii.empty()) throw std::runtime_error(path + ": no particles in configuration file");
  std::vector<int> lines = lines_given;
  if (lines.size() != config.radii.size()) {
    lines.resize(config.radii.size());
    for (std::size_t i = 0; i < lines.size(); ++i) lines[i] = static_cast<int>(i) + 1;
  }
  LeesEdwardsBox periodic(box);
  periodic.set_offset(config.lees_edwards_offset);
  config.lees_edwards_offset = periodic.offset();
  std::size_t outside = 0;
  int first_outside = 0;
  double solid = 0;  // Σ (4/3)π a³
  for (std::size_t i = 0; i < config.radii.size(); ++i) {
    const Vec3 x = config.positions[i];
    const double radius = config.radii[i];
    if (!(radius > 0.0 && std::isfinite(radius))) fail_at(path, lines[i], "radius must be positive, got " + shortest(radius));
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(x[d]) || std::abs(x[d] - 0.5 * box[d]) > (kMaxImagesOutside + 0.5) * box[d])
        fail_at(path, lines[i], "coordinate " + shortest(x[d]) + " lies more than " + shortest(kMaxImagesOutside) +
                                    " box lengths outside the box " + box_text(box) + "; check the box and the columns");
    if (!inside(x, box) && outside++ == 0) first_outside = lines[i];
    config.positions[i] = periodic.wrap(x);
    solid += 4.0 / 3.0 * M_PI * radius * radius * radius;
  }

  const double phi = solid / periodic.volume(), limit = packing_limit(config.radii);
  const std::optional<OverlappingPair> overlap =
      first_overlap(box, config.positions, config.radii, config.lees_edwards_offset,
                    sheared_state ? kShearedStateOverlap : 0.0);
  if (phi > limit) {
    const std::string why = limit < 1 ? "the densest packing of equal spheres (pi/sqrt(18), Kepler-Hales)"
                                      : "1, which spheres that do not overlap cannot exceed";
    throw std::runtime_error(path + ": the particles fill a volume fraction of " + shortest(phi) + " of the box " +
                             box_text(box) + ", above " + shortest(limit) + ", " + why +
                             (overlap ? "; " + overlap_text(config, lines, *overlap) : ""));
  }
  if (overlap) throw std::runtime_error(path + ": " + overlap_text(config, lines, *overlap));
  if (wrapped && outside > 0)
    *wrapped = path + ": " + std::to_string(outside) + " particle" + (outside > 1 ? "s" : "") + " outside the box " +
               box_text(box) + " wrapped into it periodically (the first at line " + std::to_string(first_outside) + ")";
}

Configuration read_configuration_file(const std::string& path, const Vec3& box, std::string* wrapped) {
  const bool box_given = box.minCoeff() > 0.0 || box.maxCoeff() != 0.0;
  if (box_given && !(box.minCoeff() > 0.0 && box.allFinite()))
    throw std::runtime_error(path + ": the box sides must be positive to read a configuration");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open configuration file");

  Configuration config;
  std::optional<Vec3> file_box;
  std::vector<int> lines;  // the file line of each particle, for messages
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (is_ignored(line)) {
      std::string key;
      std::vector<double> values;
      bool malformed = false;
      if (!header_line(line, key, values, malformed)) continue;
      if (malformed)
        fail_at(path, number, "header " + key + " must be " +
                                  (key == "box" ? std::string("three positive numbers \"# box = Lx Ly Lz\"")
                                                : "one finite number \"# " + key + " = value\"") +
                                  ", got \"" + line + "\"");
      if (key == "box") {
        if (!(values[0] > 0 && values[1] > 0 && values[2] > 0))
          fail_at(path, number, "header box must be three positive numbers, got \"" + line + "\"");
        file_box = Vec3(values[0], values[1], values[2]);
      } else if (key == "lees_edwards_offset") {
        config.lees_edwards_offset = values[0];
      } else {
        config.strain = values[0];
      }
      continue;
    }
    Vec3 x;
    double radius;
    if (!parse_particle(line, x, radius))
      fail_at(path, number, "expected four numbers \"x y z radius\", got \"" + line + "\"");
    if (!(radius > 0.0)) fail_at(path, number, "radius must be positive, got \"" + line + "\"");
    config.positions.push_back(x);
    config.radii.push_back(radius);
    lines.push_back(number);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (box_given && file_box && !same_box(*file_box, box))
    throw std::runtime_error(path + ": the file's box " + box_text(*file_box) + " differs from particles.box " +
                             box_text(box) + "; give the file's box (or remove its \"# box\" line)");
  if (!box_given && !file_box)
    throw std::runtime_error(path + ": the file has no \"# box = Lx Ly Lz\" line; give the box");
  config.box = box_given ? box : *file_box;
  check_configuration(config, path, lines, wrapped, config.strain != 0 || config.lees_edwards_offset != 0);
  return config;
}

void write_configuration_file(const std::string& path, const Configuration& config) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write configuration file");
  out.imbue(std::locale::classic());
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "# Stribeck configuration: one \"x y z radius\" line per particle; flow x, gradient y, vorticity z\n";
  out << "# box = " << config.box.x() << ' ' << config.box.y() << ' ' << config.box.z() << '\n';
  out << "# lees_edwards_offset = " << config.lees_edwards_offset << '\n';
  out << "# strain = " << config.strain << '\n';
  for (std::size_t i = 0; i < config.radii.size(); ++i) {
    const Vec3& x = config.positions[i];
    out << x.x() << ' ' << x.y() << ' ' << x.z() << ' ' << config.radii[i] << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace stribeck
