// ARAP and LBS for playback on plain arrays: float64 on the CPU with Eigen's sparse factorisations,
// without LibTorch and without gradients (what `aniclipart export` uses). They solve the very
// equations of arap.h and lbs.h (both assemble them with the same code), so the deformed vertices
// agree with arap_solve / lbs_solve to rounding. Canvas pixels, x right, y down.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::deform {

/// The two-step ARAP of arap.h for one mesh and handle set, factored once.
class ArapCpu {
 public:
  /// vertices: #V rest positions, faces: #F triangles (vertex indices), handles: #K distinct vertex
  /// indices (the targets' order), weight: the soft handle weight w. arap_precompute's contract:
  /// throws aniclipart::Error(Usage) with its messages on the same bad inputs. Cost: two sparse
  /// Cholesky factorisations (A1ᵀA1 for step 1, A2ᵀA2 for step 2).
  ArapCpu(const std::vector<svg::Vec2>& vertices, const std::vector<std::array<int, 3>>& faces,
          const std::vector<int64_t>& handles, double weight = 3000.0);
  /// Deformed vertices (#V) for the handle targets (#K, handle order); arap_solve's values.
  /// Throws aniclipart::Error(Usage) if targets.size() != #K.
  std::vector<svg::Vec2> solve(const std::vector<svg::Vec2>& targets) const;

 private:
  struct Factors;  ///< the system and its factorisations (Eigen, in the .cpp)
  std::shared_ptr<const Factors> factors_;
};

/// The point-handle LBS of lbs.h (harmonic weights) for one mesh and handle set.
class LbsCpu {
 public:
  /// lbs_precompute's contract and errors (handles: #K >= 1, one per connected component).
  LbsCpu(const std::vector<svg::Vec2>& vertices, const std::vector<std::array<int, 3>>& faces,
         const std::vector<int64_t>& handles);
  /// v = rest + weights · (targets − rest[handles]); lbs_solve's values. Throws
  /// aniclipart::Error(Usage) if targets.size() != #K.
  std::vector<svg::Vec2> solve(const std::vector<svg::Vec2>& targets) const;

 private:
  std::vector<svg::Vec2> rest_;
  std::vector<int64_t> handles_;
  std::vector<double> weights_;  ///< #V by #K, row-major
};

}  // namespace aniclipart::deform
