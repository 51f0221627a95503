#include "aniclipart/core/progress.h"

#include <gtest/gtest.h>

using aniclipart::core::format_duration;

TEST(format_duration, minutes_and_hours) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(61.4), "1:01");
  EXPECT_EQ(format_duration(3725), "1:02:05");
  EXPECT_EQ(format_duration(-1), "?");
}

TEST(Progress, prints_steps_values_and_eta_to_stderr) {
  testing::internal::CaptureStderr();
  aniclipart::core::Progress p("optimize", 4, 0.0);
  p.update(4, {{"loss", 0.5}});
  p.finish();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("optimize"), std::string::npos);
  EXPECT_NE(err.find("4/4"), std::string::npos);
  EXPECT_NE(err.find("loss=0.5"), std::string::npos);
  EXPECT_NE(err.find("ETA"), std::string::npos);
  EXPECT_NE(err.find("done"), std::string::npos);
}
