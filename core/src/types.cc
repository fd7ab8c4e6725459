#include "mjls/core/types.h"

namespace mjls::core {

const char* ToString(Termination termination) {
  switch (termination) {
    case Termination::kConverged:
      return "converged";
    case Termination::kMaxIterations:
      return "max_iterations";
    case Termination::kDiverged:
      return "diverged";
    case Termination::kNotStabilizing:
      return "not_stabilizing";
    case Termination::kHorizonReached:
      return "horizon_reached";
    case Termination::kInterrupted:
      return "interrupted";
    case Termination::kTimeLimit:
      return "time_limit";
    case Termination::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

bool FromString(const std::string& name, Termination* termination) {
  for (Termination t : {Termination::kConverged, Termination::kMaxIterations,
                        Termination::kDiverged, Termination::kNotStabilizing,
                        Termination::kHorizonReached, Termination::kInterrupted, Termination::kTimeLimit,
                        Termination::kNumericalFailure}) {
    if (name == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

std::string Outcome::BriefReport() const {
  std::string text = std::string(ToString(termination)) + " after " + std::to_string(iterations) + " iterations";
  return message.empty() ? text : text + ": " + message;
}

const char* ToString(DesignMethod method) {
  return method == DesignMethod::kLqr ? "lqr" : "rr";
}

bool FromString(const std::string& name, DesignMethod* method) {
  if (name == "lqr") {
    *method = DesignMethod::kLqr;
    return true;
  }
  if (name == "rr") {
    *method = DesignMethod::kRobust;
    return true;
  }
  return false;
}

}  // namespace mjls::core
