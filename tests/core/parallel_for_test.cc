#include "mjls/core/parallel_for.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace mjls::core {
namespace {

TEST(ParallelFor, CoversEveryIndexOnceInContiguousChunks) {
  for (int threads : {1, 2, 3, 7, 100}) {
    std::vector<int> hits(50, 0);
    std::vector<int> chunk_of(50, -1);
    const int chunks = ParallelFor(50, threads, [&](int begin, int end, int chunk) {
      for (int k = begin; k < end; ++k) {
        ++hits[k];
        chunk_of[k] = chunk;
      }
    });
    EXPECT_EQ(chunks, std::min(threads, 50));
    for (int k = 0; k < 50; ++k) EXPECT_EQ(hits[k], 1) << k;
    for (int k = 1; k < 50; ++k) EXPECT_GE(chunk_of[k], chunk_of[k - 1]);  // contiguous, in order
  }
  EXPECT_EQ(ParallelFor(0, 4, [](int, int, int) { FAIL(); }), 0);
}

TEST(ParallelFor, RethrowsTheFirstChunksExceptionAfterJoining) {
  std::atomic<int> finished{0};
  try {
    ParallelFor(4, 4, [&](int, int, int chunk) {
      if (chunk == 1) throw std::invalid_argument("chunk 1");
      if (chunk == 3) throw std::runtime_error("chunk 3");
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "chunk 1");
  }
  EXPECT_EQ(finished.load(), 2);  // the others ran to the end
}

}  // namespace
}  // namespace mjls::core
