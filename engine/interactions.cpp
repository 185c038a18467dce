#include "engine/interactions.hpp"

#include <algorithm>

#include "physics/interaction_registry.hpp"
#include "physics/lubrication.hpp"

namespace stribeck {

std::vector<InteractionPtr> make_interactions(const Scene& scene) {
  std::vector<InteractionPtr> out;
  for (const auto& entry : interaction_entries())
    if (const std::any* parameters = scene.interactions.find_any(entry.section.name))
      out.push_back(entry.make(*parameters));
  // A contact dashpot replaces the lubrication squeeze term in contact (docs/model.md §4.7).
  const AsperityContactParameters* contact = contact_section(scene);
  if (contact && contact->dashpot_relaxation_time > 0)
    for (auto& c : out)
      if (auto* lubrication = dynamic_cast<Lubrication*>(c.get())) lubrication->replace_squeeze_below(contact->asperity_height);
  return out;
}

double interaction_range(const std::vector<InteractionPtr>& components, double ai, double aj) {
  double range = 0;
  for (const auto& c : components) range = std::max(range, c->range(ai, aj));
  return range;
}

const AsperityContactParameters* contact_section(const Scene& scene) {
  return scene.interactions.find<AsperityContactParameters>("contact");
}
AsperityContactParameters* contact_section(Scene& scene) {
  return scene.interactions.find<AsperityContactParameters>("contact");
}

}  // namespace stribeck
