#pragma once

// `mjls personalize`'s steps after the identification (mjls.personalize calls the same): the
// person's scenario (the one `mjls identify --scenario-out` writes), optionally tuned for the
// share of MSS-stable tests on the person's own plants, then the stiffest safe impedance region
// found and certified on plants drawn afresh (`mjls certify --region safe`). Every file equals
// what those commands write (docs/certify.md, "From logs to a certificate").

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjls/core/types.h"
#include "mjls/hri/certificate.h"
#include "mjls/identification/identify.h"
#include "mjls/tuning/scenario_tuning.h"

namespace mjls::io {

struct PersonalizeOptions {
  /// > 0: tune Q_diag and R for stable-fraction with this many evaluations (nlopt:LN_BOBYQA) on
  /// the person's plants over the region that will be certified; 0: the scenario's weights.
  int tune_evals = 0;
  int tune_plants = 50;  ///< plants per mode of the tuning study, >= 1
  /// The certificate; its safe_region is set (the region is searched), its threads are the run's.
  hri::CertifyRequest certify;
  core::Communicator* communicator = nullptr;  ///< the processes of the tuning study (nullptr: one)
  /// Called as each stage starts: what it does, its count and unit (0 and "": no count).
  std::function<void(const std::string& stage, long long count, const std::string& unit)> stage;
  std::function<void()> on_evaluation;  ///< after each tuning evaluation
  core::ProgressCallback on_plant;      ///< per plant of the certificate's studies; may throw to abandon
  const std::atomic<bool>* stop = nullptr;  ///< stops the tuning after the current evaluation

  /// tune_evals >= 0, tune_plants >= 1 and the certificate's CertifyRequest::IsValid: every check
  /// that needs no scenario, made before any computation; *why names the option ("tune_evals: ...").
  bool IsValid(std::string* why) const;
};

struct Personalization {
  hri::Scenario person;  ///< identified, then tuned (with tune_evals > 0)
  std::optional<tuning::ScenarioTuning> tuned;
  hri::ScenarioCertificate certificate;  ///< its outcome: kNumericalFailure when no safe region exists
  core::DesignMethod controller = core::DesignMethod::kLqr;
  std::string summary;  ///< summary.txt
  /// The output directory's files, relative: identification.json, person.yaml, [tuning.json,
  /// tuned.yaml], certificate.json, summary.txt. Empty when the certificate failed.
  std::vector<std::pair<std::string, std::string>> files;
};

/// `scenario_name` names the robot's scenario in the summary; `identification` and `person_yaml`
/// are identify's JSON (SessionJson) and scenario (ScenarioWithModes) of `fit`. Throws
/// std::invalid_argument naming the options ("tune_evals: ...", the certificate request's fields)
/// or the person's scenario fields ("person.yaml: robustness.grid: ..."); a diverged design or no
/// safe region is reported in certificate.outcome (nothing in `files`).
Personalization Personalize(const std::string& scenario_name, const identification::IdentificationResult& fit,
                            const nlohmann::json& identification, const std::string& person_yaml,
                            const PersonalizeOptions& options);

}  // namespace mjls::io
