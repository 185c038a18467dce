// time.contact_step = "consistent" (docs/model.md §5.12): the whole backward-Euler step, friction included, as one
// nonlinear problem. Checked on two spheres against closed forms and an independent force balance, the Newton
// matrix against finite differences of the step's residual, and Newton's local rate on a sheared φ = 0.57 state.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "run/initial_configuration.hpp"
#include "io/scene_reader.hpp"
#include "physics/contact_laws.hpp"
#include "physics/return_mapping.hpp"
#include "test_support.hpp"

using namespace stribeck;

namespace {

// Two unit spheres without lubrication (self drag only, so that the balance has a closed form), k_n = 10³,
// constant μ, the consistent step converged to 10⁻¹⁰ (its measure's round-off floor is about 2·10⁻¹¹ here),
// under each globalisation in turn (a section of the calling test for each).
Scene pair_scene(double mu) {
  Scene scene = testing::contact_scene(FrictionLaw::constant, mu);
  scene.interactions.erase("lubrication");
  scene.time.contact_step = ContactStep::consistent;
  scene.time.newton_tolerance = 1e-10;
  scene.time.consistent_globalisation = GENERATE(ConsistentGlobalisation::switching, ConsistentGlobalisation::merit);
  return scene;
}

struct PairStep {
  StepReport report;
  Eigen::VectorXd velocity, load;
  Vec3 d0, d1;           // separation at the start and at the end of the step
  Vec3 spring{0, 0, 0};  // the contact's spring after the step
  bool sliding = false, in_contact = false;
};

PairStep one_step(const Scene& scene, double gap, const Eigen::VectorXd& load) {
  const Configuration start = testing::two_spheres(gap);
  Simulation sim(scene, start);
  sim.set_shear_rate(0.0);
  sim.set_external_load(load);
  PairStep out;
  out.load = load;
  out.report = sim.step();
  out.velocity = sim.velocity();
  out.d0 = start.positions[1] - start.positions[0];
  out.d1 = sim.box().separation(sim.positions()[0], sim.positions()[1]).d;
  const auto h = testing::contact_history(sim.assembler(), 0);
  REQUIRE(h);
  out.spring = h->spring;
  out.sliding = h->sliding;
  out.in_contact = h->in_contact;
  return out;
}

// The end-of-step force balance computed from the positions the step produced, independently of the
// assembler: load - drag V + the Hertz force of the final separation along it + the spring force k_t ξ of the
// final spring (on i, torques about the contact point at the start of the step, docs/model.md §4.4).
Eigen::VectorXd balance(const Scene& scene, const PairStep& s) {
  const NormalContactParameters hertz{NormalLaw::hertz, contact_section(scene)->kn, contact_section(scene)->delta_c};
  const double kt = contact_section(scene)->kn / contact_section(scene)->delta_c;
  const double fn = normal_contact_force(contact_section(scene)->asperity_height - (s.d1.norm() - 2.0), hertz).force;
  const Vec3 n1 = s.d1.normalized(), n0 = s.d0.normalized(), ft = kt * s.spring;
  Eigen::VectorXd r = s.load;
  for (int i = 0; i < 2; ++i) {
    r.segment<3>(6 * i) -= s.velocity.segment<3>(6 * i);                    // 6πη0 a U, a = 1
    r.segment<3>(6 * i + 3) -= 4.0 / 3.0 * s.velocity.segment<3>(6 * i + 3);  // 8πη0 a³ Ω
  }
  r.segment<3>(0) += -fn * n1 + ft;
  r.segment<3>(3) += n0.cross(ft);
  r.segment<3>(6) += fn * n1 - ft;
  r.segment<3>(9) += n0.cross(ft);
  return r;
}

double hertz_deformation(const Scene& scene, double load) {
  return contact_section(scene)->delta_c * std::pow(load / contact_section(scene)->kn, 2.0 / 3.0);
}

}  // namespace

