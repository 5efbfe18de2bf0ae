#include "study/app/ui/tlx_pair_order.hpp"

#include <string>
#include <vector>

#include "study/enrollment/random_stream.hpp"

namespace heritage::study::ui {

std::uint64_t tlx_order_seed(std::uint64_t protocol_seed, std::string_view participant_code, std::string_view task_id) {
  return RandomStream::mix(protocol_seed,
                           "nasa_tlx/pair_order/" + std::string(participant_code) + "/" + std::string(task_id));
}

TlxPresentation tlx_presentation(std::uint64_t order_seed) {
  const auto pairs = tlx_pairs();
  std::vector<int> order(pairs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  RandomStream rng(order_seed, "nasa_tlx/pair_order");
  rng.shuffle(order);
  TlxPresentation out{};
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& pair = pairs[static_cast<std::size_t>(order[k])];
    const bool swap = rng.below(2) == 1;
    out[k] = {order[k], swap ? pair.second : pair.first, swap ? pair.first : pair.second};
  }
  return out;
}

}  // namespace heritage::study::ui
