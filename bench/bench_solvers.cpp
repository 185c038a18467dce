// Solver comparison (docs/performance.md §3): capture the systems a real run solves, then solve each of them with
// every CHOLMOD and PETSc configuration, and report time per solve, iterations, true residual and the error
// against a CHOLMOD reference. Prints a table per size and writes a CSV for tools/plot_solver_comparison.py.
//   build/stribeck_bench_solvers [--scene FILE] [--sizes scene,2000] [--warmup W] [--steps S] [--out CSV]
//                                [--set section.key=value ...] [--budget SECONDS] [--max-it K]
//                                [--only cholmod|petsc] [--pcs pbjacobi,gamg,...] [-- PETSc options]
// gamg is run twice: with PETSc's default near-null space and with the particles' rigid-body motions ("rigid").
// Nothing here is asserted: speed is not a test.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "run/initial_configuration.hpp"
#include "engine/simulation.hpp"
#include "io/scene_reader.hpp"
#include "solver/cholmod_solver.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#include "solver/petsc_solver.hpp"
#endif

using namespace stribeck;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
  std::string scene = "cases/paper/phi057_log_decay.toml";
  std::vector<std::string> sizes{"scene", "2000"};  // "scene" = the scene's own N
  int warmup = 50;
  int steps = 10;
  std::string out = "bench-solvers.csv";
  std::vector<std::string> overrides;
  double budget = 20;  // seconds of timed solves per configuration and size
  int max_it = 5000;
  bool cholmod = true, petsc = true;
  std::vector<std::string> pcs{"none", "jacobi", "pbjacobi", "icc", "bjacobi", "gamg", "hypre", "cholesky"};
};

struct System {
  SymmetricCsc A;
  std::vector<double> b;
  std::vector<double> reference;
  std::vector<double> points;  // the particle centres the system was assembled at (x, y, z per particle)
};

struct Capture {
  int particles = 0;
  double box = 0;
  std::vector<System> systems;
  std::vector<double> before;  // the run's solution just before the first captured system: its warm start
  int patterns = 0;            // distinct sparsity patterns among the captured systems
  double seconds = 0;
};

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

