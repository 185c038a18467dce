#include "io/h5md_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace stribeck {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are written straight from std::vector<Vec3>");

// Owns one HDF5 identifier, so that every early throw below releases what was opened before it.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// The innermost entry of HDF5's error stack is the most specific one (e.g. the errno text of a failed open);
// the outer ones only repeat which API call failed, which our own message already says.
herr_t innermost_error(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err && err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}

std::string hdf5_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

// "a/b", "/a/b" -> {"a", "b"}; "/" or "" -> {} (the root). Empty, "." and ".." components are rejected because
// HDF5 would either fail on them or silently resolve them to another object than the caller named.
bool split_path(const std::string& path, std::vector<std::string>& parts) {
  parts.clear();
  if (path.empty() || path == "/") return true;
  std::size_t pos = path.front() == '/' ? 1 : 0;
  while (true) {
    const std::size_t slash = path.find('/', pos);
    std::string part = path.substr(pos, slash == std::string::npos ? std::string::npos : slash - pos);
    if (part.empty() || part == "." || part == "..") return false;
    parts.push_back(std::move(part));
    if (slash == std::string::npos) return true;
    pos = slash + 1;
  }
}

std::string join_path(const std::vector<std::string>& parts) {
  if (parts.empty()) return "/";
  std::string p;
  for (const std::string& s : parts) p += "/" + s;
  return p;
}

// True if a is b or one of b's ancestors (both absolute, normalised).
bool is_ancestor_or_self(const std::string& a, const std::string& b) {
  return b.compare(0, a.size(), a) == 0 && (b.size() == a.size() || b[a.size()] == '/');
}

// Small chunks keep a short run's file small (a chunk is allocated whole on first write) while still holding
// hundreds of scalar samples; a frame of positions larger than this gets one chunk of its own.
constexpr std::size_t kChunkBytes = 4096;
constexpr hsize_t kMaxChunkRows = 512;

hsize_t chunk_rows(const std::vector<hsize_t>& row, std::size_t element_size) {
  hsize_t row_bytes = element_size;
  for (hsize_t d : row) row_bytes *= d;
  return std::max<hsize_t>(1, std::min<hsize_t>(kMaxChunkRows, kChunkBytes / row_bytes));
}

std::string shape_text(const std::vector<hsize_t>& row) {
  if (row.empty()) return "scalar";
  std::string s;
  for (hsize_t d : row) s += (s.empty() ? "" : " x ") + std::to_string(d);
  return "[" + s + "]";
}

struct Series {
  Hid step, time, strain, value;
  std::vector<hsize_t> row;  // shape of one sample, {} for a scalar
  hsize_t n = 0;
};

}  // namespace

struct H5mdWriter::Impl {
  std::string path;
  Hid file;                                // declared before series: the datasets close first
  std::map<std::string, Series> series;    // by absolute HDF5 path

  [[noreturn]] void fail(const std::string& what, const std::string& object) const {
    std::string msg = "H5mdWriter: " + path + ": " + what;
    if (!object.empty()) msg += " '" + object + "'";
    const std::string detail = hdf5_detail();
    if (!detail.empty()) msg += " (HDF5: " + detail + ")";
    throw std::runtime_error(msg);
  }
  [[noreturn]] void fail_usage(const std::string& what, const std::string& object) const {
    throw std::runtime_error("H5mdWriter: " + path + ": " + what + " '" + object + "'");
  }

  std::vector<std::string> parts_of(const std::string& name, bool allow_root) const {
    std::vector<std::string> parts;
    if (!split_path(name, parts) || (!allow_root && parts.empty()))
      fail_usage("invalid object name (empty, '.', '..' or '//' component)", name);
    return parts;
  }

