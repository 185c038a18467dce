#include "physics/van_der_waals_attraction.hpp"

#include "physics/interaction_registry.hpp"

namespace stribeck {
namespace {

InteractionEntry vdw_entry() {
  using W = VanDerWaalsParameters;
  InteractionEntry e;
  e.position = 40;
  e.section.name = "vdw";
  e.section.defaults = W{};
  e.section.keys = {
      real_key("strength", &W::strength, at_least(0)),
      real_key("epsilon", &W::epsilon, above(0)),
      real_key("offset", &W::offset, at_least(0)),
      real_key("range", &W::range, above(0)),
  };
  e.make = [](const std::any& p) { return std::make_unique<VanDerWaalsAttraction>(std::any_cast<const W&>(p)); };
  return e;
}

const InteractionRegistration registered(vdw_entry());

}  // namespace
}  // namespace stribeck
