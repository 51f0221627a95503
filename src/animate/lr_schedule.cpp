// The official LambdaLR factor.
#include "aniclipart/animate/lr_schedule.h"

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::animate {

double lr_factor(const LRSchedule& s, int64_t step) {
  ANICLIPART_CHECK(s.lr_init > 0 && s.lr_final > 0, "lr_init and lr_final must be positive");
  if (s.constant) return 1.0;
  const double st = static_cast<double>(std::max<int64_t>(step, 0));
  const double warm = s.delay_steps > 0
                          ? s.delay_mult + (1 - s.delay_mult) *
                                               std::sin(M_PI / 2 * std::clamp(st / static_cast<double>(s.delay_steps), 0.0, 1.0))
                          : 1.0;
  const double tau = s.num_iter > 0 ? std::clamp(st / static_cast<double>(s.num_iter), 0.0, 1.0) : 1.0;
  const double decay = std::exp((1 - tau) * std::log(s.lr_init) + tau * std::log(s.lr_final));
  return warm * decay / s.lr_init;
}

}  // namespace aniclipart::animate
