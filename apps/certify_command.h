#pragma once

// `mjls certify` as options over a scenario: what the command and the Python
// module (mjls.certify) both call before hri::CertifyScenario, so that both
// refuse the same values with the same messages and give the same JSON.

#include <cstdint>
#include <optional>
#include <string>

#include "mjls/hri/certificate.h"
#include "mjls/hri/scenario.h"

namespace mjls::apps {

/// The options of `mjls certify` that are not files (README "certify", docs/certify.md).
struct CertifySettings {
  std::string controller;             ///< "lqr" or "rr"; empty: the scenario's `controller:`, else lqr
  std::optional<int> plants;          ///< N; unset: 10000
  double confidence = 0.99;           ///< 1 − β, in (0, 1)
  std::optional<std::uint64_t> seed;  ///< S; unset: robustness.seed
  std::string K_v, B_v, grid;         ///< "lo:hi", "lo:hi", "nK,nB"; empty: the scenario's robustness:
  std::string region = "given";       ///< "given" (the grid as it is) or "safe" (SafeImpedanceRegion first)
  double margin = 1e-3;               ///< of --region safe, on the |λ| scale
  int threads = 0;                    ///< 0: the hardware count
};

/// The certificate's options: the settings over the scenario, whose robustness
/// region, grid and seed they change in *scenario. Every check runs before any
/// computation; throws BadInput naming the flag (or, for the scenario's own
/// fields, `label` and the key).
hri::ScenarioCertifyOptions CertifyOptionsFor(const CertifySettings& settings, hri::Scenario* scenario,
                                              const std::string& label);

}  // namespace mjls::apps