// Pressed by N and sheared by T (torques cancelling the contact's, so the pair cannot roll) from the Hertz
// deformation of N with no spring. With self drag alone, and F_t the friction force on i (along -y), sphere i
// moves by U_y = (T - F_t)/(1 - 2 dt F_n/r) (the pair tilts by dt (U_j - U_i)/r, and the normal force along the
// end-of-step direction pushes the spheres further apart in y) and turns by Ω_z = (3/4)(T - F_t); the slip
// velocity is w = -(T - F_t) q along y, q = 2/(1 - 2 dt F_n/r) + 1.5, and the spring after one step ξ = dt w.
// Sticking, F_t = k_t |ξ| gives F_t = T β/(1 + β) with β = dt k_t q; the contact slides when that exceeds μF_n,
// i.e. above T* = μ F_n (1 + β)/β, and then |F_t| = μF_n of the end of the step.
TEST_CASE("two spheres pressed and sheared at 10⁴ times the explicit step: stick below μF_n, slip above it",
          "[contact][consistent]") {
  const double mu = 0.5, N = 10.0;
  const Scene scene0 = pair_scene(mu);
  const double delta = hertz_deformation(scene0, N);
  const double delta_c = contact_section(scene0)->delta_c;
  const double kn_tangent = 1.5 * contact_section(scene0)->kn / delta_c * std::sqrt(delta / delta_c);
  // Explicit Euler on the normal law with self drag alone: stable below 2 / λ_max(R⁻¹ k b bᵀ) = 1/k.
  const double dt = 1e4 / kn_tangent;
  Scene scene = scene0;
  scene.time.dt = dt;
  const double kt = contact_section(scene)->kn / contact_section(scene)->delta_c;
  const double r0 = 2.0 + contact_section(scene)->asperity_height - delta;
  const double beta0 = dt * kt * (2.0 / (1.0 - 2.0 * dt * N / r0) + 1.5);
  const double threshold = mu * N * (1 + beta0) / beta0;
  // Above T* the pair slides by 2 dt (T - μF_n) in the step, which opens it by about the square over 2r: kept well
  // below the deformation, so that the contact stays loaded.
  for (double fraction : {0.5, 0.99, 1.01, 1.02}) {
    const double T = fraction * threshold;
    const PairStep s = one_step(scene, contact_section(scene)->asperity_height - delta, testing::squeeze_and_shear(N, T));
    const Eigen::VectorXd r = balance(scene, s);
    const double fn =
        normal_contact_force(contact_section(scene)->asperity_height - (s.d1.norm() - 2.0),
                             NormalContactParameters{NormalLaw::hertz, contact_section(scene)->kn, contact_section(scene)->delta_c})
            .force;
    const double ft = kt * s.spring.norm();
    INFO("T/T* = " << fraction << ": dt " << dt << ", Newton iterations " << s.report.newton_iterations
                   << ", residuals of the iterates " << s.report.newton_residuals.size() << ", F_n " << fn << ", |F_t| "
                   << ft << ", μF_n " << mu * fn << ", imbalance " << r.norm());
    REQUIRE_FALSE(s.report.newton_unconverged);
    CHECK(s.report.retries == 0);
    CHECK(r.norm() <= 1e-10 * s.load.norm());
    CHECK(s.in_contact);
    // The friction force opposes the drive: along -y on sphere i.
    CHECK(s.spring.normalized().dot(Vec3(0, -1, 0)) > 1 - 1e-9);
    const double beta = dt * kt * (2.0 / (1.0 - 2.0 * dt * fn / s.d1.norm()) + 1.5);
    if (fraction < 1) {
      CHECK_FALSE(s.sliding);
      CHECK(ft == Approx(T * beta / (1 + beta)).epsilon(1e-10));
      CHECK(ft < mu * fn);
    } else {
      CHECK(s.sliding);
      // Exact within the step; F_n recomputed from the moved positions carries their round-off (10⁻¹⁶ of a
      // coordinate of 20 against a deformation of 2·10⁻⁵).
      CHECK(ft == Approx(mu * fn).epsilon(1e-9));
    }
  }
}

