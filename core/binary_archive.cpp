#include "core/binary_archive.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

namespace stribeck {

namespace {
// 2: the recorder also carries the implicit-sliding GMRES count.
// 3: contacts stick again after a slip reversal; a state saved before describes the other law.
// 4: the recorder also carries the worst overlap of the run and of the open interval.
// 5: a CRC-32 of every byte before it ends the file, so that a damaged checkpoint is refused, not resumed.
// 6: the error controller's next step.
// 7: each pair's history as its component's opaque slots.
const std::string kMagicPrefix = "STRIBECK-CHECKPOINT-";
const std::string kMagic = kMagicPrefix + "7";
using Checksum = std::uint32_t;

// zlib reads a null buffer as a request for the initial value, and an empty container's data() may be null.
unsigned long crc_update(unsigned long crc, const void* p, std::size_t n) {
  return n == 0 ? crc : crc32_z(crc, static_cast<const Bytef*>(p), n);
}

std::string hex(unsigned long x) {
  std::ostringstream out;
  out << "0x" << std::hex << x;
  return out.str();
}
}  // namespace

ArchiveWriter::ArchiveWriter(const std::string& path)
    : path_(path), tmp_(path + ".tmp"), out_(tmp_, std::ios::binary), crc_(crc32_z(0, Z_NULL, 0)) {
  if (!out_) throw std::runtime_error("cannot write checkpoint '" + tmp_ + "'");
  put(kMagic);
}

void ArchiveWriter::raw(const void* p, std::size_t n) {
  out_.write(static_cast<const char*>(p), std::streamsize(n));
  crc_ = crc_update(crc_, p, n);
}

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
  const Checksum crc = static_cast<Checksum>(crc_);
  out_.write(reinterpret_cast<const char*>(&crc), sizeof crc);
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

ArchiveReader::ArchiveReader(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec) fail("cannot be opened: " + ec.message());
  if (!fs::is_regular_file(status)) fail("is not a regular file");
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) fail("cannot be opened: " + ec.message());
  in_.open(path, std::ios::binary);
  if (!in_) fail("cannot be opened for reading");
  end_ = size;
  // The version first: a file of another format fails the checksum as well, and its version says why.
  read_magic();
  verify_checksum(size);
}

void ArchiveReader::fail(const std::string& what) const { throw ArchiveError("checkpoint '" + path_ + "' " + what); }

void ArchiveReader::read_magic() {
  const std::string not_one = "is not a checkpoint of this version of Stribeck (it does not start with " + kMagic + ")";
  std::int64_t n = 0;
  if (end_ < sizeof n) fail(not_one);
  raw(&n, sizeof n);
  if (n <= 0 || std::uint64_t(n) > kMagic.size() + 8 || std::uint64_t(n) > end_ - position_) fail(not_one);
  std::string magic(std::size_t(n), '\0');
  raw(magic.data(), magic.size());
  if (magic == kMagic) return;
  if (magic.rfind(kMagicPrefix, 0) == 0)
    fail("was written in format " + magic + "; this version of Stribeck reads " + kMagic +
         " only, and a run cannot continue across versions");
  fail(not_one);
}

void ArchiveReader::verify_checksum(std::uint64_t file_size) {
  if (file_size < position_ + sizeof(Checksum)) fail("is damaged: it ends before its checksum");
  const std::uint64_t content = file_size - sizeof(Checksum);
  in_.seekg(0);
  unsigned long crc = crc32_z(0, Z_NULL, 0);
  std::vector<char> buffer(std::size_t(1) << 16);
  for (std::uint64_t left = content; left > 0;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, buffer.size()));
    if (!in_.read(buffer.data(), std::streamsize(n))) fail("could not be read to its end");
    crc = crc_update(crc, buffer.data(), n);
    left -= n;
  }
  Checksum stored = 0;
  if (!in_.read(reinterpret_cast<char*>(&stored), sizeof stored)) fail("could not be read to its end");
  if (stored != static_cast<Checksum>(crc))
    fail("is damaged: the CRC-32 of its content is " + hex(static_cast<Checksum>(crc)) + ", the one stored with it " +
         hex(stored) + " (the file was altered or cut short after it was written), so it cannot be continued from");
  in_.clear();
  in_.seekg(std::streamoff(position_));
  end_ = content;
}

void ArchiveReader::raw(void* p, std::size_t n) {
  if (n > end_ - position_)
    fail("is damaged: it ends before the " + std::to_string(n) + " bytes expected at offset " + std::to_string(position_));
  in_.read(static_cast<char*>(p), std::streamsize(n));
  if (!in_) fail("could not be read (" + std::to_string(n) + " bytes at offset " + std::to_string(position_) + ")");
  position_ += n;
}

std::size_t ArchiveReader::get_size(std::size_t item_bytes) {
  const std::int64_t n = get_int();
  const std::uint64_t left = end_ - position_;
  if (n < 0 || std::uint64_t(n) > left / item_bytes)
    fail("is damaged: a count of " + std::to_string(n) + " items of at least " + std::to_string(item_bytes) +
         " bytes does not fit in the " + std::to_string(left) + " bytes left");
  return std::size_t(n);
}

void ArchiveReader::expect_end() const {
  if (position_ != end_)
    fail("holds " + std::to_string(end_ - position_) + " bytes more than this version reads: not its layout");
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
  std::string s(get_size(1), '\0');
  raw(s.data(), s.size());
  return s;
}

std::vector<double> ArchiveReader::get_doubles() {
  std::vector<double> v(get_size(sizeof(double)));
  raw(v.data(), v.size() * sizeof(double));
  return v;
}

std::vector<Vec3> ArchiveReader::get_vec3s() {
  std::vector<Vec3> v(get_size(3 * sizeof(double)));
  for (Vec3& x : v) raw(x.data(), 3 * sizeof(double));
  return v;
}

Eigen::VectorXd ArchiveReader::get_vector() {
  const auto n = static_cast<Eigen::Index>(get_size(sizeof(double)));
  Eigen::VectorXd v(n);
  raw(v.data(), std::size_t(v.size()) * sizeof(double));
  return v;
}

std::map<std::string, double> ArchiveReader::get_map() {
  std::map<std::string, double> m;
  const std::size_t n = get_size(2 * sizeof(std::int64_t));  // a key's length and a value at least
  for (std::size_t k = 0; k < n; ++k) {
    std::string key = get_string();
    m[key] = get_double();
  }
  return m;
}

std::map<std::string, std::vector<double>> ArchiveReader::get_vector_map() {
  std::map<std::string, std::vector<double>> m;
  const std::size_t n = get_size(2 * sizeof(std::int64_t));  // a key's length and a value's length at least
  for (std::size_t k = 0; k < n; ++k) {
    std::string key = get_string();
    m[key] = get_doubles();
  }
  return m;
}

}  // namespace stribeck
