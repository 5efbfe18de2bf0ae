// A NASA-TLX presentation and the weighted response that matches it, for the
// suites that record a weighted TLX through the session API.
#pragma once

#include "study/questionnaire/nasa_tlx.hpp"
#include "study/questionnaire/tlx_presentation.hpp"

namespace heritage::study {

// A presentation of the 15 pairs: position k shows pair (7k mod 15), sides
// swapped at odd positions; the choice at k is the left side unless k % 3 == 0.
inline TlxPresentationRecord presentation_for_test() {
  TlxPresentationRecord r;
  r.order_seed = 0xfedcba9876543210ULL;  // above INT64_MAX: stored as decimal text
  const auto pairs = tlx_pairs();
  for (int k = 0; k < kTlxPairs; ++k) {
    const int i = (7 * k) % kTlxPairs;
    const auto& [a, b] = pairs[static_cast<std::size_t>(i)];
    const bool swap = k % 2 == 1;
    r.pairs[static_cast<std::size_t>(k)] = {i, swap ? b : a, swap ? a : b};
    r.chosen[static_cast<std::size_t>(k)] = k % 3 ? r.pairs[static_cast<std::size_t>(k)].left : r.pairs[static_cast<std::size_t>(k)].right;
  }
  return r;
}

inline TlxResponse response_for(const TlxPresentationRecord& r) {
  TlxResponse t;
  t.ratings = {50, 35, 70, 20, 55, 10};
  t.weights = *tlx_weights_from_choices(canonical_choices(r));
  return t;
}

}  // namespace heritage::study
