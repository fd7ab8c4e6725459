#pragma once

// The seam between a computation and the processes it is split over (MPI
// ranks in `mjls`, threads in the tests): the few collective operations a
// study needs, and the one rule that splits work into contiguous blocks. No
// MPI type appears here; the MPI implementation lives with the command line.

#include <string>
#include <vector>

namespace mjls::core {

/// The contiguous block [begin, end) of part k (0 ≤ k < parts) of [0, count):
/// begin = ⌊count·k/parts⌋. The blocks tile [0, count) in order; some are empty
/// when parts > count. ParallelFor splits its range with the same rule.
struct Block {
  int begin = 0;
  int end = 0;
};
Block BlockOf(int count, int parts, int k);

/// A group of processes as seen by one of them. Every operation is collective:
/// each process of the group makes the same calls, in the same order, with the
/// same sizes, and gets the same result back (so a deterministic caller stays
/// in step on every process). Results do not depend on the group size: sums of
/// integers and maxima are exact, gathered values are copied bit for bit.
class Communicator {
 public:
  virtual ~Communicator() = default;
  /// This process, 0 ≤ rank() < size(). Rank 0 is the one that reports.
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// values[k] ← Σ over processes of values[k].
  virtual void AllReduceSum(std::vector<long long>* values) = 0;
  /// values[k] ← max over processes of values[k] (values are not NaN; +∞ is allowed).
  virtual void AllReduceMax(std::vector<double>* values) = 0;
  /// `values` holds size() consecutive blocks, block r of counts[r] entries
  /// (counts identical on every process, Σ counts = values.size()); on entry
  /// this process's block is filled, on return every block is.
  virtual void AllGather(std::vector<double>* values, const std::vector<int>& counts) = 0;
};

}  // namespace mjls::core