double relative_error(const std::vector<double>& x, const std::vector<double>& ref) {
  double d = 0;
  for (std::size_t k = 0; k < x.size(); ++k) d += (x[k] - ref[k]) * (x[k] - ref[k]);
  const double r = norm(ref);
  return r > 0 ? std::sqrt(d) / r : std::sqrt(d);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Overrides that give N ≈ target at the scene's φ: a box scaled by (target/N0)^(1/3) when the scene
// gives a box, the count when it gives a count. An empty list means "the scene as it is".
std::vector<std::string> size_overrides(const Scene& base, int base_count, const Vec3& base_box, int target) {
  if (target <= 0 || std::abs(target - base_count) <= base_count / 100) return {};
  if (!base.particles.configuration.empty())
    throw std::runtime_error("the scene reads its configuration from a file, so its N (" +
                             std::to_string(base_count) + ") cannot be changed");
  if (base.particles.count > 0) return {"particles.count=" + std::to_string(target)};
  const double f = std::cbrt(static_cast<double>(target) / base_count);
  char buf[160];
  std::snprintf(buf, sizeof buf, "particles.box=[%.6g, %.6g, %.6g]", f * base_box.x(), f * base_box.y(),
                f * base_box.z());
  return {buf};
}

Capture capture(const Options& o, const std::string& size) {
  std::vector<std::string> overrides{"flow.shear_rate=10", "time.max_displacement=0.01", "solver.backend=cholmod"};
  overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
  Scene scene = read_scene(o.scene, overrides);
  if (size != "scene") {
    const Configuration base = initial_configuration(scene);
    auto more = size_overrides(scene, static_cast<int>(base.positions.size()), base.box, std::stoi(size));
    overrides.insert(overrides.end(), more.begin(), more.end());
    scene = read_scene(o.scene, overrides);
  }
  const auto t0 = Clock::now();
  const Configuration configuration = initial_configuration(scene);
  Simulation sim(scene, configuration);
  for (int k = 0; k < o.warmup; ++k) sim.step();
  Capture c;
  c.particles = static_cast<int>(configuration.positions.size());
  c.box = configuration.box.x();
  c.before.assign(sim.velocity().data(), sim.velocity().data() + sim.velocity().size());
  long last_version = std::numeric_limits<long>::min();
  for (int k = 0; k < o.steps; ++k) {
    System s;
    for (const Vec3& x : sim.positions()) s.points.insert(s.points.end(), {x.x(), x.y(), x.z()});
    sim.step();
    s.A = sim.assembler().matrix();
    s.b.assign(sim.assembler().rhs().data(), sim.assembler().rhs().data() + sim.assembler().rhs().size());
    if (s.A.pattern_version != last_version) ++c.patterns;
    last_version = s.A.pattern_version;
    c.systems.push_back(std::move(s));
  }
  c.seconds = seconds_since(t0);
  return c;
}

struct Variant {
  std::string backend;  // "cholmod" or "petsc"
  std::string label;
  CholmodOptions cholmod;
  bool reuse_analysis = true;
  std::string pc;
  double rtol = 0;
  bool rigid_modes = false;  // the rigid-body near-null space from the particle centres (for gamg)
};

struct Result {
  Variant config;
  int systems = 0;
  std::vector<double> ms, setup_ms, solve_ms, iterations;
  double max_residual = 0, max_error = 0;
  long analyses = 0;
  std::string status = "ok";
};

void record(Result& r, const SolveStats& stats, double seconds, const System& s, const std::vector<double>& x) {
  r.ms.push_back(1e3 * seconds);
  r.setup_ms.push_back(1e3 * (stats.seconds_analysis + stats.seconds_factorization));
  r.solve_ms.push_back(1e3 * stats.seconds_solve);
  r.iterations.push_back(stats.iterations);
  // Measured here, not taken from the backend, so that every configuration is judged by the same formula.
  r.max_residual = std::max(r.max_residual, relative_residual(s.A, s.b.data(), x.data()));
  r.max_error = std::max(r.max_error, relative_error(x, s.reference));
  if (stats.analyzed) ++r.analyses;
}

bool over_budget(const Result& r, double budget, std::size_t remaining) {
  double spent = 0;
  for (double t : r.ms) spent += 1e-3 * t;
  return remaining > 0 && spent > budget;
}

std::string budget_status(const Result& r, std::size_t total) {
  return "budget: " + std::to_string(r.ms.size()) + " of " + std::to_string(total) + " systems";
}

Result run_cholmod(const Variant& config, const Capture& c, double budget) {
  Result r;
  r.config = config;
  r.systems = static_cast<int>(c.systems.size());
  CholmodSolver solver(config.cholmod);
  std::vector<double> x(c.before.size());
  // Untimed first solve: in a run the analysis happens about once in 100-300 steps, so a fresh solver's
  // first analysis would overstate "reuse on"; "reuse off" pays it on every solve anyway.
  solver.solve(c.systems[0].A, c.systems[0].b.data(), x.data());
  // Versions no captured pattern has, so that each copy looks like a new pattern to the solver.
  static long fresh_version = std::numeric_limits<long>::max() / 2;
  SymmetricCsc copy;
  for (std::size_t k = 0; k < c.systems.size(); ++k) {
    const System& s = c.systems[k];
    const SymmetricCsc* A = &s.A;
    if (!config.reuse_analysis) {
      copy = s.A;
      copy.pattern_version = ++fresh_version;
      A = &copy;
    }
    const auto t0 = Clock::now();
    const SolveStats stats = solver.solve(*A, s.b.data(), x.data());
    record(r, stats, seconds_since(t0), s, x);
    if (over_budget(r, budget, c.systems.size() - k - 1)) {
      r.status = budget_status(r, c.systems.size());
      break;
    }
  }
  return r;
}

#ifdef STRIBECK_HAVE_PETSC
Result run_petsc(const Variant& config, const Capture& c, double budget, int max_it) {
  Result r;
  r.config = config;
  r.systems = static_cast<int>(c.systems.size());
  PetscSolverOptions o;
  o.ksp = "cg";
  o.pc = config.pc;
  o.rtol = config.rtol;
  o.petsc_options = "-ksp_max_it " + std::to_string(max_it);
  std::size_t k = 0;
  try {
    PetscSolver solver(o);
    // Untimed: builds the PETSc matrix and KSP for the first pattern, as the run did long before. Started
    // from the reference, so it costs one preconditioner setup and no iterations.
    std::vector<double> x = c.systems[0].reference;
    if (config.rigid_modes) solver.set_block_points(c.systems[0].points);
    solver.solve(c.systems[0].A, c.systems[0].b.data(), x.data());
    x = c.before;  // warm start as in a run: each solve starts from the previous system's solution
    for (; k < c.systems.size(); ++k) {
      const System& s = c.systems[k];
      const auto t0 = Clock::now();
      if (config.rigid_modes) solver.set_block_points(s.points);
      const SolveStats stats = solver.solve(s.A, s.b.data(), x.data());
      record(r, stats, seconds_since(t0), s, x);
      if (over_budget(r, budget, c.systems.size() - k - 1)) {
        r.status = budget_status(r, c.systems.size());
        break;
      }
    }
  } catch (const std::exception& e) {
    r.status = (r.ms.empty() && k == 0 ? "failed: " : "failed at system " + std::to_string(k) + ": ") +
               std::string(e.what());
  }
  return r;
}
#endif

std::vector<Variant> configurations(const Options& o) {
  std::vector<Variant> list;
  if (o.cholmod)
    for (bool reuse : {true, false})
      for (bool supernodal : {true, false})
        for (auto ordering : {CholmodOptions::Ordering::metis, CholmodOptions::Ordering::amd}) {
          Variant c;
          c.backend = "cholmod";
          c.cholmod.ordering = ordering;
          c.cholmod.supernodal = supernodal;
          c.reuse_analysis = reuse;
          c.label = std::string("cholmod ") + (ordering == CholmodOptions::Ordering::metis ? "metis" : "amd") +
                    (supernodal ? " supernodal" : " simplicial") + (reuse ? " reuse" : " reanalyse");
          list.push_back(c);
        }
#ifdef STRIBECK_HAVE_PETSC
  if (o.petsc)
    for (const std::string& pc : o.pcs)
      for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
        Variant c;
        c.backend = "petsc";
        c.pc = pc;
        c.rtol = rtol;
        char buf[64];
        std::snprintf(buf, sizeof buf, "cg+%s %.0e", pc.c_str(), rtol);
        c.label = buf;
        list.push_back(c);
        if (pc == "gamg") {
          c.rigid_modes = true;
          c.label += " rigid";
          list.push_back(c);
        }
      }
#endif
  return list;
}

