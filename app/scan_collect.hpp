// `stribeck scan FILE --collect`: the table (scan.csv, scan.h5) from the point directories, as the local runner
// writes it from the same records, and the picture once no point is left to run. The job that ends a Slurm
// submission runs it; it can be run by hand at any time.
#pragma once

#include "app/scan.hpp"

namespace stribeck {

// Exit code: 0 the table is written, 1 it could not be written, 2 the scan file is refused.
int collect_scan(const ScanOptions& options);

}  // namespace stribeck
