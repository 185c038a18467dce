#include "io/h5md_reader.hpp"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>

namespace stribeck {

namespace {
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// Reads rows [0, rows) of a dataset whose first axis is time; `row` values per time.
template <class T>
std::vector<T> read_rows(hid_t file, const std::string& name, hid_t type, std::size_t rows, std::size_t row) {
  std::vector<T> out(rows * row);
  if (rows == 0) return out;
  Handle d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) throw std::runtime_error("cannot open dataset " + name);
  Handle space{H5Dget_space(d.id), H5Sclose};
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space.id, dims, nullptr);
  hsize_t start[3] = {0, 0, 0}, count[3] = {rows, rank > 1 ? dims[1] : 1, rank > 2 ? dims[2] : 1};
  H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle memory{H5Screate_simple(rank, count, nullptr), H5Sclose};
  if (H5Dread(d.id, type, memory.id, space.id, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error("cannot read dataset " + name);
  return out;
}
// Rows along the first axis of a dataset, 0 when it does not exist.
std::size_t rows_of(hid_t file, const std::string& name) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return 0;
  Handle d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) return 0;
  Handle space{H5Dget_space(d.id), H5Sclose};
  hsize_t dims[3] = {0, 0, 0};
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) < 1) return 0;
  return dims[0];
}

// Whether every group on the way to `name` exists (H5Lexists fails on a missing intermediate group).
bool exists(hid_t file, const std::string& name) {
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0;
}

hid_t open_results(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open results file '" + path + "'");
  return file;
}
}  // namespace

std::vector<double> read_observable_values(const std::string& path, const std::string& name, std::size_t count,
                                           const std::string& field) {
  Handle file{open_results(path), H5Fclose};
  const std::string dataset = "/observables/" + name + "/" + field;
  if (!exists(file.id, dataset)) return {};
  const std::size_t rows = std::min(count, rows_of(file.id, dataset));
  return read_rows<double>(file.id, dataset, H5T_NATIVE_DOUBLE, rows, 1);
}

LastFrame read_last_frame(const std::string& path) {
  LastFrame out;
  {
    Handle file{open_results(path), H5Fclose};
    for (const char* name : {"/particles/all/box/edges", "/particles/all/radius/value", "/particles/all/position/value"})
      if (!exists(file.id, name)) throw std::runtime_error("'" + path + "' has no " + name + ": not a results file of a run");
    const auto edges = read_rows<double>(file.id, "/particles/all/box/edges", H5T_NATIVE_DOUBLE, 3, 1);
    out.box = Vec3(edges[0], edges[1], edges[2]);
    out.radii = read_rows<double>(file.id, "/particles/all/radius/value", H5T_NATIVE_DOUBLE,
                                  rows_of(file.id, "/particles/all/radius/value"), 1);
  }
  const auto frames = read_position_frames(path, std::numeric_limits<std::size_t>::max());
  if (frames.empty()) throw std::runtime_error("'" + path + "' holds no position frame");
  out.frame = frames.back();
  if (out.frame.x.size() != out.radii.size())
    throw std::runtime_error("'" + path + "': the last position frame has " + std::to_string(out.frame.x.size()) +
                             " particles, the radii " + std::to_string(out.radii.size()));
  return out;
}

std::vector<PositionFrame> read_position_frames(const std::string& path, std::size_t count) {
  Handle file{open_results(path), H5Fclose};
  const std::string group = "/particles/all/position/";
  Handle d{H5Dopen2(file.id, (group + "value").c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) throw std::runtime_error("'" + path + "' has no " + group + "value");
  Handle space{H5Dget_space(d.id), H5Sclose};
  hsize_t dims[3] = {0, 0, 0};
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) != 3 || dims[2] != 3)
    throw std::runtime_error("'" + path + "': " + group + "value is not [frames][N][3]");
  const std::size_t frames = std::min<std::size_t>(count, dims[0]), n = dims[1];
  const auto steps = read_rows<long long>(file.id, group + "step", H5T_NATIVE_LLONG, frames, 1);
  const auto times = read_rows<double>(file.id, group + "time", H5T_NATIVE_DOUBLE, frames, 1);
  const auto strains = read_rows<double>(file.id, group + "strain", H5T_NATIVE_DOUBLE, frames, 1);
  const auto values = read_rows<double>(file.id, group + "value", H5T_NATIVE_DOUBLE, frames, 3 * n);
  const std::string offsets_name = "/particles/all/lees_edwards_offset/value";
  const std::size_t with_offset = exists(file.id, offsets_name) ? std::min(frames, rows_of(file.id, offsets_name)) : 0;
  const auto offsets = read_rows<double>(file.id, offsets_name, H5T_NATIVE_DOUBLE, with_offset, 1);
  std::vector<PositionFrame> out(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    if (f < with_offset) out[f].offset = offsets[f];
    out[f].step = static_cast<long>(steps[f]);
    out[f].time = times[f];
    out[f].strain = strains[f];
    out[f].x.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out[f].x[i] = Vec3(values[3 * (f * n + i)], values[3 * (f * n + i) + 1], values[3 * (f * n + i) + 2]);
  }
  return out;
}

}  // namespace stribeck
