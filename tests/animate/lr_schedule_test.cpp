// The official LambdaLR factor against reference-implementation.md §3.3's table.
#include "aniclipart/animate/lr_schedule.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"

using namespace aniclipart::animate;

TEST(lr_factor, matchesTheReferenceTable) {
  const LRSchedule s;  // official defaults, num_iter 500
  const std::pair<int, double> table[] = {{0, 5.0e-4},   {10, 1.18e-3},  {50, 3.36e-3},  {100, 4.16e-3},
                                          {200, 3.47e-3}, {300, 2.89e-3}, {400, 2.40e-3}, {500, 2.0e-3}};
  for (const auto& [step, lr] : table) EXPECT_NEAR(0.005 * lr_factor(s, step), lr, 0.006 * lr) << "step " << step;
}

TEST(lr_factor, warmsUpThenDecays) {
  const LRSchedule s;
  EXPECT_NEAR(lr_factor(s, 0), 0.1, 1e-12);
  EXPECT_LT(lr_factor(s, 50), lr_factor(s, 100));
  EXPECT_GT(lr_factor(s, 100), lr_factor(s, 101));
  EXPECT_NEAR(lr_factor(s, 500), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(lr_factor(s, 800), lr_factor(s, 500));  // τ clipped
}

TEST(lr_factor, constantAndBadValues) {
  LRSchedule s;
  s.constant = true;
  EXPECT_EQ(lr_factor(s, 37), 1.0);
  s.constant = false;
  s.lr_init = 0;
  EXPECT_THROW(lr_factor(s, 1), aniclipart::Error);
}
