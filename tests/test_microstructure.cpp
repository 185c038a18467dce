// docs/model.md §6: the gap density near contact refines the full-range one, with the same normalisation.
#include <catch2/catch.hpp>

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
