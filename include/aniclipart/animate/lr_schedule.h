// The official learning-rate schedule (reference-implementation.md §3.3): a sine warm-up from
// delay_mult to 1 over delay_steps, times a log-linear decay from lr_init to lr_final over
// num_iter steps, divided by lr_init (PyTorch LambdaLR factor; lr = base_lr · factor(step)).
#pragma once

#include <cstdint>

namespace aniclipart::animate {

struct LRSchedule {
  double lr_init = 0.002;      ///< schedule shape only
  double lr_final = 0.0008;    ///< schedule shape only
  double delay_mult = 0.1;     ///< warm-up start factor
  int64_t delay_steps = 100;   ///< warm-up length in steps
  int64_t num_iter = 500;      ///< decay length in steps
  bool constant = false;       ///< official const_lr: factor 1 everywhere
};

/// The LambdaLR factor at optimiser step `step` (0-based; the factor used by the step-th update):
/// [m + (1 − m)·sin(π/2·clip(step/delay_steps, 0, 1))] · exp((1 − τ)·ln lr_init + τ·ln lr_final) / lr_init,
/// τ = clip(step/num_iter, 0, 1). delay_steps ≤ 0 means no warm-up; num_iter ≤ 0 means τ = 1.
/// Dimensionless; throws aniclipart::Error(Usage) if lr_init or lr_final is not positive.
double lr_factor(const LRSchedule& schedule, int64_t step);

/// Adam settings of the official optimiser: betas (0.9, 0.9), eps 1e-6, no weight decay.
struct AdamSettings {
  double beta1 = 0.9, beta2 = 0.9, eps = 1e-6;
};

}  // namespace aniclipart::animate
