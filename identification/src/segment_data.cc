#include "segment_data.h"

#include "load_model.h"
#include "spike_repair.h"

namespace mjls::identification::internal {

SegmentData PrepareSegment(const ExperimentLog& log, const Segment& segment,
                           const hri::RobotParameters& robot,
                           const IdentificationOptions& options) {
  SegmentData d;
  d.segment = segment;
  d.has_omega = log.has_omega_l;
  const auto b = log.t.begin() + segment.begin, e = log.t.begin() + segment.end;
  d.t.assign(b, e);
  d.phi.assign(log.phi_l.begin() + segment.begin, log.phi_l.begin() + segment.end);
  if (d.has_omega) {
    d.omega.assign(log.omega_l.begin() + segment.begin, log.omega_l.begin() + segment.end);
  }
  std::vector<double> force(log.F_s.begin() + segment.begin, log.F_s.begin() + segment.end);
  d.replaced = RepairSpikes(d.t, &force, options.hampel_threshold, options.hampel_half_window);
  d.u.resize(force.size());
  for (std::size_t k = 0; k < force.size(); ++k) {
    d.u[k] = robot.jacobian * force[k] - (log.has_tau_h ? log.tau_h[segment.begin + k] : 0.0);
  }
  if (options.interpolation == InputInterpolation::kCubic) d.slope = CatmullRomSlopes(d.t, d.u);
  return d;
}

}  // namespace mjls::identification::internal