std::string csv_quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch == '\n' ? ' ' : ch;
  }
  return out + "\"";
}

void print_header() {
  std::printf("%-36s %6s %9s %9s %9s %9s %7s %9s %9s %4s  %s\n", "configuration", "solved", "median ms", "min ms",
              "max ms", "setup ms", "iters", "residual", "error", "anl", "status");
}

void print_row(const Result& r) {
  std::printf("%-36s %3zu/%-2d %9.2f %9.2f %9.2f %9.2f %7.0f %9.1e %9.1e %4ld  %s\n", r.config.label.c_str(),
              r.ms.size(), r.systems, median(r.ms),
              r.ms.empty() ? NAN : *std::min_element(r.ms.begin(), r.ms.end()),
              r.ms.empty() ? NAN : *std::max_element(r.ms.begin(), r.ms.end()), median(r.setup_ms),
              median(r.iterations), r.ms.empty() ? NAN : r.max_residual, r.ms.empty() ? NAN : r.max_error, r.analyses,
              r.status.c_str());
  std::fflush(stdout);
}

void write_row(std::ofstream& csv, const Capture& c, const Result& r) {
  const Variant& g = r.config;
  const bool cm = g.backend == "cholmod";
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  csv << c.particles << ',' << 6 * c.particles << ',' << g.backend << ',' << csv_quote(g.label) << ','
      << (cm ? (g.cholmod.ordering == CholmodOptions::Ordering::metis ? "metis" : "amd") : "") << ','
      << (cm ? (g.cholmod.supernodal ? "supernodal" : "simplicial") : "") << ','
      << (cm ? (g.reuse_analysis ? "on" : "off") : "") << ',' << g.pc << ',' << (cm ? "" : num(g.rtol)) << ','
      << r.systems << ',' << r.ms.size() << ',' << num(median(r.ms)) << ','
      << num(r.ms.empty() ? NAN : *std::min_element(r.ms.begin(), r.ms.end())) << ','
      << num(r.ms.empty() ? NAN : *std::max_element(r.ms.begin(), r.ms.end())) << ',' << num(median(r.setup_ms))
      << ',' << num(median(r.solve_ms)) << ',' << num(median(r.iterations)) << ','
      << num(r.ms.empty() ? NAN : r.max_residual) << ',' << num(r.ms.empty() ? NAN : r.max_error) << ','
      << r.analyses << ',' << csv_quote(r.status) << '\n';
  csv.flush();
}