// Pulled apart from a small deformation so far that backward Euler ends the step open: the step must carry no
// contact force at all (the linearised step ends attractive, tests/test_contact.cpp), so the spheres move with
// the load over their drag, and the contact's spring is gone.
TEST_CASE("a contact that opens within the consistent step carries no tensile force", "[contact][consistent]") {
  const double delta0 = 1e-4, pull = 200.0;
  Scene scene = pair_scene(0.5);
  scene.time.dt = 1e-4;
  Eigen::VectorXd load = testing::squeeze_and_shear(-pull, 0.3 * pull);
  const PairStep s = one_step(scene, contact_section(scene)->asperity_height - delta0, load);
  INFO("gap at the end " << s.d1.norm() - 2.0 << ", Newton iterations " << s.report.newton_iterations);
  REQUIRE_FALSE(s.report.newton_unconverged);
  CHECK(s.d1.norm() - 2.0 > contact_section(scene)->asperity_height);
  CHECK_FALSE(s.in_contact);
  CHECK(s.spring.norm() == 0);
  Eigen::VectorXd free = load;
  for (int i = 0; i < 2; ++i) free.segment<3>(6 * i + 3) *= 0.75;  // torque over the rotational drag 4/3
  CHECK((s.velocity - free).norm() <= 1e-12 * free.norm());
  CHECK(balance(scene, s).norm() <= 1e-12 * load.norm());
}

// And the mirror case: a pair that approaches from outside the contact range ends the step in contact with
// the Hertz force of its end-of-step gap balanced, without the predicted secant of docs/model.md §5.3, whether
// Newton's directions take the secant of a closing law (time.consistent_secants) or not.
TEST_CASE("a contact that closes within the consistent step balances the force of its end-of-step gap",
          "[contact][consistent]") {
  const double N = 50.0;
  Scene scene = pair_scene(0.5);
  scene.time.dt = 1e-2;
  scene.time.consistent_secants = GENERATE(true, false);
  const PairStep s = one_step(scene, 0.03, testing::squeeze_and_shear(N, 0.0));
  INFO("secants " << scene.time.consistent_secants << ", gap at the end " << s.d1.norm() - 2.0
                  << ", Newton iterations " << s.report.newton_iterations);
  REQUIRE_FALSE(s.report.newton_unconverged);
  CHECK(s.d1.norm() - 2.0 < contact_section(scene)->asperity_height);
  CHECK(s.in_contact);
  CHECK(balance(scene, s).norm() <= 1e-10 * N);
}

// The Newton matrix of the consistent step, -(A + C), is the derivative of the step's residual with the friction
// law solved exactly, R(V) = r(V, Π_c(k_t ξ(V))): at a solution of the friction law the elimination of λ gives
// the consistent tangent of the radial return whatever ρ (docs/model.md §5.12). Checked by central differences
// on two lubricated spheres with the log-decay law (μ follows the deformation, so dc/dF_n ≠ μ and the
// non-symmetric coupling is exercised), sticking, sliding, and either side of the transition.
namespace {

// The base motion of the pair: a squeeze and a slip along y; its slip speed sets where the friction law sits.
Eigen::VectorXd squeeze_and_slip(double slip_speed) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(12);
  v(0) = 0.02;
  v(6) = -0.02;
  v(1) = -0.5 * slip_speed;
  v(7) = 0.5 * slip_speed;
  v(5) = 0.01;
  return v;
}

