#pragma once
// A fixed set of worker threads that run the items of one batch at a time (the sweep's runs
// of windows). Which worker runs which item varies from run to run; callers make each item's
// result depend on the item alone and read the results in item order, so what they compute
// does not depend on the number of workers or on their timing.

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace olp::vet {

class Workers {
 public:
  /// `threads` workers in all, the calling thread one of them (1: no threads are started).
  explicit Workers(int threads);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  /// Runs f(item, worker) for item = 0 .. count-1 and returns when all are done; `worker`
  /// (0 .. size()-1) names the thread, for per-thread scratch space. The first exception an
  /// item throws is rethrown here once the batch has stopped.
  void run(size_t count, const std::function<void(size_t item, int worker)>& f);

 private:
  void loop(int worker);
  void drain(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(size_t, int)>* job_ = nullptr;
  size_t count_ = 0, next_ = 0;
  int busy_ = 0;
  long batch_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace olp::vet
