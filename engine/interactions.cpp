#include "engine/interactions.hpp"

#include <algorithm>

#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"

namespace stribeck {

namespace {
ExponentialRepulsionParameters repulsion_parameters(const ExponentialRepulsionSection& s) {
  ExponentialRepulsionParameters p;
  p.force = s.force;
  p.length = s.length;
  p.onset = s.onset;
  p.range = s.range;
  p.derjaguin = s.derjaguin;
  return p;
}
}  // namespace

std::vector<InteractionPtr> make_interactions(const Scene& scene) {
  std::vector<InteractionPtr> out;
  if (scene.lubrication) {
    LubricationParameters p;
    p.regularization = scene.lubrication->regularization;
    p.cutoff = scene.lubrication->cutoff;
    out.push_back(std::make_unique<Lubrication>(p));
  }
  if (scene.repulsion)
    out.push_back(std::make_unique<ExponentialRepulsion>("dlvo", repulsion_parameters(*scene.repulsion)));
  if (scene.nondlvo)
    out.push_back(std::make_unique<ExponentialRepulsion>("nondlvo", repulsion_parameters(*scene.nondlvo)));
  return out;
}

double interaction_range(const std::vector<InteractionPtr>& components, double ai, double aj) {
  double range = 0;
  for (const auto& c : components) range = std::max(range, c->range(ai, aj));
  return range;
}

}  // namespace stribeck
