// solver.backend = "auto" (docs/model.md §7.3): the iterative solver first, the direct one where it fails or costs
// more (solver/fallback_solver.hpp), and the size rule that picks the iterative path (engine/solver_factory.hpp).
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/solver_factory.hpp"
#include "tests/binary_runner.hpp"
#include "solver/fallback_solver.hpp"

using namespace stribeck;

namespace {
// A stand-in solver: x = b / 2 (the solution for A = 2I), reporting `iterations`, throwing while `fail` is set.
struct Scripted : LinearSolver {
  std::string name;
  int iterations = 10;
  bool fail = false;
  int calls = 0, afresh = 0;
  explicit Scripted(std::string n) : name(std::move(n)) {}
  std::string describe() const override { return name; }
  SolveStats solve(const SymmetricCsc& A, const double* b, double* x) override {
    ++calls;
    if (fail) throw std::runtime_error(name + " did not converge");
    for (int i = 0; i < A.n; ++i) x[i] = 0.5 * b[i];
    SolveStats s;
    s.iterations = iterations;
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }
  void start_afresh() override { ++afresh; }
};

SymmetricCsc twice_identity(int n) {
  SymmetricCsc A;
  A.n = n;
  for (int i = 0; i <= n; ++i) A.colptr.push_back(i);
  for (int i = 0; i < n; ++i) {
    A.rowind.push_back(i);
    A.values.push_back(2.0);
  }
  return A;
}

struct Pair {
  Scripted* iterative;
  Scripted* direct;
  std::unique_ptr<FallbackSolver> solver;
};
Pair make(const FallbackSolver::Limits& limits) {
  auto it = std::make_unique<Scripted>("cg"), di = std::make_unique<Scripted>("cholesky");
  Pair p{it.get(), di.get(), nullptr};
  p.solver = std::make_unique<FallbackSolver>(std::move(it), std::move(di), limits, "test");
  return p;
}
}  // namespace

TEST_CASE("auto: a system the iterative solver fails goes to the direct one; three failures switch until afresh",
          "[solver][auto]") {
  FallbackSolver::Limits limits;
  limits.switch_after = 3;
  Pair p = make(limits);
  const SymmetricCsc A = twice_identity(4);
  const double b[4] = {1, 2, 3, 4};
  double x[4] = {0, 0, 0, 0};
  p.iterative->fail = true;
  for (int k = 0; k < 5; ++k) {
    const SolveStats s = p.solver->solve(A, b, x);
    CHECK(s.relative_residual <= 1e-15);  // solved, by the direct solver
    CHECK(x[3] == 2.0);
  }
  CHECK(p.iterative->calls == 3);  // tried three times, then not again
  CHECK(p.direct->calls == 5);
  CHECK(p.solver->fallbacks() == 3);
  p.iterative->fail = false;
  p.solver->start_afresh();  // a checkpoint: the iterative solver is tried again
  p.solver->solve(A, b, x);
  CHECK(p.iterative->calls == 4);
  CHECK(p.direct->calls == 5);
  CHECK(p.iterative->afresh == 1);
  CHECK(p.direct->afresh == 1);
}

TEST_CASE("auto: iterative solves above the break-even iteration count switch to the direct solver", "[solver][auto]") {
  FallbackSolver::Limits limits;
  limits.window = 5;
  limits.break_even_iterations = 100;
  const SymmetricCsc A = twice_identity(3);
  const double b[3] = {1, 1, 1};
  double x[3] = {0, 0, 0};
  SECTION("below it: the iterative solver throughout") {
    Pair p = make(limits);
    p.iterative->iterations = 100;
    for (int k = 0; k < 20; ++k) p.solver->solve(A, b, x);
    CHECK(p.iterative->calls == 20);
    CHECK(p.direct->calls == 0);
  }
  SECTION("above it: the direct solver after the first window") {
    Pair p = make(limits);
    p.iterative->iterations = 101;
    for (int k = 0; k < 20; ++k) p.solver->solve(A, b, x);
    CHECK(p.iterative->calls == 5);
    CHECK(p.direct->calls == 15);
    CHECK_THAT(p.solver->describe(), Catch::Contains("101 iterations per solve (break-even 100)"));
  }
}

TEST_CASE("auto: the iterative path from 300 particles, its break-even count from the measured solver costs",
          "[solver][auto]") {
  SolverSection s;
  REQUIRE(s.backend == SolverBackend::automatic);
#ifdef STRIBECK_HAVE_PETSC
  CHECK_FALSE(auto_prefers_iterative(s, 299));
  CHECK(auto_prefers_iterative(s, 300));
#endif
  s.backend = SolverBackend::cholmod;
  CHECK_FALSE(auto_prefers_iterative(s, 100000));
  // 304 iterations at N = 313 and 1592 at N = 2002 cost one factorization and solve (docs/performance.md §3).
  CHECK(break_even_iterations(313) == Approx(304));
  CHECK(break_even_iterations(2002) == Approx(1592).epsilon(0.01));
  // The planned particle count: the count, or φV over the mean volume of the species.
  ParticlesSection p;
  p.count = 500;
  CHECK(planned_particles(p) == 500);
  p.count = 0;
  p.box = {15, 15, 15};
  p.volume_fraction = 0.57;
  p.radii = {1.0, 1.4};
  p.volume_shares = {0.5, 0.5};
  CHECK(planned_particles(p) == Approx(313).margin(2));
  // Without PETSc running in the process, auto is CHOLMOD whatever the size.
  s.backend = SolverBackend::automatic;
  CHECK_THAT(make_solver(s, 1000)->describe(), Catch::StartsWith("cholmod"));
}

#ifdef STRIBECK_HAVE_PETSC
// The program starts PETSc when auto would take the iterative path, and summary.json says which path and why.
TEST_CASE("auto: the default scene (500 particles) runs on PETSc's CG and says so in summary.json", "[solver][auto]") {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("stribeck_auto_" + std::to_string(getpid()));
  fs::remove_all(out);
  const testing::BinaryResult r =
      testing::run_stribeck({"run", std::string(STRIBECK_SOURCE_DIR) + "/cases/default.toml", "--no-progress", "--set",
                             "flow.strain=0.01", "--set", "flow.steady_from=0", "--set", "output.directory=" + out.string()},
                            120);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json summary = nlohmann::json::parse(testing::slurp((out / "summary.json").string()));
  CHECK_THAT(summary["solver"].get<std::string>(), Catch::StartsWith("auto: petsc cg+pbjacobi"));
  CHECK_THAT(summary["solver"].get<std::string>(), Catch::Contains("N = 500 >= 300"));
  fs::remove_all(out);
}
#endif
