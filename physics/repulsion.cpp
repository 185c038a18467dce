#include "physics/repulsion.hpp"

#include <cmath>

#include "physics/interaction_registry.hpp"

namespace stribeck {
namespace {

// DLVO ([repulsion], outputs "dlvo") and non-DLVO hydration ([nondlvo]) share the law and differ in defaults;
// DLVO's range follows its length unless given.
InteractionEntry exponential_entry(const std::string& section, const std::string& component, int position,
                                   const ExponentialRepulsionParameters& defaults, bool range_from_length) {
  using E = ExponentialRepulsionParameters;
  InteractionEntry e;
  e.position = position;
  e.section.name = section;
  e.section.defaults = defaults;
  e.section.keys = {
      real_key("force", &E::force, at_least(0)),
      real_key("length", &E::length, above(0)),
      real_key("onset", &E::onset, at_least(0)),
      real_key("range", &E::range, above(0)),
      flag_key("derjaguin", &E::derjaguin),
  };
  e.section.finish = [section, range_from_length](std::any& a, const SectionCheck& c) {
    E& p = std::any_cast<E&>(a);
    if (range_from_length && !c.given("range")) {
      p.range = p.onset + 10.0 * p.length;
      // The range was not given: a length too small to change the onset, or so large that the sum
      // overflows, is the key to blame, not the range derived from it.
      if (!(p.range > p.onset) || !std::isfinite(p.range))
        c.fail("length", c.value_text(p.length),
               "the range it implies, " + section + ".range = onset + 10 * length = " + c.number(p.range) +
                   ", must be finite and > " + section + ".onset (" + c.number(p.onset) + "); give a length of " +
                   "at least " + c.number(p.onset * 1e-15) + " or set " + section + ".range");
    }
    if (p.range <= p.onset)
      c.fail("range", c.value_text(p.range), "must be > " + section + ".onset (" + c.number(p.onset) + ")");
  };
  e.make = [component](const std::any& p) {
    return std::make_unique<ExponentialRepulsion>(component, std::any_cast<const E&>(p));
  };
  return e;
}

ExponentialRepulsionParameters hydration() {
  ExponentialRepulsionParameters p;
  p.force = 10.0;
  p.length = 1e-3;
  p.onset = 0.01;
  p.range = 0.02;
  return p;
}

const InteractionRegistration dlvo(exponential_entry("repulsion", "dlvo", 20, ExponentialRepulsionParameters{}, true));
const InteractionRegistration nondlvo(exponential_entry("nondlvo", "nondlvo", 30, hydration(), false));

}  // namespace
}  // namespace stribeck
