#include "app/scan_collect.hpp"

#include <filesystem>
#include <iostream>
#include <vector>

#include "app/scan_picture.hpp"
#include "app/scan_points.hpp"
#include "app/scan_table.hpp"

namespace stribeck {

int collect_scan(const ScanOptions& options) {
  ScanFile scan;
  if (!read_scan_or_report(options, scan)) return 2;
  std::vector<Point> points;
  std::size_t completed = 0, failed = 0, unfinished = 0;
  for (const ScanPoint& spec : scan.points) {
    const Point& p = points.emplace_back(point_on_disk(spec));
    completed += p.state == PointState::completed;
    failed += p.state == PointState::failed;
    unfinished += p.state != PointState::completed && p.state != PointState::failed;
  }
  try {
    std::filesystem::create_directories(scan.output);
    write_tables(scan, points);
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << scan.source << ": " << e.what() << "\n";
    return 1;
  }
  namespace fs = std::filesystem;
  std::cout << "scan " << scan.source << ": " << points.size() << " points, " << completed << " completed, " << failed
            << " failed";
  if (unfinished) std::cout << ", " << unfinished << " not finished";
  std::cout << "\ntable: " << (fs::path(scan.output) / "scan.csv").string() << ", "
            << (fs::path(scan.output) / "scan.h5").string() << "\n";
  if (!unfinished) draw_scan_picture(scan);
  return 0;
}

}  // namespace stribeck
