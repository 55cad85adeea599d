#pragma once
// Work spread over threads whose failures reach the caller: an exception
// thrown on a worker thread would otherwise end the process (std::terminate)
// instead of becoming the command's error message.
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace korevo::desktop {

// Runs work(k) for k = 0 .. threads - 1, each on a thread of its own (on
// this one when threads <= 1), and returns once all have ended; the first
// exception any of them threw is rethrown here.
template <class Work>
void run_on_threads(int threads, Work&& work) {
  if (threads <= 1) {
    work(0);
    return;
  }
  std::exception_ptr first;
  std::mutex mu;
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!first) first = std::current_exception();
      }
    });
  for (std::thread& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace korevo::desktop
