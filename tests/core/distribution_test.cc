// Tests of mjls/core/distribution.h: the block split (the communicator itself
// is an interface; its fake is tests/fake_communicator.h, its MPI
// implementation is tested end to end by tests/apps/mpi_bit_identity.sh).

#include "mjls/core/distribution.h"

#include <gtest/gtest.h>

#include "mjls/core/parallel_for.h"

namespace mjls::core {
namespace {

TEST(BlockOf, TilesTheRangeInOrderForAnyPartCount) {
  for (int count : {0, 1, 7, 12, 1000003}) {
    for (int parts : {1, 2, 3, 5, 16}) {
      int next = 0, smallest = count, largest = 0;
      for (int k = 0; k < parts; ++k) {
        const Block b = BlockOf(count, parts, k);
        EXPECT_EQ(b.begin, next) << count << " items, part " << k << " of " << parts;
        EXPECT_LE(b.begin, b.end);
        smallest = std::min(smallest, b.end - b.begin);
        largest = std::max(largest, b.end - b.begin);
        next = b.end;
      }
      EXPECT_EQ(next, count);
      EXPECT_LE(largest - smallest, 1) << "balanced";
    }
  }
}

TEST(BlockOf, IsTheSplitOfParallelFor) {
  std::vector<Block> seen(3);
  ParallelFor(10, 3, [&](int begin, int end, int chunk) { seen[chunk] = {begin, end}; });
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(seen[k].begin, BlockOf(10, 3, k).begin);
    EXPECT_EQ(seen[k].end, BlockOf(10, 3, k).end);
  }
  EXPECT_EQ(BlockOf(10, 3, 0).end, 3);  // ⌊10·1/3⌋
  EXPECT_EQ(BlockOf(10, 3, 1).end, 6);
}

}  // namespace
}  // namespace mjls::core
