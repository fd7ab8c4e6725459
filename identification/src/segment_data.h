#pragma once

// One segment of a log, ready for the fits: the samples, and the input
// u = 𝒥 F_s − τ_h after spike repair with its interpolation slopes.

#include <vector>

#include "mjls/hri/srpar.h"
#include "mjls/identification/identify.h"
#include "mjls/identification/log.h"

namespace mjls::identification::internal {

struct SegmentData {
  Segment segment;
  std::vector<double> t, u, phi, omega;
  std::vector<double> slope;  ///< node slopes of u (cubic interpolation), empty for linear
  bool has_omega = false;
  int replaced = 0;  ///< F_s samples replaced by the spike repair
};

/// Copies `segment` of `log`, repairs F_s spikes (options.hampel_*) and forms u.
SegmentData PrepareSegment(const ExperimentLog& log, const Segment& segment,
                           const hri::RobotParameters& robot,
                           const IdentificationOptions& options);

}  // namespace mjls::identification::internal
