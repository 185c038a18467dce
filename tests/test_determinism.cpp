// The same scene twice gives bitwise identical trajectories and stresses.
#include <catch2/catch.hpp>

#include "engine/simulation.hpp"
#include "test_support.hpp"

using namespace stribeck;

namespace {
struct Trace {
  std::vector<Vec3> x;
  double eta = 0;
  double strain = 0;
};

Trace run_once() {
  Scene scene = testing::lubrication_repulsion_scene();
  scene.flow.shear_rate = 0.1;
  ConfigurationRequest r;
  r.count = 150;
  r.volume_fraction = 0.5;
  r.seed = 4;
  Simulation sim(scene, generate_configuration(r));
  for (int k = 0; k < 80; ++k) sim.step();
  return {sim.positions(), relative_viscosity(sim.stress().total(), 0.1), sim.strain()};
}
}  // namespace

TEST_CASE("the same scene twice gives identical results", "[determinism]") {
  const Trace a = run_once(), b = run_once();
  REQUIRE(a.x.size() == b.x.size());
  bool identical = true;
  for (std::size_t i = 0; i < a.x.size(); ++i) identical = identical && (a.x[i].array() == b.x[i].array()).all();
  CHECK(identical);
  CHECK(a.eta == b.eta);
  CHECK(a.strain == b.strain);
  CHECK(a.strain > 0.0);
}
