#include "io/configuration_formats.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <sstream>
#include <stdexcept>

#include "geometry/lees_edwards_box.hpp"
#include "io/configuration_file.hpp"
#include "io/toml_text.hpp"

namespace stribeck {

namespace {

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool to_number(const std::string& text, double& v) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  return (in >> v) && in.eof() && std::isfinite(v);
}

std::ofstream open_for_writing(const std::string& path, const char* what) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write " + what);
  out.imbue(std::locale::classic());
  out.precision(std::numeric_limits<double>::max_digits10);
  return out;
}

double sphere_volume(double a) { return 4.0 / 3.0 * M_PI * a * a * a; }

}  // namespace

const char* format_name(ConfigurationFormat f) {
  switch (f) {
    case ConfigurationFormat::stribeck: return "stribeck";
    case ConfigurationFormat::lfdem: return "lfdem";
    case ConfigurationFormat::lammps: return "lammps";
    case ConfigurationFormat::results: return "results";
  }
  return "?";
}

bool format_from_extension(const std::string& path, ConfigurationFormat& f) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  const std::string ext = path.substr(dot + 1);
  if (ext == "txt" || ext == "conf") f = ConfigurationFormat::stribeck;
  else if (ext == "dat") f = ConfigurationFormat::lfdem;
  else if (ext == "data" || ext == "lmp") f = ConfigurationFormat::lammps;
  else if (ext == "h5") f = ConfigurationFormat::results;
  else return false;
  return true;
}

Configuration read_lfdem_configuration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open configuration file");
  std::string names_line, values_line;
  std::getline(in, names_line);
  std::getline(in, values_line);
  const auto names = words(names_line), values = words(values_line);
  const std::string header = "an LF-DEM header of two lines, \"# np1 np2 vf lx ly lz ... dispx\" and \"# <values>\"";
  if (names.empty() || names[0] != "#" || values.empty() || values[0] != "#")
    fail_at(path, 1, "expected " + header + ", got \"" + names_line + "\"");
  if (names.size() != values.size())
    fail_at(path, 2, "the header has " + std::to_string(names.size() - 1) + " names on line 1 and " +
                         std::to_string(values.size() - 1) + " values on line 2");
  std::map<std::string, double> meta;
  for (std::size_t k = 1; k < names.size(); ++k) {
    double v = 0;
    if (!to_number(values[k], v)) fail_at(path, 2, "header value " + names[k] + " = \"" + values[k] + "\" is not a finite number");
    meta[names[k]] = v;
  }
  for (const char* key : {"lx", "ly", "lz"}) {
    if (!meta.count(key)) fail_at(path, 1, "the header has no " + std::string(key) + "; expected " + header);
    if (meta[key] == 0 && std::string(key) == "ly")
      fail_at(path, 2, "ly = 0: a two-dimensional LF-DEM configuration; Stribeck simulates three dimensions");
    if (!(meta[key] > 0)) fail_at(path, 2, "header " + std::string(key) + " = " + shortest(meta[key]) + ": must be > 0");
  }
  if (meta.count("dispy") && meta["dispy"] != 0)
    fail_at(path, 2, "dispy = " + shortest(meta["dispy"]) + ": a Lees–Edwards shift along the vorticity has no "
                     "counterpart in Stribeck (its images across the gradient shift in the flow direction only); "
                     "must be 0");
  Configuration c;
  c.box = Vec3(meta["lx"], meta["lz"], meta["ly"]);  // (flow, gradient, vorticity)
  c.lees_edwards_offset = meta.count("dispx") ? meta["dispx"] : 0.0;
  // LF-DEM keeps the strain in its data files, not here; a round trip through Stribeck's format keeps it.
  c.strain = meta.count("strain") ? meta["strain"] : 0.0;
  std::vector<int> lines;
  std::string line;
  for (int number = 3; std::getline(in, line); ++number) {
    const auto w = words(line);
    if (w.empty()) continue;
    double v[4];
    if (w.size() != 4 || !to_number(w[0], v[0]) || !to_number(w[1], v[1]) || !to_number(w[2], v[2]) ||
        !to_number(w[3], v[3]))
      fail_at(path, number, "expected four numbers \"x y z a\" (LF-DEM's frame, z the gradient), got \"" + line + "\"");
    c.positions.emplace_back(v[0], v[2], v[1]);
    c.radii.push_back(v[3]);
    lines.push_back(number);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  check_configuration(c, path, lines, nullptr, true);
  return c;
}

void write_lfdem_configuration(const std::string& path, const Configuration& c) {
  std::ofstream out = open_for_writing(path, "LF-DEM configuration");
  const double smallest = c.radii.empty() ? 0.0 : *std::min_element(c.radii.begin(), c.radii.end());
  const double volume = c.box.x() * c.box.y() * c.box.z();
  long n1 = 0, n2 = 0;
  double v1 = 0, v2 = 0;
  for (double a : c.radii) {
    (a == smallest ? n1 : n2) += 1;
    (a == smallest ? v1 : v2) += sphere_volume(a) / volume;
  }
  // LF-DEM's frame: box (lx, ly, lz) = (L_x, L_z, L_y); the image across z is shifted by dispx = Δ.
  out << "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy strain\n";
  out << "# " << n1 << ' ' << n2 << ' ' << v1 + v2 << ' ' << c.box.x() << ' ' << c.box.z() << ' ' << c.box.y() << ' '
      << v1 << ' ' << v2 << ' ' << c.lees_edwards_offset << ' ' << 0 << ' ' << c.strain << '\n';
  for (std::size_t i = 0; i < c.radii.size(); ++i) {
    const Vec3& x = c.positions[i];
    out << x.x() << ' ' << x.z() << ' ' << x.y() << ' ' << c.radii[i] << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write error");
}

void write_lammps_data(const std::string& path, const Configuration& c) {
  std::ofstream out = open_for_writing(path, "LAMMPS data file");
  std::vector<double> types(c.radii);
  std::sort(types.begin(), types.end());
  types.erase(std::unique(types.begin(), types.end()), types.end());
  const Vec3& L = c.box;
  // The tilt in [-L_x/2, L_x/2): LAMMPS refuses a larger one by default, and Δ - L_x is the same image.
  const double tilt = c.lees_edwards_offset >= 0.5 * L.x() ? c.lees_edwards_offset - L.x() : c.lees_edwards_offset;
  out << "LAMMPS data file from Stribeck: flow x, gradient y, vorticity z; strain " << c.strain
      << ", Lees-Edwards offset as the tilt xy\n\n";
  out << c.radii.size() << " atoms\n" << types.size() << " atom types\n\n";
  out << 0.0 << ' ' << L.x() << " xlo xhi\n" << 0.0 << ' ' << L.y() << " ylo yhi\n" << 0.0 << ' ' << L.z() << " zlo zhi\n";
  out << tilt << ' ' << 0.0 << ' ' << 0.0 << " xy xz yz\n\n";
  out << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < c.radii.size(); ++i) {
    const Vec3& x = c.positions[i];
    const std::size_t type = std::lower_bound(types.begin(), types.end(), c.radii[i]) - types.begin() + 1;
    // Into the tilted cell: x in [tilt y/L_y, tilt y/L_y + L_x), a whole period away at most.
    const double left = tilt * x.y() / L.y();
    double xx = x.x() - L.x() * std::floor((x.x() - left) / L.x());
    if (xx >= left + L.x()) xx -= L.x();
    out << i + 1 << ' ' << type << ' ' << 2 * c.radii[i] << ' ' << 1 << ' ' << xx << ' ' << x.y() << ' ' << x.z()
        << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace stribeck