// The Assembler of a two-sphere contact scene after assemble() at dt, shear rate 0; ξ_n = 0.
struct PairAssembly {
  Scene scene;
  std::vector<InteractionPtr> components;
  std::unique_ptr<Assembler> assembler;
  Configuration config;
  LeesEdwardsBox box;
  PairAssembly(double dt, double gap) : config(testing::two_spheres(gap)), box(config.box) {
    scene = testing::contact_scene(FrictionLaw::log_decay);
    contact_section(scene)->kn = 1e4;
    components = make_interactions(scene);
    std::vector<const PairInteraction*> raw;
    for (auto& c : components) raw.push_back(c.get());
    assembler = std::make_unique<Assembler>(raw);
    assembler->set_pairs(2, {IndexPair{0, 1}}, true);
    assembler->update_geometry(box, config.positions, config.radii);
    AssemblyParameters p;
    p.dt = dt;
    assembler->assemble(p, config.radii, Eigen::VectorXd::Zero(12), nullptr);
  }
  // λ solving the friction law at V: the plain return mapping with the limit of the end-of-step separation.
  std::vector<Vec3> exact_friction(const Eigen::VectorXd& v, double dt) const {
    const PairGeometry& g = assembler->geometry(0);
    const Vector12 pv = assembler->gather(0, v);
    PairGeometry at = g;
    at.d = g.d + dt * (pv.segment<3>(6) - pv.segment<3>(0));
    at.r = at.d.norm();
    at.n = at.d / at.r;
    at.h = at.r - g.ai - g.aj;
    const std::size_t c = components.size() - 1;  // the contact is made last
    const CoulombLimit limit = components[c]->coulomb_limit(at);
    const Vec3 trial = dt * (tangential_operator(g.n, g.ai, g.aj) * pv);
    return {return_mapping(trial, limit.limit, components[c]->spring_stiffness())};
  }
};
}  // namespace

TEST_CASE("the consistent step's Newton matrix is the derivative of its residual: stick, slip, transition",
          "[contact][consistent][tangent]") {
  const double dt = 1e-3, gap = 0.01 - 2e-4;
  PairAssembly pa(dt, gap);
  REQUIRE(pa.components.back()->spring_stiffness() > 0);
  Assembler& a = *pa.assembler;
  const auto motion = squeeze_and_slip;
  // The slip speed at which |k_t ξ| = c: found on the base motion by bisection of the branch.
  auto branch_at = [&](double slip_speed) {
    const Eigen::VectorXd v = motion(slip_speed);
    a.linearise_consistent(pa.config.radii, v, pa.exact_friction(v, dt), nullptr, 1.0, true);
    return a.friction_branches()[0];
  };
  double lo = 0, hi = 1.0;
  REQUIRE(branch_at(hi) == FrictionBranch::slip);
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (branch_at(mid) == FrictionBranch::slip ? hi : lo) = mid;
  }
  const double edge = hi;
  INFO("slip speed at the edge of the disc " << edge);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  struct Case {
    const char* name;
    double speed;
    FrictionBranch branch;
    double sign;  // 0: central differences; ±1: one-sided, along +δ or -δ (into the branch)
  };
  for (const Case& k : {Case{"stick", 0.3 * edge, FrictionBranch::stick, 0},
                        Case{"slip", 5 * edge, FrictionBranch::slip, 0},
                        Case{"edge, stick side", lo, FrictionBranch::stick, -1},
                        Case{"edge, slip side", hi, FrictionBranch::slip, +1}}) {
    const Eigen::VectorXd v = motion(k.speed);
    const std::vector<Vec3> lambda = pa.exact_friction(v, dt);
    a.linearise_consistent(pa.config.radii, v, lambda, nullptr, 1.0, true);
    REQUIRE(a.friction_branches()[0] == k.branch);
    const auto reduced = [&](const Eigen::VectorXd& x) {
      return a.consistent_residual(x, pa.exact_friction(x, dt)).balance;
    };
    // Check along the slip (the direction the branch decides on) and random directions.
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::VectorXd dir = Eigen::VectorXd::Zero(12);
      if (trial == 0) {
        dir(1) = -0.5;
        dir(7) = 0.5;
      } else {
        for (int i = 0; i < 12; ++i) dir(i) = g(rng);
      }
      Eigen::VectorXd product(12);
      a.matrix().multiply(dir.data(), product.data());
      if (a.has_coupling()) product += a.coupling() * dir;
      const Eigen::VectorXd newton = -product;
      // Small against the scales the laws vary on (δ/dt ≈ 0.2 for the normal law, the slip speed for the slip
      // direction), large against the round-off of the stiff Hertz force (k'_n · 10⁻¹⁶ r); one-sided into
      // the branch at its edge.
      const double eps = 1e-4;
      Eigen::VectorXd fd;
      if (k.sign == 0) {
        fd = (reduced(v + eps * dir) - reduced(v - eps * dir)) / (2 * eps);
      } else {
        // One-sided into the branch along the slip, second order from three points.
        const double s = trial == 0 ? k.sign : 0.0;
        if (s == 0) continue;
        const Eigen::VectorXd r0 = reduced(v), r1 = reduced(v + s * eps * dir), r2 = reduced(v + 2 * s * eps * dir);
        fd = s * (-3 * r0 + 4 * r1 - r2) / (2 * eps);
      }
      INFO(k.name << ", direction " << trial << ": |J d| " << newton.norm() << ", |difference| "
                  << (fd - newton).norm());
      CHECK((fd - newton).norm() <= 1e-4 * newton.norm());
    }
  }
}

