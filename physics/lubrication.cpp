#include "physics/lubrication.hpp"

#include "physics/interaction_registry.hpp"

namespace stribeck {
namespace {

InteractionEntry lubrication_entry() {
  using L = LubricationParameters;
  InteractionEntry e;
  e.position = 10;
  e.section.name = "lubrication";
  e.section.defaults = L{};
  e.section.keys = {
      real_key("regularization", &L::regularization, between(0, true, 1, true)),
      real_key("cutoff", &L::cutoff, between(0, true, 2, false)),
  };
  e.make = [](const std::any& p) { return std::make_unique<Lubrication>(std::any_cast<const L&>(p)); };
  return e;
}

const InteractionRegistration registered(lubrication_entry());

}  // namespace
}  // namespace stribeck
