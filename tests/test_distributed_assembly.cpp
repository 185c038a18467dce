// docs/model.md §7.3.2: distributed assembly. Each rank evaluates only the pairs touching its slab's particles;
// its rows of the matrix and right-hand side must then equal those of the whole assembly entry by entry, and
// the sums over the pairs each rank counts must add up to the whole. Checked here on one process by playing
// every rank of 1, 2 and 3 in turn; `ctest -L mpi` checks the same with real ranks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "engine/microstructure.hpp"
#include "engine/simulation.hpp"
#include "engine/stress.hpp"
#include "geometry/slab_partition.hpp"
#include "io/scene_reader.hpp"
#include "run/initial_configuration.hpp"

using namespace stribeck;

namespace {

// The sheared φ = 0.57 state at k_n = 10⁵ (contacts, sliding and sticking, pairs across the Lees–Edwards
// boundary), stepped twice so that the springs have histories.
std::unique_ptr<Simulation> sheared_state() {
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml",
                                 {"particles.configuration=" + data, "flow.shear_rate=10", "contact.kn=1e5",
                                  "solver.backend=cholmod", "time.max_displacement=1e-2", "particles.volume_fraction=0.5702910648706765", "flow.strain=1",
                                  "flow.steady_from=0"});
  auto sim = std::make_unique<Simulation>(scene, initial_configuration(scene));
  sim->step();
  sim->step();
  return sim;
}

void assemble_at(Assembler& a, const Simulation& sim) {
  a.update_geometry(sim.box(), sim.positions(), sim.radii());
  AssemblyParameters p;
  p.shear_rate = sim.shear_rate();
  p.dt = 1e-3;
  a.assemble(p, sim.radii(), sim.velocity(), nullptr);
}

struct Comparison {
  long entries = 0, differing = 0;
};

// Every matrix entry in a row of one of the rank's particles (both triangles: an entry (r, c) of the lower
// triangle is in rows r and c), and every right-hand side row of its particles.
Comparison compare_own_rows(const Assembler& whole, const Assembler& part, const std::vector<int>& owner, int rank) {
  Comparison out;
  const SymmetricCsc& A = whole.matrix();
  const SymmetricCsc& B = part.matrix();
  REQUIRE(A.rowind == B.rowind);
  for (int c = 0; c < A.n; ++c)
    for (int k = A.colptr[c]; k < A.colptr[c + 1]; ++k) {
      if (owner[A.rowind[k] / 6] != rank && owner[c / 6] != rank) continue;
      ++out.entries;
      if (A.values[k] != B.values[k]) ++out.differing;
    }
  for (Eigen::Index r = 0; r < whole.rhs().size(); ++r) {
    if (owner[r / 6] != rank) continue;
    ++out.entries;
    if (whole.rhs()[r] != part.rhs()[r]) ++out.differing;
  }
  return out;
}

}  // namespace

TEST_CASE("slab partition: equal counts in z, the same answer for the same positions", "[distributed]") {
  std::vector<Vec3> x;
  for (int k = 0; k < 10; ++k) x.emplace_back(0.1 * k, 0.0, 9.0 - k);  // z falls with the index
  const std::vector<int> owner = slab_partition(x, 3);
  // Sorted by z the particles are 9, 8, ..., 0; the k-th of them goes to rank ⌊3k/10⌋: slabs of 4, 3 and 3.
  const std::vector<int> expected{2, 2, 2, 1, 1, 1, 0, 0, 0, 0};
  CHECK(owner == expected);
  CHECK(slab_partition(x, 1) == std::vector<int>(10, 0));
  const std::vector<IndexPair> pairs{{0, 1}, {3, 4}, {4, 9}};
  const PairScope s1 = pair_scope(pairs, owner, 1);
  CHECK(s1.evaluated == std::vector<char>{0, 1, 1});
  CHECK(s1.counted == std::vector<char>{0, 1, 1});
  CHECK(s1.evaluated_pairs == 2);
}

TEST_CASE("each rank's rows of the distributed assembly equal the whole assembly's, entry by entry",
          "[distributed][assembly]") {
  const std::unique_ptr<Simulation> state = sheared_state();
  const Simulation& sim = *state;
  const long pairs = static_cast<long>(sim.assembler().pair_count());
  for (int ranks : {1, 2, 3}) {
    const std::vector<int> owner = slab_partition(sim.positions(), ranks);
    Assembler whole = sim.assembler();
    assemble_at(whole, sim);
    const StressBreakdown whole_stress = compute_stress(whole, sim.velocity(), sim.box().volume(), sim.shear_rate());
    const Microstructure whole_micro = measure_microstructure(whole, 0.01, static_cast<int>(sim.positions().size()));
    Eigen::VectorXd newton_point = sim.velocity();
    for (Eigen::Index k = 0; k < newton_point.size(); ++k) newton_point[k] *= 1.0 + 0.01 * std::sin(double(k));
    Assembler whole_newton = whole;
    whole_newton.relinearise(sim.radii(), newton_point, nullptr, false);
    Assembler whole_advanced = whole;
    whole_advanced.advance_histories(sim.velocity());

    Mat3 stress_sum = whole_stress.solvent;
    long contacts = 0, counted = 0, across_slabs = 0, across_lees_edwards = 0;
    std::vector<double> histories(whole.history_slots().size(), 0.0);
    for (int rank = 0; rank < ranks; ++rank) {
      INFO(ranks << " ranks, rank " << rank);
      PairScope scope = pair_scope(sim.neighbours().pairs(), owner, rank);
      for (std::size_t p = 0; p < scope.evaluated.size(); ++p) {
        if (!scope.evaluated[p]) continue;
        const IndexPair& ij = sim.neighbours().pairs()[p];
        if (owner[ij.i] != owner[ij.j]) ++across_slabs;
        if (whole.geometry(p).shift != 0) ++across_lees_edwards;
      }
      counted += std::count(scope.counted.begin(), scope.counted.end(), 1);
      Assembler part = sim.assembler();
      part.set_scope(scope.evaluated, scope.counted);
      assemble_at(part, sim);
      const Comparison c = compare_own_rows(whole, part, owner, rank);
      CHECK(c.entries > 0);
      CHECK(c.differing == 0);

      Assembler part_newton = part;
      part_newton.relinearise(sim.radii(), newton_point, nullptr, false);
      const Comparison n = compare_own_rows(whole_newton, part_newton, owner, rank);
      CHECK(n.differing == 0);

      const StressBreakdown s = compute_stress(part, sim.velocity(), sim.box().volume(), sim.shear_rate());
      stress_sum += s.total() - s.solvent;
      contacts += measure_microstructure(part, 0.01, static_cast<int>(sim.positions().size())).contacts;

      part.advance_histories(sim.velocity());
      const std::vector<double> slots = part.history_slots();
      for (std::size_t k = 0; k < slots.size(); ++k) histories[k] += slots[k];
    }
    INFO(ranks << " ranks");
    CHECK(counted == pairs);  // every pair counted on exactly one rank
    if (ranks > 1) CHECK(across_slabs > 0);
    CHECK(across_lees_edwards > 0);
    const Mat3 total = whole_stress.total();
    CHECK((stress_sum - total).norm() <= 1e-12 * total.norm());
    CHECK(contacts == whole_micro.contacts);
    CHECK(whole_micro.contacts > 0);
    // Each counted pair's history was advanced by the one rank that counts it, exactly as by the whole.
    CHECK(histories == whole_advanced.history_slots());
  }
}
