// docs/model.md §6: the gap density near contact refines the full-range one, with the same normalisation.
#include <catch2/catch.hpp>

#include "engine/interactions.hpp"
#include "engine/microstructure.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("the near-contact gap density integrates to the full-range density's probability on its range",
          "[microstructure]") {
  testing::AssembledSystem s(0.55, 400, 2.0, 1e-2);
  // h_r = 0.1 puts the fine window λ_c ∈ [0.8, 1.2) at gaps 0.08–0.12 a, where a generated state has many pairs.
  const Microstructure m = measure_microstructure(*s.assembler, 0.1, 400);
  REQUIRE(m.gap_pdf.size() == std::size_t(kGapHistogram.bins));
  REQUIRE(m.gap_contact_pdf.size() == std::size_t(kGapContactHistogram.bins));
  double whole = 0, coarse = 0, fine = 0;
  for (int k = 0; k < kGapHistogram.bins; ++k) {
    const double lo = kGapHistogram.lo + k * kGapHistogram.width();
    whole += m.gap_pdf[k] * kGapHistogram.width();
    if (lo >= kGapContactHistogram.lo - 1e-9 && lo < kGapContactHistogram.hi - 1e-9) coarse += m.gap_pdf[k] * kGapHistogram.width();
  }
  for (double p : m.gap_contact_pdf) fine += p * kGapContactHistogram.width();
  CHECK(whole == Approx(1.0).epsilon(1e-12));
  REQUIRE(coarse > 0.01);  // the window holds pairs, so the comparison means something
  CHECK(fine == Approx(coarse).epsilon(1e-12));
  // Each wide bin of the window is the mean of its twenty fine ones.
  for (int k = 0; k < 4; ++k) {
    const int wide = static_cast<int>(std::lround((kGapContactHistogram.lo - kGapHistogram.lo) / kGapHistogram.width())) + k;
    double mean = 0;
    for (int j = 0; j < 20; ++j) mean += m.gap_contact_pdf[20 * k + j] / 20;
    CHECK(mean == Approx(m.gap_pdf[wide]).margin(1e-12));
  }
}

TEST_CASE("the contact stiffness ratio is the step over a loaded contact's squeeze relaxation time",
          "[microstructure]") {
  Scene scene = testing::contact_scene(FrictionLaw::log_decay);
  contact_section(scene)->kn = 1e4;
  const auto components = make_interactions(scene);
  std::vector<const PairInteraction*> raw;
  for (const auto& c : components) raw.push_back(c.get());
  const double dt = 1e-4, h_r = contact_section(scene)->asperity_height;
  for (double gap : {h_r - 1e-4, 2 * h_r}) {  // pressed into its asperities, then apart
    const Configuration config = testing::two_spheres(gap);
    Assembler a(raw);
    a.set_pairs(2, {IndexPair{0, 1}}, true);
    a.update_geometry(LeesEdwardsBox(config.box), config.positions, config.radii);
    AssemblyParameters p;
    p.dt = dt;
    a.assemble(p, config.radii, Eigen::VectorXd::Zero(12), nullptr);
    double kn = 0, xa = 0;
    for (std::size_t c = 0; c < components.size(); ++c) {
      if (components[c]->group() == StressGroup::contact) kn += a.response(c, 0).normal_stiffness;
      if (a.response(c, 0).has_resistance) xa += a.response(c, 0).resistance.xa;
    }
    const Microstructure m = measure_microstructure(a, h_r, 2);
    INFO("gap " << gap << ": k'_n " << kn << ", X^A " << xa);
    if (gap < h_r) {
      REQUIRE(kn > 0);
      CHECK(m.loaded_contacts == 1);
      CHECK(m.contact_stiffness_ratio == Approx(dt * kn / (xa + 0.5)).epsilon(1e-12));  // unit spheres: drag 1/2
    } else {
      CHECK(m.loaded_contacts == 0);
      CHECK(m.contact_stiffness_ratio == 0.0);
    }
  }
}