// The potential globalisation rests on one identity: with the Coulomb limits frozen, the balance of the step (the
// friction forces the plain return mapping of the iterate) is minus the gradient of the step's potential Φ, so that
// every direction of the SPD matrix descends Φ. Checked by central differences of Φ's change along directions, on
// the sticking and the sliding contact and either side of the disc's edge, with the limit frozen below and above
// the end-of-step one.
TEST_CASE("the consistent step's potential: its slope along any direction is minus the balance, stick and slip",
          "[contact][consistent][potential]") {
  const double dt = 1e-3, gap = 0.01 - 2e-4;
  PairAssembly pa(dt, gap);
  Assembler& a = *pa.assembler;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  int sliding = 0, sticking = 0;
  // Φ is C¹ but its curvature jumps at the disc's edge (slip speed ≈ 0.05 here), where a central difference
  // straddling the edge errs by ε times the jump; the speeds stay clear of it.
  for (double slip_speed : {0.0, 1e-3, 0.3, 2.0}) {
    const Eigen::VectorXd v = squeeze_and_slip(slip_speed);
    for (double lag : {0.7, 1.0, 1.3}) {
      const std::vector<double> end_limits = a.coulomb_limits(v);
      REQUIRE(end_limits[0] > 0);
      a.freeze_coulomb_limits({lag * end_limits[0]});
      const std::vector<Vec3> lambda = a.spring_forces(v);
      a.linearise_consistent(pa.config.radii, v, lambda, nullptr, std::numeric_limits<double>::infinity(), false);
      (a.friction_branches()[0] == FrictionBranch::slip ? sliding : sticking) += 1;
      const Eigen::VectorXd r = a.consistent_residual(v, lambda).balance;
      for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd dir(12);
        for (int i = 0; i < 12; ++i) dir(i) = g(rng);
        const Assembler::PotentialLine line = a.potential_line(pa.config.radii, v, dir, nullptr);
        // Small against the scales the laws vary on (the deformation over dt, the elastic range of the spring
        // c/k_t over dt), large against the round-off of the stiff laws' energies: the gap r - a_i - a_j carries
        // 10⁻¹⁶ r, which the Hertz energy at δ = 2·10⁻⁴ turns into 10⁻⁹ of Φ, 5·10⁻⁵ of the slope at this ε.
        const double eps = 1e-5;
        const double slope = (a.potential_change(line, v, dir, eps) - a.potential_change(line, v, dir, -eps)) / (2 * eps);
        // The terms of r·d cancel in part; the tolerance is on their sum of magnitudes (about 10⁴ here).
        const double size = r.cwiseProduct(dir).cwiseAbs().sum();
        INFO("slip speed " << slip_speed << ", limit " << lag << " × the end-of-step one, direction " << trial
                           << ": slope " << slope << ", -r·d " << -r.dot(dir) << ", Σ|r_i d_i| " << size);
        CHECK(std::abs(slope + r.dot(dir)) <= 1e-7 * size);
      }
      a.freeze_coulomb_limits({});
    }
  }
  CHECK(sliding > 0);
  CHECK(sticking > 0);
}

