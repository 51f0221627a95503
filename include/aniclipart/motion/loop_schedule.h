// Looping: which of the Q unique poses each of the N video frames shows (AniClipart's ping-pong
// `loop_num`), with the official code's behaviour documented and its loop-count bug fixed
// (docs/deformation.md, "Looping"). Plain C++ (no LibTorch); the tensor helpers are in
// motion/schedule_tensors.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aniclipart::motion {

/// A frame → pose map. Poses are sampled at `pose_times` (linspace(0, 1, Q)).
struct LoopSchedule {
  int64_t num_frames = 0;             ///< N
  int64_t loop_count = 0;             ///< L (0: no looping)
  int64_t num_poses = 0;              ///< Q = N if L = 0, else floor(N / 2L)
  std::vector<double> pose_times;     ///< #Q times in [0, 1]
  std::vector<int64_t> frame_pose;    ///< #N pose index per frame
};

/// The schedule for N frames and L loops.
///  L = 0: Q = N, frame f shows pose f (no reversal).
///  L >= 1: Q = floor(N / 2L); one loop is poses 0 … Q−1 then Q−1 … 0 (the apex and the rest pose
///  are each held for two frames, as in the official code), repeated L times. If 2LQ < N, the
///  remaining frames hold pose 0 (the rest pose every loop ends on), so there are always N frames.
/// Throws aniclipart::Error(Usage) if N < 1, L < 0 or N < 2L.
LoopSchedule loop_schedule(int64_t num_frames, int64_t loop_count);

/// The frame → pose list the official code produces (for comparison): L = 0 as above; L = 1 one
/// ping-pong; L >= 2 always exactly two ping-pongs of Q = floor(N / 2L) poses, i.e. 4Q frames,
/// which differs from N when L >= 3 or 2L does not divide N (the official bug).
std::vector<int64_t> official_loop_frames(int64_t num_frames, int64_t loop_count);

/// Per-pose values (#Q of anything) → the #N frames of the schedule (frame f gets
/// per_pose[frame_pose[f]]; the plain twin of the tensor expand_to_frames in schedule_tensors.h).
/// Throws std::out_of_range if per_pose has fewer than Q entries.
template <typename T>
std::vector<T> expand_to_frames(const std::vector<T>& per_pose, const LoopSchedule& schedule) {
  std::vector<T> out;
  out.reserve(schedule.frame_pose.size());
  for (const int64_t q : schedule.frame_pose) out.push_back(per_pose.at(static_cast<size_t>(q)));
  return out;
}

}  // namespace aniclipart::motion