  Hid open_or_create_group(const std::vector<std::string>& parts) {
    Hid g(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
    if (!g.valid()) fail("cannot open group", "/");
    std::string current;
    for (const std::string& p : parts) {
      current += "/" + p;
      const htri_t exists = H5Lexists(g.get(), p.c_str(), H5P_DEFAULT);
      if (exists < 0) fail("cannot look up", current);
      Hid next = exists > 0 ? Hid(H5Gopen2(g.get(), p.c_str(), H5P_DEFAULT), H5Gclose)
                            : Hid(H5Gcreate2(g.get(), p.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      if (!next.valid()) fail(exists > 0 ? "cannot open as a group" : "cannot create group", current);
      g = std::move(next);
    }
    return g;
  }

  bool exists(const std::vector<std::string>& parts) {
    std::string current;
    for (const std::string& p : parts) {
      current += "/" + p;
      const htri_t e = H5Lexists(file.get(), current.c_str(), H5P_DEFAULT);
      if (e < 0) fail("cannot look up", current);
      if (e == 0) return false;
    }
    return true;
  }

  // Attributes may go on datasets too (e.g. a unit), so an existing object is opened whatever its kind.
  Hid open_object(const std::vector<std::string>& parts) {
    if (!exists(parts)) return open_or_create_group(parts);
    const std::string object = join_path(parts);
    Hid obj(H5Oopen(file.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.valid()) fail("cannot open object", object);
    return obj;
  }

  // The group that will hold leaf parts.back(), created if missing.
  Hid parent_group(const std::vector<std::string>& parts) {
    return open_or_create_group(std::vector<std::string>(parts.begin(), parts.end() - 1));
  }

  Hid create_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t space, const std::string& object,
                     hid_t dcpl = H5P_DEFAULT) {
    Hid ds(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) fail("cannot create dataset", object);
    return ds;
  }

  void write_scalar_double(hid_t loc, const std::string& name, double v, const std::string& object) {
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid ds = create_dataset(loc, name, H5T_IEEE_F64LE, space.get(), object);
    if (H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0)
      fail("cannot write dataset", object);
  }

  static Hid string_type() {
    Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(t.get(), H5T_VARIABLE);
    H5Tset_cset(t.get(), H5T_CSET_UTF8);
    return t;
  }

  // Variable-length UTF-8 strings, so that h5py and h5dump show them as text of any length.
  void write_string_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                              bool scalar, const std::string& object) {
    const std::string where = object + "@" + name;
    const htri_t e = H5Aexists(obj, name.c_str());
    if (e < 0 || (e > 0 && H5Adelete(obj, name.c_str()) < 0)) fail("cannot replace attribute", where);
    Hid type = string_type();
    const hsize_t n = values.size();
    Hid space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Hid attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail("cannot create attribute", where);
    std::vector<const char*> ptrs;
    for (const std::string& v : values) ptrs.push_back(v.c_str());
    if (H5Awrite(attr.get(), type.get(), ptrs.data()) < 0) fail("cannot write attribute", where);
  }

  void write_int_attribute(hid_t obj, const std::string& name, const std::vector<std::int64_t>& values,
                           bool scalar, hid_t file_type, const std::string& object) {
    const std::string where = object + "@" + name;
    const htri_t e = H5Aexists(obj, name.c_str());
    if (e < 0 || (e > 0 && H5Adelete(obj, name.c_str()) < 0)) fail("cannot replace attribute", where);
    const hsize_t n = values.size();
    Hid space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Hid attr(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail("cannot create attribute", where);
    if (H5Awrite(attr.get(), H5T_NATIVE_INT64, values.data()) < 0) fail("cannot write attribute", where);
  }

  Hid create_extendible(hid_t group, const char* name, hid_t file_type, std::size_t element_size,
                        const std::vector<hsize_t>& row, const std::string& object) {
    const int rank = static_cast<int>(row.size()) + 1;
    std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows(row, element_size)};
    dims.insert(dims.end(), row.begin(), row.end());
    maxdims.insert(maxdims.end(), row.begin(), row.end());
    chunk.insert(chunk.end(), row.begin(), row.end());
    Hid space(H5Screate_simple(rank, dims.data(), maxdims.data()), H5Sclose);
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (!space.valid() || !dcpl.valid() || H5Pset_chunk(dcpl.get(), rank, chunk.data()) < 0)
      fail("cannot set up dataset", object + "/" + name);
    return create_dataset(group, name, file_type, space.get(), object + "/" + name, dcpl.get());
  }

  Series& series_at(const std::string& object, const std::vector<std::string>& parts,
                    const std::vector<hsize_t>& row) {
    auto it = series.find(object);
    if (it != series.end()) {
      if (it->second.row != row)
        fail_usage("sample shape " + shape_text(row) + " differs from the first sample's " +
                       shape_text(it->second.row) + " in",
                   object);
      return it->second;
    }
    // A series inside another's group would look like an extra field of it to an H5MD reader.
    for (const auto& kv : series)
      if (is_ancestor_or_self(kv.first, object) || is_ancestor_or_self(object, kv.first))
        fail_usage("series would be nested in or contain the series '" + kv.first + "':", object);

    Hid g = open_or_create_group(parts);
    Series s;
    s.row = row;
    s.step = create_extendible(g.get(), "step", H5T_STD_I64LE, sizeof(std::int64_t), {}, object);
    s.time = create_extendible(g.get(), "time", H5T_IEEE_F64LE, sizeof(double), {}, object);
    s.strain = create_extendible(g.get(), "strain", H5T_IEEE_F64LE, sizeof(double), {}, object);
    s.value = create_extendible(g.get(), "value", H5T_IEEE_F64LE, sizeof(double), row, object);
    return series.emplace(object, std::move(s)).first->second;
  }

  void append_row(const Series& s, const Hid& ds, hid_t mem_type, const void* data, const std::vector<hsize_t>& row,
                  const std::string& object) {
    std::vector<hsize_t> dims{s.n + 1}, start{s.n}, count{1};
    dims.insert(dims.end(), row.begin(), row.end());
    start.insert(start.end(), row.size(), 0);
    count.insert(count.end(), row.begin(), row.end());
    const int rank = static_cast<int>(dims.size());
    if (H5Dset_extent(ds.get(), dims.data()) < 0) fail("cannot extend dataset", object);
    Hid fspace(H5Dget_space(ds.get()), H5Sclose);
    Hid mspace(H5Screate_simple(rank, count.data(), nullptr), H5Sclose);
    if (!fspace.valid() || !mspace.valid() ||
        H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dwrite(ds.get(), mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
      fail("cannot append to dataset", object);
  }

  void append(const std::string& name_or_path, bool is_observable, long step, double time, double strain,
              const double* values, const std::vector<hsize_t>& row) {
    std::vector<std::string> parts = parts_of(name_or_path, false);
    if (is_observable) parts.insert(parts.begin(), "observables");
    const std::string object = join_path(parts);
    Series& s = series_at(object, parts, row);
    const std::int64_t step64 = step;
    // value first: should a later write fail, step stays the shorter dataset, and a retry rewrites row n.
    append_row(s, s.value, H5T_NATIVE_DOUBLE, values, row, object + "/value");
    append_row(s, s.strain, H5T_NATIVE_DOUBLE, &strain, {}, object + "/strain");
    append_row(s, s.time, H5T_NATIVE_DOUBLE, &time, {}, object + "/time");
    append_row(s, s.step, H5T_NATIVE_INT64, &step64, {}, object + "/step");
    ++s.n;
  }
};

H5mdWriter::H5mdWriter(const std::string& path, const std::string& creator_version) : impl_(new Impl) {
  // HDF5 would otherwise print its own stack to stderr for failures that we report (or expect, like H5Lexists).
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Impl& m = *impl_;
  m.path = path;
  m.file = Hid(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!m.file.valid()) m.fail("cannot create file", "");

  Hid h5md = m.open_or_create_group({"h5md"});
  m.write_int_attribute(h5md.get(), "version", {1, 1}, false, H5T_STD_I32LE, "/h5md");
  Hid creator = m.open_or_create_group({"h5md", "creator"});
  m.write_string_attribute(creator.get(), "name", {"stribeck"}, true, "/h5md/creator");
  m.write_string_attribute(creator.get(), "version", {creator_version}, true, "/h5md/creator");
  // H5MD requires an author name; the login name is the best we know without asking.
  const char* user = std::getenv("USER");
  if (!user || !*user) user = std::getenv("LOGNAME");
  Hid author = m.open_or_create_group({"h5md", "author"});
  m.write_string_attribute(author.get(), "name", {user && *user ? user : "unknown"}, true, "/h5md/author");
}

H5mdWriter::~H5mdWriter() {
  if (!impl_) return;
  impl_->series.clear();
  impl_->file.reset();
}

const std::string& H5mdWriter::path() const { return impl_->path; }

void H5mdWriter::write_parameters(const std::string& resolved_scene_toml,
                                  const std::vector<std::pair<std::string, double>>& numbers) {
  Impl& m = *impl_;
  Hid g = m.open_or_create_group({"parameters"});
  {
    Hid type = Impl::string_type();
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid ds = m.create_dataset(g.get(), "scene", type.get(), space.get(), "/parameters/scene");
    const char* text = resolved_scene_toml.c_str();
    if (H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0)
      m.fail("cannot write dataset", "/parameters/scene");
  }
  for (const auto& nv : numbers) {
    std::vector<std::string> parts = m.parts_of(nv.first, false);
    parts.insert(parts.begin(), "parameters");
    Hid parent = m.parent_group(parts);
    m.write_scalar_double(parent.get(), parts.back(), nv.second, join_path(parts));
  }
}

void H5mdWriter::write_box(const Vec3& lengths) {
  Impl& m = *impl_;
  const std::string object = "/particles/all/box";
  Hid box = m.open_or_create_group({"particles", "all", "box"});
  m.write_int_attribute(box.get(), "dimension", {3}, true, H5T_STD_I32LE, object);
  m.write_string_attribute(box.get(), "boundary", {"periodic", "periodic", "periodic"}, false, object);
  const hsize_t three = 3;
  Hid space(H5Screate_simple(1, &three, nullptr), H5Sclose);
  Hid ds = m.create_dataset(box.get(), "edges", H5T_IEEE_F64LE, space.get(), object + "/edges");
  const double edges[3] = {lengths.x(), lengths.y(), lengths.z()};
  if (H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges) < 0)
    m.fail("cannot write dataset", object + "/edges");
}

void H5mdWriter::write_radius(const std::vector<double>& radius) {
  Impl& m = *impl_;
  const std::string object = "/particles/all/radius/value";
  Hid g = m.open_or_create_group({"particles", "all", "radius"});
  const hsize_t n = radius.size();
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Hid ds = m.create_dataset(g.get(), "value", H5T_IEEE_F64LE, space.get(), object);
  if (n > 0 && H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, radius.data()) < 0)
    m.fail("cannot write dataset", object);
}

void H5mdWriter::append_positions(long step, double time, double strain, const std::vector<Vec3>& x) {
  if (x.empty()) impl_->fail_usage("no particles to write in", "/particles/all/position");
  impl_->append("particles/all/position", false, step, time, strain, x.front().data(), {x.size(), 3});
}

void H5mdWriter::append_positions(long step, double time, double strain, const std::vector<Vec3>& x, double offset) {
  append_positions(step, time, strain, x);
  impl_->append("particles/all/lees_edwards_offset", false, step, time, strain, &offset, {});
}

void H5mdWriter::append_observable(const std::string& name, long step, double time, double strain, double value) {
  impl_->append(name, true, step, time, strain, &value, {});
}

void H5mdWriter::append_observable(const std::string& name, long step, double time, double strain,
                                   const std::vector<double>& values) {
  if (values.empty()) impl_->fail_usage("empty vector for observable", "/observables/" + name);
  impl_->append(name, true, step, time, strain, values.data(), {values.size()});
}

void H5mdWriter::write_attribute(const std::string& group_path, const std::string& name, const std::string& value) {
  Impl& m = *impl_;
  const std::vector<std::string> parts = m.parts_of(group_path, true);
  const std::string object = join_path(parts);
  Hid obj = m.open_object(parts);
  m.write_string_attribute(obj.get(), name, {value}, true, object);
}

void H5mdWriter::write_attribute(const std::string& group_path, const std::string& name, long value) {
  Impl& m = *impl_;
  const std::vector<std::string> parts = m.parts_of(group_path, true);
  const std::string object = join_path(parts);
  Hid obj = m.open_object(parts);
  m.write_int_attribute(obj.get(), name, {value}, true, H5T_STD_I64LE, object);
}

void H5mdWriter::flush() {
  if (H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL) < 0) impl_->fail("cannot flush file", "");
}

}  // namespace stribeck
