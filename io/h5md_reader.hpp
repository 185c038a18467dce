// Reads back what a restart must carry over from an earlier results file: the particle snapshots.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace stribeck {

struct PositionFrame {
  long step = 0;
  double time = 0, strain = 0;
  std::vector<Vec3> x;
  // Δ of the frame (/particles/all/lees_edwards_offset); NaN in files written before it was recorded.
  double offset = std::numeric_limits<double>::quiet_NaN();
};

// The first `count` frames of /particles/all/position (fewer if the file has fewer).
std::vector<PositionFrame> read_position_frames(const std::string& path, std::size_t count);

// The first `count` values of /observables/<name>/<field> (value, step, time or strain; fewer if the file has
// fewer; none if it has no such series).
std::vector<double> read_observable_values(const std::string& path, const std::string& name, std::size_t count,
                                           const std::string& field = "value");

// What a results file holds of its particles: the box, the radii and the last position frame.
struct LastFrame {
  Vec3 box{0, 0, 0};
  std::vector<double> radii;
  PositionFrame frame;
};
LastFrame read_last_frame(const std::string& path);

}  // namespace stribeck
