// docs/model.md §7.3.2 with real ranks (`ctest -L mpi` runs this on 1, 2 and 3): each rank assembles only the
// pairs of its slab and hands PETSc its own rows; the solution every rank gets back must be the whole system's.
#if defined(STRIBECK_HAVE_PETSC)
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "both_backends.hpp"
#include "engine/simulation.hpp"
#include "geometry/slab_partition.hpp"
#include "io/scene_reader.hpp"
#include "run/initial_configuration.hpp"
#include "solver/cholmod_solver.hpp"
#include "solver/petsc_session.hpp"
#include "solver/petsc_solver.hpp"

using namespace stribeck;

// The sheared φ = 0.57 state at k_n = 10⁵ (contacts, pairs across the Lees–Edwards boundary), its system
// assembled whole by CHOLMOD's run on every rank, and in parts by the ranks.
TEST_CASE("a system assembled in parts by the ranks solves to the whole system's solution", "[mpi][petsc]") {
  testing::ensure_petsc();
  const int rank = PetscSession::rank(), ranks = PetscSession::size();
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml",
                                 {"particles.configuration=" + data, "particles.volume_fraction=0.5702910648706765",
                                  "flow.shear_rate=10", "contact.kn=1e5", "solver.backend=cholmod",
                                  "time.max_displacement=1e-2", "flow.strain=1", "flow.steady_from=0"});
  Simulation sim(scene, initial_configuration(scene));  // replicated: CHOLMOD needs the whole matrix
  sim.step();
  const std::vector<int> owner = slab_partition(sim.positions(), ranks);
  Assembler whole = sim.assembler(), part = sim.assembler();
  PairScope scope = pair_scope(sim.neighbours().pairs(), owner, rank);
  part.set_scope(std::move(scope.evaluated), std::move(scope.counted));
  AssemblyParameters p;
  p.shear_rate = sim.shear_rate();
  p.dt = 1e-3;
  for (Assembler* a : {&whole, &part}) {
    a->update_geometry(sim.box(), sim.positions(), sim.radii());
    a->assemble(p, sim.radii(), sim.velocity(), nullptr);
  }

  CholmodSolver direct{CholmodOptions{}};
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(whole.rhs().size());
  direct.solve(whole.matrix(), whole.rhs().data(), expected.data());

  PetscSolverOptions o;
  o.pc = "pbjacobi";
  o.rtol = 1e-12;
  PetscSolver distributed(o);
  REQUIRE(distributed.set_block_owners(owner));
  Eigen::VectorXd solved = Eigen::VectorXd::Zero(part.rhs().size());
  const SolveStats stats = distributed.solve(part.matrix(), part.rhs().data(), solved.data());
  INFO(ranks << " ranks, rank " << rank << ": " << distributed.describe());
  // The residual PETSc reports is the whole system's: checked against the whole matrix here.
  const double whole_residual = relative_residual(whole.matrix(), whole.rhs().data(), solved.data());
  CHECK(stats.relative_residual <= 1e-12);
  CHECK(whole_residual <= 1e-11);
  CHECK(std::abs(stats.relative_residual - whole_residual) <= 1e-3 * whole_residual + 1e-15);
  // Condition number ≈ 10⁴ here (dt k_n = 100 against a drag of 1), so the error is within 10⁴ rtol.
  CHECK((solved - expected).norm() <= 1e-8 * expected.norm());

  // A second solve on other owners (a rebalance): the PETSc matrix is rebuilt in the new order.
  std::vector<int> shifted = owner;
  for (int& r : shifted) r = (r + 1) % ranks;
  Assembler moved = sim.assembler();
  PairScope scope2 = pair_scope(sim.neighbours().pairs(), shifted, rank);
  moved.set_scope(std::move(scope2.evaluated), std::move(scope2.counted));
  moved.update_geometry(sim.box(), sim.positions(), sim.radii());
  moved.assemble(p, sim.radii(), sim.velocity(), nullptr);
  distributed.set_block_owners(shifted);
  Eigen::VectorXd again = Eigen::VectorXd::Zero(moved.rhs().size());
  distributed.solve(moved.matrix(), moved.rhs().data(), again.data());
  CHECK((again - expected).norm() <= 1e-8 * expected.norm());
}
#endif
