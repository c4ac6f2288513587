#include "engine/vet/workers.hpp"

#include <utility>

namespace olp::vet {

Workers::Workers(int threads) {
  for (int w = 1; w < threads; ++w) threads_.emplace_back([this, w] { loop(w); });
}

Workers::~Workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void Workers::drain(int worker) {
  // Called and returns with the lock held.
  std::unique_lock<std::mutex> lock(mutex_, std::adopt_lock);
  while (next_ < count_ && !error_) {
    const size_t item = next_++;
    lock.unlock();
    try {
      (*job_)(item, worker);
    } catch (...) {
      lock.lock();
      if (!error_) error_ = std::current_exception();
      continue;
    }
    lock.lock();
  }
  lock.release();
}

void Workers::loop(int worker) {
  long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    start_.wait(lock, [&] { return stop_ || batch_ != seen; });
    if (stop_) return;
    seen = batch_;
    ++busy_;
    lock.release();  // drain() takes the held lock over and hands it back
    drain(worker);
    lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
    if (--busy_ == 0) done_.notify_all();
  }
}

void Workers::run(size_t count, const std::function<void(size_t, int)>& f) {
  if (count == 0) return;
  if (threads_.empty() || count == 1) {
    for (size_t i = 0; i < count; ++i) f(i, 0);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  job_ = &f;
  count_ = count;
  next_ = 0;
  error_ = nullptr;
  ++batch_;
  start_.notify_all();
  lock.release();
  drain(0);
  lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  done_.wait(lock, [&] { return busy_ == 0; });
  job_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

}  // namespace olp::vet
