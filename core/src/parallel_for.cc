#include "mjls/core/parallel_for.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

#include "mjls/core/distribution.h"

namespace mjls::core {

int ParallelFor(int count, int threads, const std::function<void(int, int, int)>& body) {
  if (count <= 0) return 0;
  const int chunks = std::max(1, std::min(threads, count));
  if (chunks == 1) {
    body(0, count, 0);
    return 1;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(chunks));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(chunks));
  auto run = [&](int k) {
    try {
      const Block b = BlockOf(count, chunks, k);
      body(b.begin, b.end, k);
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  };
  std::exception_ptr spawn_error;
  try {
    for (int k = 0; k < chunks; ++k) pool.emplace_back(run, k);
  } catch (...) {
    spawn_error = std::current_exception();  // std::system_error: no more threads
  }
  for (auto& t : pool) t.join();
  if (spawn_error) std::rethrow_exception(spawn_error);
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
  return chunks;
}

}  // namespace mjls::core
