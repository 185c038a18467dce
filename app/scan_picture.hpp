// The picture of a finished scan, <output>/scan.png beside its table: η_r with its error bars against the
// scanned variable, one curve per value of the other varied keys. Drawn by tools/plot_flow_curve.py (matplotlib),
// found beside an installed binary or in the source tree; without python3 or matplotlib the scan notes in
// one line that it skipped the picture, and the scan's outcome is unchanged.
#pragma once

#include "io/scan_file.hpp"

namespace stribeck {

void draw_scan_picture(const ScanFile& scan);

}  // namespace stribeck