#ifdef STRIBECK_HAVE_PETSC
// Lanczos estimate of κ from unpreconditioned (and diagonally scaled) CG started at zero on the first
// system: the number that explains the iteration counts. A lower bound when CG stops early.
void print_condition(const Capture& c, int max_it) {
  for (const char* pc : {"none", "jacobi", "pbjacobi"}) {
    PetscSolverOptions o;
    o.ksp = "cg";
    o.pc = pc;
    o.rtol = 1e-10;
    o.estimate_extremes = true;
    o.petsc_options = "-ksp_max_it " + std::to_string(max_it);
    try {
      PetscSolver solver(o);
      std::vector<double> x(c.before.size(), 0.0);
      SolveStats stats;
      try {
        stats = solver.solve(c.systems[0].A, c.systems[0].b.data(), x.data());
      } catch (const std::exception&) {
        // Not converging still leaves the Lanczos estimate of the iterations done.
      }
      const auto [smax, smin] = solver.extreme_singular_values();
      std::printf("condition estimate, CG+%s from x = 0: sigma_max/sigma_min = %.3g / %.3g = %.3g (%d iterations)\n",
                  pc, smax, smin, smin > 0 ? smax / smin : NAN, stats.iterations);
    } catch (const std::exception& e) {
      std::printf("condition estimate, CG+%s: %s\n", pc, e.what());
    }
  }
}
#endif

void summarise(const std::vector<Result>& results, int particles) {
  const Result* direct = nullptr;
  const Result* iterative = nullptr;
  const double limit = Scene{}.solver.residual_limit;
  for (const Result& r : results) {
    if (r.ms.empty() || !(r.status == "ok" || r.status.rfind("budget", 0) == 0)) continue;
    const Result*& best = r.config.backend == "cholmod" ? direct : iterative;
    if (r.config.backend == "petsc" && !(r.max_residual <= limit)) continue;
    if (!best || median(r.ms) < median(best->ms)) best = &r;
  }
  if (direct) std::printf("N = %d: fastest CHOLMOD: %s, %.2f ms per solve\n", particles, direct->config.label.c_str(),
                          median(direct->ms));
  if (iterative)
    std::printf("N = %d: fastest PETSc meeting solver.residual_limit = %.0e: %s, %.2f ms per solve (%.2fx CHOLMOD)\n",
                particles, limit, iterative->config.label.c_str(), median(iterative->ms),
                direct ? median(iterative->ms) / median(direct->ms) : NAN);
}

}  // namespace

int main(int argc, char** argv) {
  bench::pin_one_thread(argv);
  Options o;
  std::vector<char*> petsc_args{argv[0]};
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "stribeck_bench_solvers: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--") {
      petsc_args.insert(petsc_args.end(), argv + k + 1, argv + argc);
      break;
    } else if (a == "--scene") o.scene = value();
    else if (a == "--steps") o.steps = std::stoi(value());
    else if (a == "--warmup") o.warmup = std::stoi(value());
    else if (a == "--out") o.out = value();
    else if (a == "--set") o.overrides.push_back(value());
    else if (a == "--budget") o.budget = std::stod(value());
    else if (a == "--max-it") o.max_it = std::stoi(value());
    else if (a == "--only") {
      const std::string which = value();
      o.cholmod = which == "cholmod";
      o.petsc = which == "petsc";
    } else if (a == "--sizes" || a == "--pcs") {
      std::vector<std::string>& into = a == "--sizes" ? o.sizes : o.pcs;
      into.clear();
      std::stringstream list(value());
      for (std::string item; std::getline(list, item, ',');)
        if (!item.empty()) into.push_back(item);
    } else {
      std::fprintf(stderr, "stribeck_bench_solvers: unknown argument %s (see the top of bench/bench_solvers.cpp)\n",
                   a.c_str());
      return 2;
    }
  }
  if (o.steps < 1 || o.warmup < 0) {
    std::fprintf(stderr, "stribeck_bench_solvers: need --steps >= 1 and --warmup >= 0\n");
    return 2;
  }
  petsc_args.push_back(nullptr);
