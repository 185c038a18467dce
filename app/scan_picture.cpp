#include "app/scan_picture.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "app/slurm_jobs.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;

// Installed (cmake --install): <prefix>/bin/stribeck and <prefix>/share/stribeck/tools; else the source tree's.
std::string plot_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed = exe.parent_path().parent_path() / "share/stribeck/tools/plot_flow_curve.py";
  if (!ec && ::access(installed.c_str(), X_OK) == 0) return installed.string();
  const fs::path source = fs::path(STRIBECK_TOOLS_DIR) / "plot_flow_curve.py";
  return ::access(source.c_str(), X_OK) == 0 ? source.string() : "";
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  return line.size() > 200 ? line.substr(0, 200) + "..." : line;
}

}  // namespace

void draw_scan_picture(const ScanFile& scan) {
  const std::string script = plot_script();
  if (script.empty()) {
    std::cout << "picture skipped: tools/plot_flow_curve.py not found\n";
    return;
  }
  const std::string csv = (fs::path(scan.output) / "scan.csv").string();
  const std::string png = (fs::path(scan.output) / "scan.png").string();
  // The script's own interpreter line (/usr/bin/python3) picks the Python whose matplotlib the tools use.
  const CommandResult r = run_command({script, csv, png, "--x", "auto", "--total-only"});
  if (!r.started) std::cout << "picture skipped: cannot start " << script << " (is python3 installed?)\n";
  else if (r.code != 0) std::cout << "picture skipped: " << first_line(r.err.empty() ? r.out : r.err) << "\n";
  else std::cout << "picture: " << png << "\n";
}

}  // namespace stribeck
