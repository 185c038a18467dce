// docs/model.md §7.3: the PETSc backend agrees with CHOLMOD on assembled resistance systems, recovers a
// manufactured solution, and rejects bad names before a run starts.
#define CATCH_CONFIG_EXTERNAL_INTERFACES  // for the listener that finalises PETSc
#include <catch2/catch.hpp>

#ifdef STRIBECK_HAVE_PETSC

#include <petscsys.h>

#include <cmath>
#include <memory>
#include <random>

#include "assembly/assembler.hpp"
#include "engine/interactions.hpp"
#include "geometry/configuration_generator.hpp"
#include "solver/cholmod_solver.hpp"
#include "solver/petsc_session.hpp"
#include "solver/petsc_solver.hpp"
#include "solver/refinement.hpp"
#include "solver/rigid_body_modes.hpp"
#include "both_backends.hpp"
#include "test_support.hpp"

using namespace stribeck;
using Catch::Matchers::Contains;

namespace {

using testing::ensure_petsc;
using testing::petsc_session;

struct PetscFinalizer : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testRunEnded(const Catch::TestRunStats&) override { petsc_session().reset(); }
};


PetscSolverOptions petsc(const std::string& pc, double rtol, const std::string& extra = "") {
  PetscSolverOptions o;
  o.ksp = "cg";
  o.pc = pc;
  o.rtol = rtol;
  o.petsc_options = extra;
  return o;
}

// κ(A) from the Lanczos tridiagonal that unpreconditioned CG builds as it runs (PETSc's
// KSPComputeExtremeSingularValues): run to 1e-12 its extreme Ritz values have converged to λmax and
// λmin. Ritz values lie inside the spectrum, so this slightly underestimates κ, never overestimates it.
double condition_estimate(const SymmetricCsc& A, const Eigen::VectorXd& b) {
  PetscSolverOptions o = petsc("none", 1e-12, "-ksp_max_it 100000");
  o.estimate_extremes = true;
  PetscSolver solver(o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  solver.solve(A, b.data(), x.data());
  const auto [largest, smallest] = solver.extreme_singular_values();
  REQUIRE(smallest > 0);
  return largest / smallest;
}

Eigen::VectorXd cholmod_solution(const SymmetricCsc& A, const Eigen::VectorXd& b) {
  CholmodSolver solver(CholmodOptions{});
  Eigen::VectorXd x(A.n);
  solver.solve(A, b.data(), x.data());
  return x;
}

bool have(const char* package) {
  PetscBool has = PETSC_FALSE;
  return PetscHasExternalPackage(package, &has) == 0 && has;
}

// The binary also passes under mpirun, where ICC becomes ICC per rank and descriptions name the ranks.
std::string icc_text() { return PetscSession::size() > 1 ? "bjacobi/icc" : "icc"; }
std::string ranks_text() {
  return PetscSession::size() > 1 ? " ranks=" + std::to_string(PetscSession::size()) : "";
}

std::vector<std::string> preconditioners() {
  std::vector<std::string> pcs = {"pbjacobi", "jacobi", "icc", "bjacobi", "gamg", "cholesky"};
  if (have("hypre")) pcs.push_back("hypre");
  return pcs;
}

}  // namespace

CATCH_REGISTER_LISTENER(PetscFinalizer)

TEST_CASE("every PETSc preconditioner agrees with CHOLMOD within rtol times the condition number", "[petsc]") {
  ensure_petsc();
  const double rtol = 1e-10;
  for (double phi : {0.45, 0.62}) {
    testing::AssembledSystem s(phi, 400, 2.0, 1e-2);
    const SymmetricCsc& A = s.assembler->matrix();
    const Eigen::VectorXd b = s.assembler->rhs();
    const Eigen::VectorXd reference = cholmod_solution(A, b);
    const double kappa = condition_estimate(A, b);
    INFO("phi = " << phi << ", condition estimate " << kappa);
    CHECK(kappa > 10);  // a real resistance problem, not the drag-only identity-like matrix
    for (const auto& pc : preconditioners()) {
      PetscSolver solver(petsc(pc, rtol));
      INFO(solver.describe());
      Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
      const SolveStats st = solver.solve(A, b.data(), x.data());
      CHECK(st.analyzed);
      CHECK(st.relative_residual <= rtol);
      CHECK((x - reference).norm() <= rtol * kappa * reference.norm());
    }
  }
}

