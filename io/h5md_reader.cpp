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
}  // namespace

std::vector<PositionFrame> read_position_frames(const std::string& path, std::size_t count) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error("cannot open results file '" + path + "'");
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
  std::vector<PositionFrame> out(frames);
  for (std::size_t f = 0; f < frames; ++f) {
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
