#include "parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace aniclipart::raster {

namespace {

thread_local bool t_in_worker = false;

class Pool {
 public:
  explicit Pool(int n) {
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int size() const { return static_cast<int>(workers_.size()); }

  // Runs task(k) for k in [0, count) on the workers and the calling thread.
  void run(int count, const std::function<void(int)>& task) {
    std::unique_lock<std::mutex> job_lock(job_m_);  // one parallel loop at a time
    std::atomic<int> next{0}, done{0};
    std::exception_ptr error;
    std::mutex error_m;
    auto work = [&] {
      for (int k; (k = next.fetch_add(1)) < count;) {
        try {
          task(k);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_m);
          if (!error) error = std::current_exception();
        }
        done.fetch_add(1);
      }
    };
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = work;
      ++generation_;
    }
    cv_.notify_all();
    t_in_worker = true;
    work();
    t_in_worker = false;
    std::unique_lock<std::mutex> lock(m_);
    done_cv_.wait(lock, [&] { return done.load() == count && busy_ == 0; });
    job_ = nullptr;
    if (error) std::rethrow_exception(error);
  }

 private:
  void loop() {
    t_in_worker = true;
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    while (true) {
      cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (!job_) continue;
      std::function<void()> job = job_;
      ++busy_;
      lock.unlock();
      job();
      lock.lock();
      --busy_;
      done_cv_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_, job_m_;
  std::condition_variable cv_, done_cv_;
  std::function<void()> job_;
  uint64_t generation_ = 0;
  int busy_ = 0;
  bool stop_ = false;
};

Pool& pool() {
  static Pool* p = [] {
    const char* t = std::getenv("ANICLIPART_THREADS");
    int n = t ? std::atoi(t) : static_cast<int>(std::thread::hardware_concurrency());
    return new Pool(std::max(0, n - 1));  // the caller is one of the threads; never destroyed
  }();
  return *p;
}

std::atomic<ParallelFor> g_backend{nullptr};

void pool_parallel_for(int64_t begin, int64_t end, int64_t grain, const std::function<void(int64_t, int64_t)>& fn) {
  if (end <= begin) return;
  grain = std::max<int64_t>(grain, 1);
  const int64_t n = end - begin;
  if (t_in_worker || n <= grain) {
    fn(begin, end);
    return;
  }
  Pool& p = pool();
  const int64_t threads = p.size() + 1;
  const int64_t chunks = std::min<int64_t>(threads, (n + grain - 1) / grain);
  if (chunks <= 1) {
    fn(begin, end);
    return;
  }
  const int64_t step = (n + chunks - 1) / chunks;
  p.run(static_cast<int>(chunks), [&](int k) {
    const int64_t b = begin + k * step, e = std::min(end, b + step);
    if (b < e) fn(b, e);
  });
}

}  // namespace

void set_parallel_backend(ParallelFor backend) { g_backend.store(backend); }

void parallel_for(int64_t begin, int64_t end, int64_t grain, const std::function<void(int64_t, int64_t)>& fn) {
  if (const ParallelFor b = g_backend.load()) b(begin, end, grain, fn);
  else pool_parallel_for(begin, end, grain, fn);
}

}  // namespace aniclipart::raster