TEST_CASE("PETSc recovers a manufactured solution, and a warm start from it needs no iterations", "[petsc]") {
  ensure_petsc();
  testing::AssembledSystem s(0.62, 400, 2.0, 1e-2);
  const SymmetricCsc& A = s.assembler->matrix();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd truth(A.n);
  for (int k = 0; k < A.n; ++k) truth[k] = g(rng);
  Eigen::VectorXd b(A.n);
  A.multiply(truth.data(), b.data());
  const double rtol = 1e-10;
  const double kappa = condition_estimate(A, b);
  for (const std::string pc : {"icc", "gamg", "cholesky"}) {
    PetscSolver solver(petsc(pc, rtol));
    INFO(solver.describe() << ", condition estimate " << kappa);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
    const SolveStats cold = solver.solve(A, b.data(), x.data());
    CHECK(cold.iterations > 0);
    CHECK((x - truth).norm() <= rtol * kappa * truth.norm());
    x = truth;
    const SolveStats warm = solver.solve(A, b.data(), x.data());
    CHECK(warm.iterations == 0);
    CHECK(warm.relative_residual <= rtol);
  }
}

TEST_CASE("PETSc rebuilds its matrix only on a pattern change and its preconditioner as asked", "[petsc]") {
  ensure_petsc();
  testing::AssembledSystem s(0.45, 100, 1.0, 1e-2);
  SymmetricCsc A = s.assembler->matrix();
  const Eigen::VectorXd b = s.assembler->rhs();
  PetscSolverOptions o = petsc("icc", 1e-9);
  o.reuse_preconditioner = 2;
  PetscSolver solver(o);
  CHECK(solver.describe() == "petsc cg+" + icc_text() + " rtol=1e-09 reuse=2" + ranks_text());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  CHECK(solver.solve(A, b.data(), x.data()).analyzed);
  for (int k = 0; k < 3; ++k) {
    for (double& v : A.values) v *= 1.01;  // new values, same pattern: still within the tolerance
    x.setZero();
    const SolveStats st = solver.solve(A, b.data(), x.data());
    CHECK_FALSE(st.analyzed);
    CHECK(st.relative_residual <= 1e-9);
  }
  CHECK(solver.matrix_builds() == 1);
  CHECK(solver.preconditioner_builds() == 2);  // built on solve 1, kept for solves 2 and 3, rebuilt on 4
  ++A.pattern_version;
  CHECK(solver.solve(A, b.data(), x.data()).analyzed);
  CHECK(solver.matrix_builds() == 2);
  CHECK(solver.preconditioner_builds() == 3);
  // b = 0: x = 0 exactly, where rtol·|b| = 0 would leave a KSP running to its iteration limit.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(A.n);
  const SolveStats st = solver.solve(A, zero.data(), x.data());
  CHECK(x.isZero(0));
  CHECK(st.relative_residual == 0);
}

TEST_CASE("PETSc describes itself by the types in use, defaults first", "[petsc]") {
  ensure_petsc();
  CHECK(PetscSolver(PetscSolverOptions{}).describe() == "petsc cg+" + icc_text() + " rtol=1e-08" + ranks_text());
  CHECK(PetscSolver(petsc("bjacobi", 1e-6)).describe() == "petsc cg+bjacobi/icc rtol=1e-06" + ranks_text());
  CHECK_THAT(PetscSolver(petsc("cholesky", 1e-6)).describe(), Contains("cg+cholesky("));
  // Options win over the names: the user's command line is the last word.
  CHECK(PetscSolver(petsc("icc", 1e-6, "-ksp_type minres -pc_type jacobi")).describe() ==
        "petsc minres+jacobi rtol=1e-06 mat=baij" + ranks_text());
}

TEST_CASE("PETSc options stay with the solver they were given to", "[petsc]") {
  ensure_petsc();
  testing::AssembledSystem s(0.55, 100, 2.0, 1e-2);
  const SymmetricCsc& A = s.assembler->matrix();
  const Eigen::VectorXd b = s.assembler->rhs();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  PetscSolver starved(petsc("none", 1e-10, "-ksp_max_it 3"));
  CHECK_THROWS_WITH(starved.solve(A, b.data(), x.data()), Contains("DIVERGED_ITS") && Contains("did not converge"));
  PetscSolver normal(petsc("none", 1e-10));
  x.setZero();
  CHECK(normal.solve(A, b.data(), x.data()).iterations > 3);
}

TEST_CASE("unknown PETSc names and bad options fail when the solver is made, naming the culprit", "[petsc]") {
  ensure_petsc();
  CHECK_THROWS_WITH(PetscSolver(petsc("nosuchpc", 1e-8)),
                    Contains("solver.pc = \"nosuchpc\"") && Contains("unknown PETSc PC type") && Contains("gamg"));
  PetscSolverOptions o;
  o.ksp = "nosuchksp";
  CHECK_THROWS_WITH(PetscSolver(o), Contains("solver.ksp = \"nosuchksp\"") && Contains("unknown PETSc KSP type"));
  CHECK_THROWS_WITH(PetscSolver(petsc("icc", 1e-8, "-pc_type badpc")), Contains("badpc"));
}

