// What the scan tests share: a scene whose points take a fraction of a second, a temporary directory that
// cleans up after itself, and whole-file reads and writes.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace stribeck::testing {

// N = 40 at φ = 0.3, 0.02 strain units: a point takes a fraction of a second.
inline const char* kTinyScene = R"([particles]
count = 40
volume_fraction = 0.3
[flow]
shear_rate = 0.1
strain = 0.02
steady_from = 0.0
[output]
sample_every = 0.005
snapshot_every = 0.01
[lubrication]
[repulsion]
)";

struct TempDir {
  std::filesystem::path path;
  TempDir(const std::string& prefix, const std::string& name)
      : path(std::filesystem::temp_directory_path() / (prefix + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  out << text;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace stribeck::testing