// The linearised friction law is Newton's step on G(λ, ξ) = λ - Π_c((1 - ρ/k_t)λ + ρξ) = 0 for a fixed trial
// spring: sticking it lands on k_t ξ at once, whatever λ; sliding, from a friction force of the right size turned
// by θ off the solution, within O(θ²) (semi-smooth Newton on one contact), whatever ρ.
TEST_CASE("the augmented return mapping: its linearisation is Newton's step on the friction law",
          "[contact][consistent]") {
  const Vec3 n(1, 0, 0), along(0, 0.6, 0.8), across(0, 0.8, -0.6);
  const double kt = 2e6, c = 5.0;
  for (double rho : {2e6, 1e4, 10.0}) {
    const Vec3 xi_stick = 0.5 * c / kt * along;
    const AugmentedReturn stick = augmented_return(3.0 * c * across, xi_stick, n, c, kt, rho);
    // From far off (|λ| = 3c) z = (1 - ρ/k_t) λ + ρ ξ is inside the disc, a stick decision, only for ρ = k_t.
    if (rho == kt) {
      CHECK(stick.branch == FrictionBranch::stick);
      CHECK((stick.constant + stick.tangent * xi_stick - kt * xi_stick).norm() <= 1e-12 * c);
    }
    const AugmentedReturn near = augmented_return(kt * xi_stick + 1e-3 * c * across, xi_stick, n, c, kt, rho);
    REQUIRE(near.branch == FrictionBranch::stick);
    CHECK((near.constant + near.tangent * xi_stick - kt * xi_stick).norm() <= 1e-12 * c);
    for (double size : {1.0 + 1e-2, 3.0}) {  // |k_t ξ| / c: just beyond the edge, well beyond
      const Vec3 xi = size * c / kt * along;
      const Vec3 solution = return_mapping(xi, c, kt);
      CHECK(augmented_return(solution, xi, n, c, kt, rho).projected.isApprox(solution, 1e-12));
      for (double theta : {1e-2, 1e-4}) {
        const Vec3 lambda = c * (std::cos(theta) * along + std::sin(theta) * across);
        const AugmentedReturn lin = augmented_return(lambda, xi, n, c, kt, rho);
        REQUIRE(lin.branch == FrictionBranch::slip);
        const Vec3 next = lin.constant + lin.tangent * xi;
        INFO("ρ " << rho << ", |k_t ξ|/c " << size << ", θ " << theta << ": after one step "
                  << (next - solution).norm() / c);
        CHECK((next - solution).norm() <= theta * theta * c);
      }
    }
  }
}

// Near the solution Newton converges quadratically: on the sheared φ = 0.57 state at k_n = 10⁵, γ̂ = 10, the
// convergence measure of each iterate below 10⁻³ falls at least as its square (times a modest constant) until
// round-off. A per-step property: each of a few steps is checked on its own, no trajectory detail. The step is
// 2.35·10⁻⁶, a hundredth of the long step of docs/performance.md §6.3, where this Newton converges without
// halving; at the long step itself it does not (docs/model.md §5.12).
TEST_CASE("Newton on the consistent step converges quadratically near the solution on a sheared φ = 0.57 state",
          "[contact][consistent][newton]") {
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml",
                                 {"particles.configuration=" + data, "flow.shear_rate=10", "contact.kn=1e5",
                                  "time.dt=2.353e-6", "time.contact_step=consistent", "time.newton_tolerance=1e-8",
                                  "time.consistent_globalisation=merit",
                                  "flow.strain=1", "flow.steady_from=0"});
  Simulation sim(scene, initial_configuration(scene));
  int checked = 0;
  for (int step = 0; step < 3; ++step) {
    const StepReport report = sim.step();
    std::ostringstream log;
    for (double e : report.newton_residuals) log << e << " ";
    INFO("step " << step << ", retries " << report.retries << ", measures " << log.str());
    REQUIRE_FALSE(report.newton_unconverged);
    // The measure stops falling at 10⁻¹⁰-10⁻⁹ on this state (round-off of the stiff laws' residuals): the
    // check is on iterates well above that, where a linear rate of even 0.01 would fail it.
    const double floor = 2e-9;
    const std::vector<double>& e = report.newton_residuals;
    for (std::size_t k = 0; k + 1 < e.size(); ++k) {
      if (e[k] > 1e-3 || e[k] < 1e-7) continue;
      ++checked;
      CHECK(e[k + 1] <= 100 * e[k] * e[k] + floor);
    }
  }
  CHECK(checked >= 3);
}

