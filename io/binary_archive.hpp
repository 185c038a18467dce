// A small binary archive for checkpoints: raw doubles (bitwise, so a restart continues exactly), sizes
// in front of every container, a magic string and version at the start. Not portable across endianness.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "geometry/vec.hpp"

namespace stribeck {

class ArchiveWriter {
 public:
  explicit ArchiveWriter(const std::string& path);
  void put(double v) { raw(&v, sizeof v); }
  void put(std::int64_t v) { raw(&v, sizeof v); }
  void put(bool v) { put(std::int64_t(v)); }
  void put(const std::string& s);
  void put(const std::vector<double>& v);
  void put(const std::vector<Vec3>& v);
  void put(const Eigen::VectorXd& v);
  void put(const std::map<std::string, double>& m);
  void put(const std::map<std::string, std::vector<double>>& m);
  // Flushes, fsyncs and renames the temporary file over the target: a crash keeps the previous checkpoint.
  void commit();

 private:
  void raw(const void* p, std::size_t n);
  std::string path_, tmp_;
  std::ofstream out_;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(const std::string& path);
  double get_double();
  std::int64_t get_int();
  bool get_bool() { return get_int() != 0; }
  std::string get_string();
  std::vector<double> get_doubles();
  std::vector<Vec3> get_vec3s();
  Eigen::VectorXd get_vector();
  std::map<std::string, double> get_map();
  std::map<std::string, std::vector<double>> get_vector_map();

 private:
  void raw(void* p, std::size_t n);
  std::size_t get_size();
  std::string path_;
  std::ifstream in_;
};

}  // namespace stribeck
