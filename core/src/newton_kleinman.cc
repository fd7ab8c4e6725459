// SolveCoupledRiccati: the steady-state LQR-DMJLS gains by Newton–Kleinman
// (newton_kleinman.h), in fixed-size storage for the small systems.

#include <stdexcept>
#include <string>

#include "newton_kleinman.h"

namespace mjls::core {

CoupledRiccatiResult SolveCoupledRiccati(const JumpLinearSystem& system, const QuadraticWeights& weights,
                                         const CoupledRiccatiOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  weights.CheckCompatible(system);
  return internal::DispatchOnSize(system.num_states(), system.num_inputs(), [&](auto N, auto M) {
    return internal::NewtonKleinman<decltype(N)::value, decltype(M)::value>(system, weights, options).Solve();
  });
}

}  // namespace mjls::core
