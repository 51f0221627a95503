// The peers' official-ARAP reference arrays (shared/peers/arap/man_dance_arap_ref.npz): V, F,
// handle_idx, edges, targets, v_prime, v_2prime, grad_targets_sum_v2.
#pragma once

#include <map>
#include <string>

#include "npz.h"
#include "test_paths.h"

namespace aniclipart::test {

inline std::map<std::string, at::Tensor> man_dance_reference() {
  return read_npz(shared_path("peers/arap/man_dance_arap_ref.npz"));
}

}  // namespace aniclipart::test
