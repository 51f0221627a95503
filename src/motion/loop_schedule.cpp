// Ping-pong looping schedules (official and fixed).
#include "aniclipart/motion/loop_schedule.h"

#include "aniclipart/core/error.h"

namespace aniclipart::motion {
namespace {

std::vector<double> linspace01(int64_t q) {
  std::vector<double> t(q, 0.0);
  for (int64_t i = 0; i < q && q > 1; ++i) t[i] = static_cast<double>(i) / static_cast<double>(q - 1);
  return t;
}

void append_ping_pong(std::vector<int64_t>& out, int64_t q) {
  for (int64_t i = 0; i < q; ++i) out.push_back(i);
  for (int64_t i = q - 1; i >= 0; --i) out.push_back(i);
}

}  // namespace

LoopSchedule loop_schedule(int64_t num_frames, int64_t loop_count) {
  ANICLIPART_CHECK(num_frames >= 1, "num_frames must be >= 1, got ", num_frames);
  ANICLIPART_CHECK(loop_count >= 0, "loop_count must be >= 0, got ", loop_count);
  ANICLIPART_CHECK(loop_count == 0 || num_frames >= 2 * loop_count, "num_frames ", num_frames,
                   " is too few for ", loop_count, " loops (need at least 2 per loop)");
  LoopSchedule s;
  s.num_frames = num_frames;
  s.loop_count = loop_count;
  if (loop_count == 0) {
    s.num_poses = num_frames;
    for (int64_t f = 0; f < num_frames; ++f) s.frame_pose.push_back(f);
  } else {
    s.num_poses = num_frames / (2 * loop_count);
    for (int64_t l = 0; l < loop_count; ++l) append_ping_pong(s.frame_pose, s.num_poses);
    while (static_cast<int64_t>(s.frame_pose.size()) < num_frames) s.frame_pose.push_back(0);
  }
  s.pose_times = linspace01(s.num_poses);
  return s;
}

std::vector<int64_t> official_loop_frames(int64_t num_frames, int64_t loop_count) {
  ANICLIPART_CHECK(num_frames >= 1 && loop_count >= 0, "num_frames must be >= 1 and loop_count >= 0");
  std::vector<int64_t> out;
  if (loop_count == 0) {
    for (int64_t f = 0; f < num_frames; ++f) out.push_back(f);
    return out;
  }
  const int64_t q = num_frames / (2 * loop_count);
  append_ping_pong(out, q);
  if (loop_count >= 2) append_ping_pong(out, q);
  return out;
}

}  // namespace aniclipart::motion
