// The scan's table, <output>/scan.csv and <output>/scan.h5: one row per point (the case, the varied keys,
// status, mean and error of η_r and its parts, N1, N2, contact number, sliding fraction, steps, retries, worst
// overlap, wall time, message). One column set written twice, so that the two files never disagree; the local
// runner and --collect both write it from the same Point records, so that their tables are the same.
#pragma once

#include <vector>

#include "app/scan_points.hpp"
#include "io/scan_file.hpp"

namespace stribeck {

// Through temporary files and renames: a reader, or a crash, never sees half a table. Throws
// std::runtime_error when a file cannot be written.
void write_tables(const ScanFile& scan, const std::vector<Point>& points);

}  // namespace stribeck
