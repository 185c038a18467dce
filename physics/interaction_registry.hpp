// One registration entry per interaction (docs/extending.md): its scene section (schema and defaults), the
// component it makes, and where it sits in the resolved scene. A component registers itself in its own source
// file with a static InteractionRegistration, so adding a force law touches the law and its component only; the
// scene reader, the resolved scene, the docs check and the factory all read this list.
#pragma once

#include <any>
#include <functional>
#include <string>
#include <vector>

#include "core/section_schema.hpp"
#include "physics/pair_interaction.hpp"

namespace stribeck {

struct InteractionEntry {
  SectionSchema section;
  // Sections are read, resolved and their components assembled in increasing order: built-ins use 10, 20, ...
  int position = 1000;
  // The component for the section's parameters (an std::any holding the struct of section.defaults).
  std::function<InteractionPtr(const std::any& parameters)> make;
};

// Every registered interaction, by position (then name).
const std::vector<InteractionEntry>& interaction_entries();
// nullptr when no interaction has that section name.
const InteractionEntry* find_interaction(const std::string& section);

// Registers at static initialisation. The physics library is linked whole into every executable
// (CMakeLists.txt), so a registration is never dropped for want of a reference.
struct InteractionRegistration {
  explicit InteractionRegistration(InteractionEntry entry);
};

}  // namespace stribeck