#ifdef STRIBECK_HAVE_PETSC
  int petsc_argc = static_cast<int>(petsc_args.size()) - 1;
  char** petsc_argv = petsc_args.data();
  PetscSession session(&petsc_argc, &petsc_argv);
  if (PetscSession::size() > 1) {
    std::fprintf(stderr, "stribeck_bench_solvers: serial only (CHOLMOD is serial; compare like with like)\n");
    return 2;
  }
#endif

  std::ofstream csv(o.out);
  if (!csv) {
    std::fprintf(stderr, "stribeck_bench_solvers: cannot write %s\n", o.out.c_str());
    return 2;
  }
  csv << "particles,unknowns,backend,configuration,ordering,factor,analysis_reuse,pc,rtol,systems,solved,"
         "median_ms,min_ms,max_ms,median_setup_ms,median_solve_ms,median_iterations,max_residual,max_error,"
         "analyses,status\n";
  std::printf("scene %s at shear rate 10, max displacement 0.01; %d warm-up steps, %d captured systems; one thread;"
              " PETSc CG capped at %d iterations; %.0f s of timed solves per configuration at most\n",
              o.scene.c_str(), o.warmup, o.steps, o.max_it, o.budget);

  for (const std::string& size : o.sizes) {
    Capture c;
    try {
      c = capture(o, size);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stribeck_bench_solvers: size %s: %s\n", size.c_str(), e.what());
      return 2;
    }
    CholmodSolver reference({CholmodOptions::Ordering::metis, true});
    double reference_residual = 0;
    std::size_t nnz = 0;
    for (System& s : c.systems) {
      s.reference.assign(s.b.size(), 0.0);
      reference.solve(s.A, s.b.data(), s.reference.data());
      reference_residual = std::max(reference_residual, relative_residual(s.A, s.b.data(), s.reference.data()));
      nnz = std::max(nnz, s.A.values.size());
    }
    // How far a warm start begins from the answer: |x_k - x_{k-1}| / |x_k| between consecutive solutions.
    // Its cosine tells a fresh direction (near 0) from a velocity that flips each step (near -1).
    auto cosine = [](const std::vector<double>& u, const std::vector<double>& v) {
      double uv = 0;
      for (std::size_t k = 0; k < u.size(); ++k) uv += u[k] * v[k];
      return uv / (norm(u) * norm(v));
    };
    std::vector<double> change{relative_error(c.before, c.systems[0].reference)};
    std::vector<double> alignment{cosine(c.before, c.systems[0].reference)};
    for (std::size_t k = 1; k < c.systems.size(); ++k) {
      change.push_back(relative_error(c.systems[k - 1].reference, c.systems[k].reference));
      alignment.push_back(cosine(c.systems[k - 1].reference, c.systems[k].reference));
    }
    std::printf("\nN = %d (box %.4g, %d unknowns, %zu stored nonzeros, %d sparsity pattern%s in %zu systems); "
                "capture %.1f s; reference (CHOLMOD supernodal METIS) residual <= %.1e; warm start from the previous"
                " solution is off by %.2g (median relative difference, cosine %.2f)\n",
                c.particles, c.box, 6 * c.particles, nnz, c.patterns, c.patterns == 1 ? "" : "s", c.systems.size(),
                c.seconds, reference_residual, median(change), median(alignment));
#ifdef STRIBECK_HAVE_PETSC
    if (o.petsc) print_condition(c, o.max_it);
#endif
    print_header();
    std::vector<Result> results;
    std::string failed_pc;  // tighter tolerances of a PC that already failed would fail too
    for (const Variant& config : configurations(o)) {
      Result r;
      if (config.backend == "cholmod") {
        r = run_cholmod(config, c, o.budget);
      } else {
#ifdef STRIBECK_HAVE_PETSC
        if (config.pc == failed_pc) {
          r.config = config;
          r.systems = static_cast<int>(c.systems.size());
          r.status = "skipped: failed at a looser rtol";
        } else {
          r = run_petsc(config, c, o.budget, o.max_it);
          if (r.status.rfind("failed", 0) == 0) failed_pc = config.pc;
        }
#endif
      }
      print_row(r);
      write_row(csv, c, r);
      results.push_back(std::move(r));
    }
    summarise(results, c.particles);
  }
  std::printf("\nwrote %s\n", o.out.c_str());
  return 0;
}
