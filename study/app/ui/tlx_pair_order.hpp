// The order and sides in which the NASA-TLX's 15 pairwise comparisons are
// shown to one participant for one task: a seeded shuffle of
// study::tlx_pairs() with a seeded coin per pair for which dimension goes on
// the left, so position cannot bias the weights. Deterministic: the same
// seed gives the same presentation on every platform (study::RandomStream).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "study/questionnaire/nasa_tlx.hpp"
#include "study/questionnaire/tlx_presentation.hpp"

namespace heritage::study::ui {

// The types are the questionnaire API's (stored with the response).
using study::TlxPresentedPair;
using study::TlxPresentation;

// The per-participant, per-task seed, derived from the protocol's seed like
// every other stream of the study ("nasa_tlx/pair_order/<code>/<task>").
std::uint64_t tlx_order_seed(std::uint64_t protocol_seed, std::string_view participant_code, std::string_view task_id);

// The presentation for `order_seed` (e.g. from tlx_order_seed).
TlxPresentation tlx_presentation(std::uint64_t order_seed);

}  // namespace heritage::study::ui
