#include "geometry/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace stribeck {

NeighbourList::NeighbourList(std::function<double(double, double)> gap_range, double skin)
    : gap_range_(std::move(gap_range)), skin_(skin) {}

bool NeighbourList::within(const LeesEdwardsBox& box, const Vec3& xi, const Vec3& xj, double ai, double aj) const {
  const double cut = ai + aj + gap_range_(ai, aj) + skin_;
  return box.separation(xi, xj).d.squaredNorm() < cut * cut;
}

void NeighbourList::brute_force(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                                std::vector<IndexPair>& out) const {
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (within(box, x[i], x[j], a[i], a[j])) out.push_back({i, j});
}

// Cells at least max_cutoff wide. A neighbour across the y boundary sits in a column shifted by the
// Lees–Edwards offset, which is not a whole number of cells: search one extra column there.
void NeighbourList::cell_search(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                                std::vector<IndexPair>& out) const {
  const Vec3& L = box.lengths();
  int nc[3];
  double w[3];
  for (int k = 0; k < 3; ++k) {
    nc[k] = std::max(1, static_cast<int>(std::floor(L[k] / max_cutoff_)));
    w[k] = L[k] / nc[k];
  }
  auto cell_of = [&](const Vec3& p, int k) { return std::min(nc[k] - 1, std::max(0, static_cast<int>(p[k] / w[k]))); };
  const int total = nc[0] * nc[1] * nc[2];
  std::vector<int> head(total, -1), next(x.size(), -1);
  auto index = [&](int cx, int cy, int cz) { return (cz * nc[1] + cy) * nc[0] + cx; };
  for (int p = 0; p < static_cast<int>(x.size()); ++p) {
    const int c = index(cell_of(x[p], 0), cell_of(x[p], 1), cell_of(x[p], 2));
    next[p] = head[c];
    head[c] = p;
  }
  const double shift_cells = box.offset() / w[0];
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    const int cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
    candidates.clear();
    for (int dy = -1; dy <= 1; ++dy) {
      int ny = cy + dy;
      int lo = -1, hi = 1, base = cx;
      if (ny >= nc[1]) {
        // j's image above is displaced by +Δ: j itself sits near x_i - Δ.
        ny -= nc[1];
        base = cx - static_cast<int>(std::floor(shift_cells));
        lo = -2;
      } else if (ny < 0) {
        // j's image below is displaced by -Δ: j itself sits near x_i + Δ.
        ny += nc[1];
        base = cx + static_cast<int>(std::floor(shift_cells));
        hi = 2;
      }
      for (int dz = -1; dz <= 1; ++dz) {
        const int nz = ((cz + dz) % nc[2] + nc[2]) % nc[2];
        for (int dx = lo; dx <= hi; ++dx) {
          const int nx = ((base + dx) % nc[0] + nc[0]) % nc[0];
          for (int j = head[index(nx, ny, nz)]; j >= 0; j = next[j])
            if (j > i) candidates.push_back(j);
        }
      }
    }
    // Small boxes alias cells; sorting removes the duplicates and keeps the list ordered.
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (int j : candidates)
      if (within(box, x[i], x[j], a[i], a[j])) out.push_back({i, j});
  }
}

bool NeighbourList::build(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a) {
  double amax = 0;
  for (double r : a) amax = std::max(amax, r);
  max_cutoff_ = 2 * amax + gap_range_(amax, amax) + skin_;
  std::vector<IndexPair> fresh;
  fresh.reserve(pairs_.size() + x.size());
  const Vec3& L = box.lengths();
  if (L.x() < 3 * max_cutoff_ || L.y() < 3 * max_cutoff_ || L.z() < 3 * max_cutoff_)
    brute_force(box, x, a, fresh);
  else
    cell_search(box, x, a, fresh);
  const bool changed = !built_ || fresh != pairs_;
  pairs_.swap(fresh);
  displacement_.assign(x.size(), Vec3::Zero());
  strain_since_build_ = 0;
  built_ = true;
  ++builds_;
  return changed;
}

void NeighbourList::record_motion(const std::vector<Vec3>& step_displacement, double strain_increment) {
  for (std::size_t p = 0; p < displacement_.size(); ++p) displacement_[p] += step_displacement[p];
  strain_since_build_ += std::abs(strain_increment);
}

bool NeighbourList::needs_rebuild() const {
  if (!built_) return true;
  double dmax2 = 0;
  for (const Vec3& d : displacement_) dmax2 = std::max(dmax2, d.squaredNorm());
  return 2 * std::sqrt(dmax2) + strain_since_build_ * max_cutoff_ > skin_;
}

void NeighbourList::save(ArchiveWriter& out) const {
  std::vector<double> flat;
  flat.reserve(2 * pairs_.size());
  for (const IndexPair& p : pairs_) {
    flat.push_back(p.i);
    flat.push_back(p.j);
  }
  out.put(flat);
  out.put(displacement_);
  out.put(strain_since_build_);
  out.put(std::int64_t(builds_));
  out.put(built_);
  out.put(max_cutoff_);
}

void NeighbourList::restore(ArchiveReader& in) {
  const std::vector<double> flat = in.get_doubles();
  pairs_.resize(flat.size() / 2);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    pairs_[k] = {static_cast<int>(flat[2 * k]), static_cast<int>(flat[2 * k + 1])};
  displacement_ = in.get_vec3s();
  strain_since_build_ = in.get_double();
  builds_ = in.get_int();
  built_ = in.get_bool();
  max_cutoff_ = in.get_double();
}

}  // namespace stribeck
