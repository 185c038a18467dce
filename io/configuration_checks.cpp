#include "io/configuration_checks.hpp"

#include "geometry/lees_edwards_box.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

namespace stribeck {

namespace {

// Cells per side at most: keeps the cell key of three sides within 63 bits however large the box.
constexpr std::int64_t kMaxCellsPerSide = std::int64_t(1) << 20;

struct CellGrid {
  Vec3 box;
  std::int64_t n[3];

  CellGrid(const Vec3& lengths, double cut) : box(lengths) {
    for (int d = 0; d < 3; ++d) {
      const double cells = std::floor(lengths[d] / cut);
      n[d] = cells >= double(kMaxCellsPerSide) ? kMaxCellsPerSide : std::max<std::int64_t>(1, std::int64_t(cells));
    }
  }
  std::int64_t coordinate(const Vec3& x, int d) const {
    const auto c = static_cast<std::int64_t>(x[d] / box[d] * double(n[d]));
    return std::clamp<std::int64_t>(c, 0, n[d] - 1);  // a wrapped x can round to L itself
  }
  std::int64_t key(std::int64_t cx, std::int64_t cy, std::int64_t cz) const { return (cx * n[1] + cy) * n[2] + cz; }
  std::int64_t key_of(const Vec3& x) const { return key(coordinate(x, 0), coordinate(x, 1), coordinate(x, 2)); }
  // The distinct cells at offsets -1, 0, 1 along d (fewer when the box holds only one or two cells).
  std::vector<std::int64_t> around(std::int64_t c, int d) const {
    std::vector<std::int64_t> out;
    for (std::int64_t o = -1; o <= 1; ++o) {
      const std::int64_t k = ((c + o) % n[d] + n[d]) % n[d];
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    }
    return out;
  }
};


}  // namespace

double packing_limit(const std::vector<double>& radii) {
  const bool equal = std::all_of(radii.begin(), radii.end(), [&](double a) { return a == radii.front(); });
  return equal ? M_PI / std::sqrt(18.0) : 1.0;
}

std::optional<OverlappingPair> first_overlap(const Vec3& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                                             double offset, double tolerance) {
  LeesEdwardsBox periodic(box);
  periodic.set_offset(offset);
  if (x.empty()) return std::nullopt;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (2 * a[i] > box.minCoeff()) return OverlappingPair{i, i, box.minCoeff()};

  const double cut = 2 * *std::max_element(a.begin(), a.end());  // no pair overlaps farther apart than this
  const CellGrid grid(box, cut);
  std::vector<std::pair<std::int64_t, std::size_t>> by_cell(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) by_cell[i] = {grid.key_of(x[i]), i};
  std::sort(by_cell.begin(), by_cell.end());

  // i in file order and only partners j > i: the first i with any partner has no overlap with a smaller one.
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::optional<OverlappingPair> found;
    // Across the y boundary the neighbours sit shifted by the offset in x: the x cells are searched around
    // x_i ∓ Δ there. A set, since a small box reaches one cell by more than one way.
    std::set<std::int64_t> keys;
    const std::int64_t cy0 = grid.coordinate(x[i], 1);
    for (std::int64_t oy = -1; oy <= 1; ++oy) {
      const std::int64_t raw = cy0 + oy;
      const int shift = raw < 0 ? -1 : raw >= grid.n[1] ? 1 : 0;
      const std::int64_t cy = ((raw % grid.n[1]) + grid.n[1]) % grid.n[1];
      const Vec3 image = periodic.wrap(Vec3(x[i].x() - shift * periodic.offset(), x[i].y(), x[i].z()));
      for (std::int64_t cx : grid.around(grid.coordinate(image, 0), 0))
        for (std::int64_t cz : grid.around(grid.coordinate(x[i], 2), 2)) keys.insert(grid.key(cx, cy, cz));
    }
    for (const std::int64_t key : keys) {
      auto it = std::lower_bound(by_cell.begin(), by_cell.end(), std::make_pair(key, std::size_t(0)));
      for (; it != by_cell.end() && it->first == key; ++it) {
        const std::size_t j = it->second;
        if (j <= i || (found && j >= found->j)) continue;
        const double r = periodic.separation(x[i], x[j]).d.norm();
        if (r < a[i] + a[j] - tolerance) found = OverlappingPair{i, j, r};
      }
    }
    if (found) return found;
  }
  return std::nullopt;
}

}  // namespace stribeck
