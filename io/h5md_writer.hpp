// Results file in the H5MD 1.1 layout (https://www.nongnu.org/h5md/), written with the serial HDF5 C API.
// Time series follow H5MD's time-dependent element: a group holding explicit step (int64), time and value
// datasets, extendible along the first axis, plus our own "strain" dataset of the same length. HDF5 stays out of
// this header so that users of the writer need no HDF5 include paths.
//
// Layout:
//   /h5md                       attribute version = [1, 1]; groups creator (name, version), author (name)
//   /parameters/scene           resolved scene TOML (variable-length UTF-8 string)
//   /parameters/<number>        scalar doubles (N, phi, box_x, ...)
//   /particles/all/box          attributes dimension = 3, boundary = ["periodic" x3]; dataset edges[3]
//   /particles/all/radius/value [N], time-independent (a value dataset rather than H5MD's bare dataset, so that
//                               every per-particle quantity is read the same way)
//   /particles/all/position     {step, time, strain}[n], value[n][N][3]
//   /particles/all/lees_edwards_offset  {step, time, strain}[n], value[n]: the offset Δ of each position frame
//   /observables/<name>         {step, time, strain}[n], value[n] or value[n][len]; <name> may be nested ("a/b")
//
// Every failure throws std::runtime_error naming the file and the HDF5 object. Data handed to flush() survives a
// crash of the process afterwards.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace stribeck {

class H5mdWriter {
 public:
  // Creates or truncates the file.
  H5mdWriter(const std::string& path, const std::string& creator_version);
  ~H5mdWriter();
  H5mdWriter(const H5mdWriter&) = delete;
  H5mdWriter& operator=(const H5mdWriter&) = delete;

  const std::string& path() const;

  // Once per file; number names may be nested like observable names.
  void write_parameters(const std::string& resolved_scene_toml,
                        const std::vector<std::pair<std::string, double>>& numbers);
  void write_box(const Vec3& lengths);
  void write_radius(const std::vector<double>& radius);

  // N is fixed by the first frame.
  void append_positions(long step, double time, double strain, const std::vector<Vec3>& x);
  // The same, with the frame's Lees–Edwards offset Δ (docs/model.md §2) in /particles/all/lees_edwards_offset.
  void append_positions(long step, double time, double strain, const std::vector<Vec3>& x, double offset);
  // A name is either a scalar or a vector series, and a series cannot sit inside another one's group.
  void append_observable(const std::string& name, long step, double time, double strain, double value);
  // len = values.size() is fixed by the first call.
  void append_observable(const std::string& name, long step, double time, double strain,
                         const std::vector<double>& values);

  // Attribute on the group or dataset at group_path (absolute or relative to "/"; "/" is the root), creating
  // missing groups; an existing attribute of that name is replaced.
  void write_attribute(const std::string& group_path, const std::string& name, const std::string& value);
  void write_attribute(const std::string& group_path, const std::string& name, long value);

  void flush();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stribeck