// The same identity on many bodies: every pair of a sheared φ = 0.57 state at k_n = 10⁵ (contacts sticking and
// sliding, the barrier, van der Waals, lubrication, pairs across the Lees–Edwards boundary) linearised at once.
// The reduced residual takes each friction force from the plain return mapping at the end-of-step limit, as the
// two-sphere check does; the full Newton matrix (SPD part and coupling) must be its derivative along any direction.
TEST_CASE("the consistent step's full Newton matrix is the derivative of its residual on a sheared φ = 0.57 state",
          "[contact][consistent][tangent]") {
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml",
                                 {"particles.configuration=" + data, "flow.shear_rate=10", "contact.kn=1e5",
                                  "time.max_displacement=1e-3", "flow.strain=1", "flow.steady_from=0"});
  Simulation sim(scene, initial_configuration(scene));
  sim.step();  // the default step: springs loaded, a velocity of the sheared flow
  const auto components = make_interactions(scene);
  std::vector<const PairInteraction*> raw;
  for (const auto& c : components) raw.push_back(c.get());
  Assembler a(raw);
  const int n = static_cast<int>(sim.positions().size());
  a.set_pairs(n, sim.neighbours().pairs(), true);
  a.set_history_slots(sim.assembler().history_slots());
  a.update_geometry(sim.box(), sim.positions(), sim.radii());
  AssemblyParameters p;
  p.shear_rate = sim.shear_rate();
  p.dt = 1e-4;  // about 10 of the default steps here: springs beyond their limit, gaps closing and opening
  a.assemble(p, sim.radii(), sim.velocity(), nullptr);
  const Eigen::VectorXd v = sim.velocity();
  a.linearise_consistent(sim.radii(), v, a.spring_forces(v), nullptr, 1.0, true);
  int stick = 0, slip = 0;
  for (FrictionBranch b : a.friction_branches()) {
    if (b == FrictionBranch::stick) ++stick;
    if (b == FrictionBranch::slip) ++slip;
  }
  INFO("sticking " << stick << ", sliding " << slip);
  REQUIRE(stick > 0);
  REQUIRE(slip > 0);
  const auto reduced = [&](const Eigen::VectorXd& x) { return a.consistent_residual(x, a.spring_forces(x)).balance; };
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd dir(v.size());
    for (Eigen::Index k = 0; k < dir.size(); ++k) dir(k) = g(rng);
    dir *= v.norm() / dir.norm();
    Eigen::VectorXd product(v.size());
    a.matrix().multiply(dir.data(), product.data());
    if (a.has_coupling()) product += a.coupling() * dir;
    const Eigen::VectorXd newton = -product;
    // Central differences at steps 10⁻⁶ and 10⁻⁷ of the velocity's size, large against the stiff laws' round-off
    // (about 5·10⁻⁶ of |J d| at 10⁻⁸). A contact within that distance of a kink — the edge of its Coulomb disc,
    // its opening — makes the difference depend on the step: on this state one does at 10⁻⁶ along two of the
    // four directions (1.4 % of |J d|, all of it in one particle's torque), none at 10⁻⁷ (5·10⁻⁷). The smaller of
    // the two errors is checked.
    double error = std::numeric_limits<double>::infinity();
    for (double eps : {1e-6, 1e-7}) {
      const Eigen::VectorXd fd = (reduced(v + eps * dir) - reduced(v - eps * dir)) / (2 * eps);
      error = std::min(error, (fd - newton).norm() / newton.norm());
    }
    INFO("direction " << trial << ": |J d| " << newton.norm() << ", relative difference " << error);
    CHECK(error <= 1e-5);
  }
}
