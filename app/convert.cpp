#include "app/convert.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "geometry/lees_edwards_box.hpp"
#include "io/configuration_file.hpp"
#include "io/configuration_formats.hpp"
#include "io/h5md_reader.hpp"
#include "io/toml_text.hpp"

namespace stribeck {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kFormats = {"stribeck", "lfdem", "lammps", "results"};

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

ConfigurationFormat format_of(const std::string& path, const std::string& named, const char* option) {
  if (!named.empty()) {
    for (auto f : {ConfigurationFormat::stribeck, ConfigurationFormat::lfdem, ConfigurationFormat::lammps,
                   ConfigurationFormat::results})
      if (named == format_name(f)) return f;
  }
  ConfigurationFormat f;
  if (format_from_extension(path, f)) return f;
  throw BadInput(path + ": cannot tell its format from the name; give " + option +
                 " stribeck, lfdem, lammps or results (or name it .txt, .dat, .data or .h5)");
}

// A run's results file: its last position frame, with the offset it recorded (or, in a file from before offsets
// were recorded, the one a run started at offset 0 reaches at that strain).
Configuration from_results(const std::string& path) {
  LastFrame last;
  try {
    last = read_last_frame(path);
  } catch (const std::runtime_error& e) {
    throw BadInput(path + ": " + e.what());
  }
  Configuration c;
  c.box = last.box;
  c.positions = last.frame.x;
  c.radii = last.radii;
  c.strain = last.frame.strain;
  if (std::isfinite(last.frame.offset)) {
    c.lees_edwards_offset = last.frame.offset;
  } else {
    c.lees_edwards_offset = last.frame.strain * last.box.y();
    std::cerr << "stribeck convert: note: " << path << " records no Lees-Edwards offset; taking strain x L_y = "
              << shortest(c.lees_edwards_offset) << " (mod L_x), right for a run that started at offset 0\n";
  }
  check_configuration(c, path, {}, nullptr, true);
  return c;
}

Configuration read_any(const std::string& path, ConfigurationFormat f, const std::vector<double>& box) {
  try {
    switch (f) {
      case ConfigurationFormat::stribeck: {
        Vec3 b(0, 0, 0);
        if (box.size() == 1) b = Vec3(box[0], box[0], box[0]);
        if (box.size() == 3) b = Vec3(box[0], box[1], box[2]);
        return read_configuration_file(path, b);
      }
      case ConfigurationFormat::lfdem: return read_lfdem_configuration(path);
      case ConfigurationFormat::results: return from_results(path);
      case ConfigurationFormat::lammps:
        throw BadInput(path + ": a LAMMPS data file is written, not read; convert from the Stribeck, LF-DEM or results file");
    }
  } catch (const BadInput&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }
  return {};
}

void write_any(const std::string& path, ConfigurationFormat f, const Configuration& c) {
  switch (f) {
    case ConfigurationFormat::stribeck: write_configuration_file(path, c); return;
    case ConfigurationFormat::lfdem: write_lfdem_configuration(path, c); return;
    case ConfigurationFormat::lammps: write_lammps_data(path, c); return;
    case ConfigurationFormat::results: break;
  }
  throw BadInput(path + ": results.h5 is written by a run, not by convert; choose stribeck, lfdem or lammps");
}

}  // namespace

CLI::App* add_convert_subcommand(CLI::App& app, ConvertOptions& o) {
  auto* c = app.add_subcommand("convert", "convert a configuration between Stribeck, LF-DEM and LAMMPS formats");
  c->add_option("in", o.in, "input: a configuration file (.txt Stribeck, .dat LF-DEM) or a run's results.h5")->required();
  c->add_option("out", o.out, "output: .txt Stribeck, .dat LF-DEM, .data LAMMPS")->required();
  c->add_option("--from", o.from, "input format instead of the extension")->check(CLI::IsMember(kFormats));
  c->add_option("--to", o.to, "output format instead of the extension")->check(CLI::IsMember(kFormats));
  c->add_option("--box", o.box, "box of a Stribeck file without a \"# box\" line: L or Lx Ly Lz")->expected(1, 3);
  c->add_flag("--force", o.force, "replace OUT if it exists");
  return c;
}

int run_convert(const ConvertOptions& o) {
  try {
    if (!o.box.empty() && o.box.size() != 1 && o.box.size() != 3)
      throw BadInput("--box: give L (cubic) or Lx Ly Lz, got " + std::to_string(o.box.size()) + " numbers");
    for (double l : o.box)
      if (!(l > 0 && std::isfinite(l))) throw BadInput("--box: every side must be > 0, got " + shortest(l));
    const ConfigurationFormat from = format_of(o.in, o.from, "--from");
    const ConfigurationFormat to = format_of(o.out, o.to, "--to");
    if (to == ConfigurationFormat::results)
      throw BadInput(o.out + ": results.h5 is written by a run, not by convert; choose stribeck, lfdem or lammps");
    std::error_code ec;
    if (fs::equivalent(o.in, o.out, ec)) throw BadInput(o.out + ": is the input file itself");
    if (!o.force && fs::exists(o.out, ec)) throw BadInput(o.out + ": exists; remove it, choose another name or give --force");
    const Configuration c = read_any(o.in, from, o.box);
    // Written next to OUT and moved into place: a failed write leaves nothing behind.
    const std::string partial = o.out + ".partial-" + std::to_string(getpid());
    try {
      write_any(partial, to, c);
    } catch (const std::exception& e) {
      fs::remove(partial, ec);
      std::string message = e.what();
      if (message.compare(0, partial.size(), partial) == 0) message.replace(0, partial.size(), o.out);
      throw BadInput(message);
    }
    fs::rename(partial, o.out, ec);
    if (ec) {
      fs::remove(partial, ec);
      throw BadInput(o.out + ": cannot write (" + ec.message() + ")");
    }
    std::cout << o.out << ": " << c.radii.size() << " particles, box " << shortest(c.box.x()) << " x "
              << shortest(c.box.y()) << " x " << shortest(c.box.z()) << ", Lees-Edwards offset "
              << shortest(c.lees_edwards_offset) << ", strain " << shortest(c.strain) << " (" << format_name(to)
              << ", from " << format_name(from) << ")\n";
    if (to == ConfigurationFormat::stribeck)
      std::cout << "start a run from it with particles.configuration = " << toml_quote(o.out) << " and particles.box = ["
                << toml_float(c.box.x()) << ", " << toml_float(c.box.y()) << ", " << toml_float(c.box.z()) << "]\n";
  } catch (const BadInput& e) {
    std::cerr << "stribeck convert: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stribeck convert: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace stribeck
