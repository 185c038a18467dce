// Builds the components a scene names, and only those (docs/model.md §4, §8: each interaction is opt-in), from
// the registered interactions (physics/interaction_registry.hpp).
#pragma once
#include <vector>

#include "core/scene.hpp"
#include "physics/asperity_contact.hpp"
#include "physics/pair_interaction.hpp"

namespace stribeck {

std::vector<InteractionPtr> make_interactions(const Scene& scene);
// Largest surface gap any of the components acts at, for radii (ai, aj).
double interaction_range(const std::vector<InteractionPtr>& components, double ai, double aj);

// The [contact] section, or nullptr when the scene has no contacts. The engine reads it by name where the
// step itself depends on the contacts (the explicit limit, the consistent step, the overlap bins).
const AsperityContactParameters* contact_section(const Scene& scene);
AsperityContactParameters* contact_section(Scene& scene);

}  // namespace stribeck
