// What the tests of a scan through Slurm share (tests/test_scan_slurm.cpp without a cluster, and
// tests/test_scan_slurm_cluster.cpp on one): running `stribeck scan` with a chosen PATH, and the two comparisons
// the local runner is held to: a point's results bit for bit, and the table but for the wall-clock column.
#pragma once

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/h5md_reader.hpp"
#include "scan_support.hpp"

namespace stribeck::testing {

// A scan file over the tiny scene in `dir`, writing its points under dir/out, with `body` after the header.
inline std::filesystem::path make_scan(const std::filesystem::path& dir, const std::string& body) {
  write_file(dir / "tiny.toml", kTinyScene);
  write_file(dir / "scan.toml", "base = \"tiny.toml\"\noutput = \"" + (dir / "out").string() + "\"\n" + body);
  return dir / "scan.toml";
}

struct ScanOutcome {
  int code;
  std::string output;  // stdout and stderr
};

// `stribeck scan FILE ARGS`, with PATH replaced when `path` is given (a directory of stand-in commands, or one
// without sbatch).
inline ScanOutcome run_scan_command(const std::filesystem::path& file, const std::string& args,
                                    const std::string& path = "") {
  static int calls = 0;
  const std::filesystem::path log = file.parent_path() / ("scan-" + std::to_string(++calls) + ".log");
  const std::string env = path.empty() ? "" : "PATH='" + path + "' ";
  const std::string cmd = env + "'" + std::string(STRIBECK_BINARY) + "' scan '" + file.string() + "' " + args + " > '" +
                          log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(log)};
}

inline nlohmann::json summary_of(const std::filesystem::path& point) {
  const std::string text = read_file(point / "summary.json");
  return nlohmann::json::parse(text, nullptr, false);
}

// Everything physical agrees to the bit: averages, histograms, step counts and every position snapshot. Wall
// clock, the resume flag and the output directory are what may differ.
inline void require_same_point_results(const std::filesystem::path& a, const std::filesystem::path& b) {
  INFO(a.string() << " against " << b.string());
  nlohmann::json sa = summary_of(a), sb = summary_of(b);
  REQUIRE(sa.value("status", "") == "completed");
  REQUIRE(sb.value("status", "") == "completed");
  sa["averages"].erase("solver/seconds_per_step");
  sb["averages"].erase("solver/seconds_per_step");
  for (const char* key : {"averages", "steady_histograms", "steps", "strain", "neighbour_rebuilds",
                          "fixed_point_passes", "step_retries", "max_relative_residual"}) {
    INFO(key);
    CHECK(sa[key] == sb[key]);
  }
  const auto fa = read_position_frames((a / "results.h5").string(), 1000);
  const auto fb = read_position_frames((b / "results.h5").string(), 1000);
  REQUIRE(fa.size() == fb.size());
  REQUIRE(!fa.empty());
  for (std::size_t f = 0; f < fa.size(); ++f) {
    CHECK(fa[f].step == fb[f].step);
    bool same = fa[f].x.size() == fb[f].x.size();
    for (std::size_t i = 0; same && i < fa[f].x.size(); ++i) same = (fa[f].x[i].array() == fb[f].x[i].array()).all();
    CHECK(same);
  }
}

// Two scan.csv files row by row, cell by cell, but for the wall-clock seconds.
inline void require_same_tables(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto ra = read_csv(a), rb = read_csv(b);
  REQUIRE(ra.size() == rb.size());
  REQUIRE(!ra.empty());
  for (std::size_t r = 0; r < ra.size(); ++r) {
    REQUIRE(ra[r].size() == rb[r].size());
    for (const auto& [column, cell] : ra[r]) {
      if (column == "seconds/wall") continue;
      INFO("row " << r << ", column " << column);
      CHECK(rb[r].at(column) == cell);
    }
  }
}

}  // namespace stribeck::testing
