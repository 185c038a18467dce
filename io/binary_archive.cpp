#include "io/binary_archive.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace stribeck {

namespace {
// 2: the recorder also carries the implicit-sliding GMRES count.
// 3: contacts stick again after a slip reversal (session 5); a state saved before describes the other law.
// 4: the recorder also carries the worst overlap of the run and of the open interval.
const std::string kMagic = "STRIBECK-CHECKPOINT-4";
constexpr std::size_t kMaxSize = std::size_t(1) << 34;  // guards against reading garbage as a length
}  // namespace

ArchiveWriter::ArchiveWriter(const std::string& path) : path_(path), tmp_(path + ".tmp"), out_(tmp_, std::ios::binary) {
  if (!out_) throw std::runtime_error("cannot write checkpoint '" + tmp_ + "'");
  put(kMagic);
}

void ArchiveWriter::raw(const void* p, std::size_t n) { out_.write(static_cast<const char*>(p), std::streamsize(n)); }

void ArchiveWriter::put(const std::string& s) {
  put(std::int64_t(s.size()));
  raw(s.data(), s.size());
}

void ArchiveWriter::put(const std::vector<double>& v) {
  put(std::int64_t(v.size()));
  raw(v.data(), v.size() * sizeof(double));
}

void ArchiveWriter::put(const std::vector<Vec3>& v) {
  put(std::int64_t(v.size()));
  for (const Vec3& x : v) raw(x.data(), 3 * sizeof(double));
}

void ArchiveWriter::put(const Eigen::VectorXd& v) {
  put(std::int64_t(v.size()));
  raw(v.data(), std::size_t(v.size()) * sizeof(double));
}

void ArchiveWriter::put(const std::map<std::string, double>& m) {
  put(std::int64_t(m.size()));
  for (const auto& [k, v] : m) {
    put(k);
    put(v);
  }
}

void ArchiveWriter::put(const std::map<std::string, std::vector<double>>& m) {
  put(std::int64_t(m.size()));
  for (const auto& [k, v] : m) {
    put(k);
    put(v);
  }
}

void ArchiveWriter::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("error writing checkpoint '" + tmp_ + "'");
  out_.close();
  const int fd = ::open(tmp_.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + tmp_ + "' to '" + path_ + "'");
}

ArchiveReader::ArchiveReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error("cannot open checkpoint '" + path + "'");
  if (get_string() != kMagic)
    throw std::runtime_error("'" + path + "' is not a checkpoint of this version of Stribeck (" + kMagic +
                             "); a run cannot continue across versions: remove it, or choose another directory");
}

void ArchiveReader::raw(void* p, std::size_t n) {
  in_.read(static_cast<char*>(p), std::streamsize(n));
  if (!in_) throw std::runtime_error("checkpoint '" + path_ + "' is truncated");
}

std::size_t ArchiveReader::get_size() {
  const std::int64_t n = get_int();
  if (n < 0 || std::size_t(n) > kMaxSize) throw std::runtime_error("checkpoint '" + path_ + "' is corrupt");
  return std::size_t(n);
}

double ArchiveReader::get_double() {
  double v;
  raw(&v, sizeof v);
  return v;
}

std::int64_t ArchiveReader::get_int() {
  std::int64_t v;
  raw(&v, sizeof v);
  return v;
}

std::string ArchiveReader::get_string() {
  std::string s(get_size(), '\0');
  raw(s.data(), s.size());
  return s;
}

std::vector<double> ArchiveReader::get_doubles() {
  std::vector<double> v(get_size());
  raw(v.data(), v.size() * sizeof(double));
  return v;
}

std::vector<Vec3> ArchiveReader::get_vec3s() {
  std::vector<Vec3> v(get_size());
  for (Vec3& x : v) raw(x.data(), 3 * sizeof(double));
  return v;
}

Eigen::VectorXd ArchiveReader::get_vector() {
  const auto n = static_cast<Eigen::Index>(get_size());
  Eigen::VectorXd v(n);
  raw(v.data(), std::size_t(v.size()) * sizeof(double));
  return v;
}

std::map<std::string, double> ArchiveReader::get_map() {
  std::map<std::string, double> m;
  const std::size_t n = get_size();
  for (std::size_t k = 0; k < n; ++k) {
    std::string key = get_string();
    m[key] = get_double();
  }
  return m;
}

std::map<std::string, std::vector<double>> ArchiveReader::get_vector_map() {
  std::map<std::string, std::vector<double>> m;
  const std::size_t n = get_size();
  for (std::size_t k = 0; k < n; ++k) {
    std::string key = get_string();
    m[key] = get_doubles();
  }
  return m;
}

}  // namespace stribeck
