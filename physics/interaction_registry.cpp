#include "physics/interaction_registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace stribeck {

namespace {
// A function-local list: registrations run during static initialisation, in an order across files that C++
// leaves open, so the list must exist before the first of them.
std::vector<InteractionEntry>& entries() {
  static std::vector<InteractionEntry> all;
  return all;
}
}  // namespace

InteractionRegistration::InteractionRegistration(InteractionEntry entry) {
  auto& all = entries();
  for (const auto& e : all)
    if (e.section.name == entry.section.name)
      throw std::logic_error("two interactions register the scene section [" + entry.section.name + "]");
  all.push_back(std::move(entry));
  std::stable_sort(all.begin(), all.end(), [](const InteractionEntry& a, const InteractionEntry& b) {
    return a.position != b.position ? a.position < b.position : a.section.name < b.section.name;
  });
}

const std::vector<InteractionEntry>& interaction_entries() { return entries(); }

const InteractionEntry* find_interaction(const std::string& section) {
  for (const auto& e : entries())
    if (e.section.name == section) return &e;
  return nullptr;
}

}  // namespace stribeck
