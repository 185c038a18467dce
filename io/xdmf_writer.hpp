// An XDMF description of a results file, so that ParaView opens the particle snapshots of results.h5 without
// a plugin: a temporal collection of Polyvertex grids, one per position frame, with the radius as a point
// attribute. The XML only points into the HDF5 file (one slab of /particles/all/position/value per frame), so
// it is small and is written once, after the run, from what the file actually holds. It is written for VTK's
// Xdmf3 readers (ParaView's default for .xdmf); the legacy "XDMF Reader" does not take its slab syntax.
#pragma once

#include <string>

namespace stribeck {

// Reads the frame count, N and the frame times of `h5_path` (the H5MD layout of io/h5md_writer.hpp) and writes
// `xdmf_path` through a temporary file and a rename. The HDF5 file is referred to by a path relative to the
// XDMF file's directory when both share it. Throws std::runtime_error naming the file and what is missing.
void write_particles_xdmf(const std::string& h5_path, const std::string& xdmf_path);

}  // namespace stribeck