// Stress control's velocity V0 + γ̇ V1 (docs/model.md §5.10): two CG solves, each at rtol against its own
// right-hand side, combined where b0 + γ̇ b1 nearly cancels. The combination misses rtol against the sum by
// about the cancellation factor; refinement brings it back within rtol in one or two rounds.
TEST_CASE("refinement restores the residual of a cancelling combination of solves", "[petsc][stress-control]") {
  ensure_petsc();
  testing::AssembledSystem s(0.55, 200, 2.0, 1e-2);
  const SymmetricCsc& A = s.assembler->matrix();
  const double rtol = 1e-8, rate = 2.0;
  const Eigen::VectorXd b1 = s.assembler->rhs();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::VectorXd noise(A.n);
  for (int k = 0; k < A.n; ++k) noise[k] = normal(rng);
  // |b| is 10⁻³ of |b0| + γ̇ |b1|.
  const Eigen::VectorXd b0 = -rate * b1 + 1e-3 * rate * b1.norm() / noise.norm() * noise;
  const Eigen::VectorXd b = b0 + rate * b1;
  PetscSolver solver(petsc("pbjacobi", rtol));
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(A.n), v1 = Eigen::VectorXd::Zero(A.n);
  REQUIRE(solver.solve(A, b0.data(), v0.data()).relative_residual <= rtol);
  REQUIRE(solver.solve_again(A, b1.data(), v1.data()).relative_residual <= rtol);
  Eigen::VectorXd v = v0 + rate * v1;
  const auto residual = [&] { return relative_residual(A, b.data(), v.data()); };
  const double combined = residual();
  INFO("combined residual " << combined);
  CHECK(combined > rtol);  // the failure refinement exists for (measured: 7·10⁻⁸)
  const SolveStats refined =
      refine_solution([&] { return solver.solve_again(A, b.data(), v.data()); }, residual, rtol);
  CHECK(refined.relative_residual <= rtol);
  CHECK(refined.relative_residual == Approx(residual()));
  CHECK(refined.iterations > 0);
  // Already within the limit: nothing is solved and nothing changes.
  const Eigen::VectorXd before = v;
  const SolveStats none = refine_solution([&] { return solver.solve_again(A, b.data(), v.data()); }, residual, rtol);
  CHECK(none.iterations == 0);
  CHECK(v == before);
}

TEST_CASE("rigid-body modes move no two particles relative to each other, and GAMG solves with them", "[petsc]") {
  ensure_petsc();
  testing::AssembledSystem s(0.55, 200, 2.0, 1e-2);
  std::vector<double> xyz;
  for (const Vec3& x : s.config.positions) xyz.insert(xyz.end(), {x.x(), x.y(), x.z()});
  const auto modes = rigid_body_modes(xyz);
  // The velocity of the material point c of particle i is v_i + ω_i × (c - x_i): under a rigid motion the same
  // for every particle, whatever c.
  const Vec3 c(1.5, -2.0, 7.25);
  for (const auto& m : modes) {
    auto at = [&](std::size_t i) {
      const Vec3 v(m[6 * i], m[6 * i + 1], m[6 * i + 2]), w(m[6 * i + 3], m[6 * i + 4], m[6 * i + 5]);
      return Vec3(v + w.cross(c - s.config.positions[i]));
    };
    for (std::size_t i = 1; i < s.config.positions.size(); ++i) CHECK((at(i) - at(0)).norm() <= 1e-12);
  }
  // The six are independent: their Gram matrix is non-singular.
  Eigen::Matrix<double, 6, 6> gram;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      gram(a, b) = Eigen::Map<const Eigen::VectorXd>(modes[a].data(), modes[a].size())
                       .dot(Eigen::Map<const Eigen::VectorXd>(modes[b].data(), modes[b].size()));
  CHECK(gram.determinant() > 1e-6 * gram.diagonal().prod());

  const SymmetricCsc& A = s.assembler->matrix();
  const Eigen::VectorXd b = s.assembler->rhs();
  const Eigen::VectorXd reference = cholmod_solution(A, b);
  PetscSolver solver(petsc("gamg", 1e-10));
  solver.set_block_points(xyz);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.n);
  CHECK(solver.solve(A, b.data(), x.data()).relative_residual <= 1e-10);
  CHECK((x - reference).norm() <= 1e-6 * reference.norm());
  xyz.resize(3 * 199);
  solver.set_block_points(xyz);
  x.setZero();
  CHECK_THROWS_WITH(solver.solve(A, b.data(), x.data()), Contains("199 points for 200 blocks"));
}

#endif  // STRIBECK_HAVE_PETSC
