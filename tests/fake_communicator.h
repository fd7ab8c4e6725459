#pragma once

// An in-process stand-in for MPI (tests only): `size` "processes" are threads
// of this test, each holding a FakeCommunicator of one shared group. Every
// collective deposits this rank's values, waits for all ranks, combines them,
// and waits again before the next collective may overwrite a deposit. Run
// each rank's body with RunRanks.

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "mjls/core/distribution.h"

namespace mjls::test {

class FakeGroup {
 public:
  explicit FakeGroup(int size) : size_(size), ll_(size), d_(size) {}
  int size() const { return size_; }

  // Deposit, barrier, combine (read everyone's deposit), barrier.
  template <typename T, typename Combine>
  void Collective(std::vector<std::vector<T>> FakeGroup::*slots, int rank, std::vector<T>* values,
                  Combine combine) {
    (this->*slots)[rank] = *values;
    Barrier();
    combine((this->*slots), values);
    Barrier();
  }

  std::vector<std::vector<long long>> ll_;
  std::vector<std::vector<double>> d_;

 private:
  void Barrier() {
    std::unique_lock<std::mutex> lock(mutex_);
    const long long generation = generation_;
    if (++arrived_ == size_) {
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != generation; });
    }
  }

  int size_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int arrived_ = 0;
  long long generation_ = 0;
};

class FakeCommunicator : public core::Communicator {
 public:
  FakeCommunicator(FakeGroup* group, int rank) : group_(group), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return group_->size(); }
  int collectives() const { return collectives_; }

  void AllReduceSum(std::vector<long long>* values) override {
    ++collectives_;
    group_->Collective(&FakeGroup::ll_, rank_, values, [](const auto& all, std::vector<long long>* out) {
      for (std::size_t k = 0; k < out->size(); ++k) {
        long long sum = 0;
        for (const auto& v : all) sum += v.at(k);
        (*out)[k] = sum;
      }
    });
  }
  void AllReduceMax(std::vector<double>* values) override {
    ++collectives_;
    group_->Collective(&FakeGroup::d_, rank_, values, [](const auto& all, std::vector<double>* out) {
      for (std::size_t k = 0; k < out->size(); ++k) {
        double m = all[0].at(k);
        for (const auto& v : all) m = std::max(m, v.at(k));
        (*out)[k] = m;
      }
    });
  }
  void AllGather(std::vector<double>* values, const std::vector<int>& counts) override {
    ++collectives_;
    group_->Collective(&FakeGroup::d_, rank_, values, [&counts](const auto& all, std::vector<double>* out) {
      std::size_t offset = 0;
      for (std::size_t r = 0; r < counts.size(); ++r) {
        std::copy(all[r].begin() + offset, all[r].begin() + offset + counts[r], out->begin() + offset);
        offset += counts[r];
      }
    });
  }

 private:
  FakeGroup* group_;
  int rank_;
  int collectives_ = 0;
};

/// Runs body(communicator) on `size` threads, one per rank, and returns when
/// all are done; the first exception (in rank order) is rethrown.
inline void RunRanks(int size, const std::function<void(FakeCommunicator&)>& body) {
  FakeGroup group(size);
  std::vector<std::unique_ptr<FakeCommunicator>> comms;
  for (int r = 0; r < size; ++r) comms.push_back(std::make_unique<FakeCommunicator>(&group, r));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(size));
  std::vector<std::thread> ranks;
  for (int r = 0; r < size; ++r)
    ranks.emplace_back([&, r] {
      try {
        body(*comms[r]);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  for (auto& t : ranks) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace mjls::test
