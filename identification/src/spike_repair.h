#pragma once

// Repair of isolated spikes in a sampled signal (the F_s column of a log).

#include <vector>

namespace mjls::identification::internal {

/// Replaces isolated spikes of x (sampled at the increasing times t, same
/// size) in place and returns how many samples were replaced. threshold ≤ 0
/// disables. See spike_repair.cc for the filter.
int RepairSpikes(const std::vector<double>& t, std::vector<double>* x, double threshold,
                 int half_window);

}  // namespace mjls::identification::internal
