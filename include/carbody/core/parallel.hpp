#pragma once
/// Fork–join over a fixed number of threads: task(t) for t = 0 … count − 1, on count − 1 new
/// std::threads and the calling one, joined before returning. The callers partition the work by t
/// (row ranges, a shared job counter); an exception escaping task(t) on a new thread terminates the
/// program, so tasks that can fail catch and hand their exception back (io/vtk_writer.cpp).
#include <thread>
#include <vector>

namespace carbody {

template <typename Task>
void run_on_threads(int count, const Task& task) {
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(count > 1 ? count - 1 : 0));
  for (int t = 1; t < count; ++t) pool.emplace_back(task, t);
  task(0);
  for (std::thread& thread : pool) thread.join();
}

}  // namespace carbody
