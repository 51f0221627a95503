// parallel_for for the rasterizer's CPU kernels without LibTorch: a process-wide pool of worker
// threads (ANICLIPART_THREADS, else one per CPU). A call from inside a worker runs inline, so
// nested loops do not oversubscribe. Internal.
#pragma once

#include <cstdint>
#include <functional>

namespace aniclipart::raster {

using ParallelFor = void (*)(int64_t begin, int64_t end, int64_t grain,
                             const std::function<void(int64_t, int64_t)>& fn);

/// Calls fn(b, e) on disjoint chunks covering [begin, end), each at least `grain` long (but the
/// last), in parallel; returns when all are done. Exceptions from fn are rethrown (the first).
/// Runs on the backend set by set_parallel_backend (LibTorch's intra-op pool in the LibTorch
/// library, so that the kernels share its threads), else on this module's own pool.
void parallel_for(int64_t begin, int64_t end, int64_t grain, const std::function<void(int64_t, int64_t)>& fn);

/// Replaces the backend of parallel_for (nullptr: the module's own pool).
void set_parallel_backend(ParallelFor backend);

}  // namespace aniclipart::raster
