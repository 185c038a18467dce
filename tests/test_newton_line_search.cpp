// time.newton_damping = "line_search": the step length along each exact-geometry Newton direction is the
// minimum of the step's potential, found from its slope -d·r(V), r the exact end-of-step residual.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "solver/line_search.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("line search: the full step while the potential falls, else the bracketed minimum", "[newton][line_search]") {
  int calls = 0;
  // Φ = (α - 0.3)²: regula falsi on a linear slope lands on the minimum with its first evaluation.
  auto linear = [&](double alpha) {
    ++calls;
    return 2.0 * (alpha - 0.3);
  };
  const LineSearchResult quadratic = line_search(linear, linear(0.0), linear(1.0));
  CHECK(quadratic.step == Approx(0.3).margin(1e-15));
  CHECK(quadratic.evaluations == 1);
  CHECK(calls == 3);

  // Φ = e^{5α} - 10α, minimum at ln 2 / 5: curved slope; the default stops at a quarter of |slope(0)|,
  // a tight one on the minimum itself.
  auto curved = [](double alpha) { return 5.0 * std::exp(5.0 * alpha) - 10.0; };
  const double minimum = std::log(2.0) / 5.0;
  const LineSearchResult loose = line_search(curved, curved(0.0), curved(1.0));
  CHECK(loose.step > 0);
  CHECK(loose.step < 1);
  CHECK(std::abs(curved(loose.step)) <= 0.25 * std::abs(curved(0.0)));
  const LineSearchResult tight = line_search(curved, curved(0.0), curved(1.0), 1e-12, 200);
  CHECK(tight.step == Approx(minimum).epsilon(1e-10));

  // Still descending at α = 1 (Φ = (α - 2)²), or not a descent direction at all: Newton's own step.
  auto beyond = [](double alpha) { return 2.0 * (alpha - 2.0); };
  CHECK(line_search(beyond, beyond(0.0), beyond(1.0)).step == 1.0);
  CHECK(line_search(beyond, beyond(0.0), beyond(1.0)).evaluations == 0);
  CHECK(line_search(curved, 1.0, curved(1.0)).step == 1.0);
}

namespace {

// Two unit spheres at the Hertz deformation of `load`, k_n = 10⁵, pressed along x and sheared along y for
// one step of 10⁻³ with exact Newton converged to 10⁻¹² (the slid-contact step of tests/test_contact.cpp).
struct SlidStep {
  Scene scene;
  Configuration start;
  Eigen::VectorXd load;
  std::unique_ptr<Simulation> sim;
  StepReport report;
};

SlidStep slid_step(NewtonDamping damping, bool lubrication) {
  SlidStep s;
  s.scene = testing::contact_scene(FrictionLaw::none);
  if (!lubrication) s.scene.interactions.erase("lubrication");
  contact_section(s.scene)->kn = 1e5;
  s.scene.time.newton_geometry = NewtonGeometry::exact;
  s.scene.time.newton_damping = damping;
  s.scene.time.newton_iterations = 60;
  s.scene.time.newton_tolerance = 1e-12;
  s.scene.time.dt = 1e-3;
  const double force = 10.0, shear = 5.0;
  const double delta_eq = contact_section(s.scene)->delta_c * std::pow(force / contact_section(s.scene)->kn, 2.0 / 3.0);
  s.start = testing::two_spheres(contact_section(s.scene)->asperity_height - delta_eq);
  s.sim = std::make_unique<Simulation>(s.scene, s.start);
  s.sim->set_shear_rate(0.0);
  s.load = Eigen::VectorXd::Zero(12);
  s.load.segment<3>(0) = Vec3(force, -shear, 0);
  s.load.segment<3>(6) = Vec3(-force, shear, 0);
  s.sim->set_external_load(s.load);
  s.report = s.sim->step();
  return s;
}

}  // namespace

// Without lubrication and friction the residual has a closed form: r = F^ext - drag V + F_Hertz(h_end) n_end
// on j (minus on i), with d_end = d + dt (U_j - U_i) from the start of the step.
TEST_CASE("the exact residual is the load, the drag and the Hertz law at the end-of-step separation",
          "[newton][line_search]") {
  const SlidStep s = slid_step(NewtonDamping::line_search, false);
  const NormalContactParameters hertz{NormalLaw::hertz, contact_section(s.scene)->kn, contact_section(s.scene)->delta_c};
  const Vec3 d0 = s.start.positions[1] - s.start.positions[0];
  for (double scale : {0.0, 0.5, 1.0, 1.7}) {
    Eigen::VectorXd v = scale * s.sim->velocity();
    v(7) += 0.3 * scale;  // off the solved motion, so that the pair turns
    const Vec3 d = d0 + s.scene.time.dt * (v.segment<3>(6) - v.segment<3>(0));
    const double f = normal_contact_force(contact_section(s.scene)->asperity_height - (d.norm() - 2.0), hertz).force;
    Eigen::VectorXd expected = s.load;
    for (int i = 0; i < 2; ++i) {
      expected.segment<3>(6 * i) -= v.segment<3>(6 * i);                  // 6πη0 a U, a = 1
      expected.segment<3>(6 * i + 3) -= 4.0 / 3.0 * v.segment<3>(6 * i + 3);  // 8πη0 a³ Ω
    }
    expected.segment<3>(6) += f * d.normalized();
    expected.segment<3>(0) -= f * d.normalized();
    const Eigen::VectorXd r = s.sim->assembler().exact_residual(v);
    INFO("velocity scale " << scale << ", Hertz force " << f);
    CHECK((r - expected).norm() <= 1e-10 * expected.norm());
  }
  // Converged exact Newton is a zero of it.
  CHECK(s.sim->assembler().exact_residual(s.sim->velocity()).norm() <= 1e-8 * s.load.norm());
}

// Both globalisations converge to the one backward-Euler step; the line search must not need more
// iterations than halving on this stiff step (that is what it is for).
TEST_CASE("line-search Newton converges to the same step as halving", "[newton][line_search]") {
  const SlidStep searched = slid_step(NewtonDamping::line_search, true);
  const SlidStep halved = slid_step(NewtonDamping::halving, true);
  INFO("Newton iterations: line search " << searched.report.newton_iterations << " ("
                                         << searched.report.line_search_evaluations << " residuals), halving "
                                         << halved.report.newton_iterations);
  REQUIRE_FALSE(searched.report.newton_unconverged);
  REQUIRE_FALSE(halved.report.newton_unconverged);
  CHECK(searched.report.line_search_evaluations > 0);
  CHECK(halved.report.line_search_evaluations == 0);
  const Eigen::VectorXd& v = halved.sim->velocity();
  CHECK((searched.sim->velocity() - v).norm() <= 1e-9 * v.norm());
  CHECK(searched.sim->assembler().exact_residual(searched.sim->velocity()).norm() <= 1e-8 * searched.load.norm());
  CHECK(searched.report.newton_iterations <= halved.report.newton_iterations);
}
