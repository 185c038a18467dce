// `stribeck scan FILE --status`: every point done, running, failed or waiting, from the point directories and,
// for a scan submitted to Slurm, from squeue; each failed point with its message. Runs nothing.
#pragma once

#include "app/scan.hpp"

namespace stribeck {

// Exit code: 0, or 2 when the scan file is refused.
int show_scan_status(const ScanOptions& options);

}  // namespace stribeck
