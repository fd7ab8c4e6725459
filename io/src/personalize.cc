#include "mjls/io/personalize.h"

#include <sstream>
#include <stdexcept>

#include "mjls/core/format.h"
#include "mjls/io/json.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/study_json.h"
#include "mjls/io/tuning_json.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::io {
namespace {

constexpr char kOptimizer[] = "nlopt:LN_BOBYQA";

std::string Format(double value, int digits = 6) { return core::FormatNumber(value, digits); }

std::string Summary(const std::string& scenario_name, const identification::IdentificationResult& fit,
                    const Personalization& p) {
  std::ostringstream os;
  os << "mjls personalize: " << fit.modes.size() << " mode(s) identified from the logs (robot from "
     << scenario_name << ")\n";
  for (const auto& m : fit.modes)
    os << "  mode " << m.mode << ": J_h " << Format(m.estimate.J_h, 5) << " kg m^2, C_h " << Format(m.estimate.C_h, 5)
       << " N m s/rad, K_h " << Format(m.estimate.K_h, 5) << " N m/rad\n";
  os << "  plants drawn from "
     << (p.person.robustness.human_distribution.empty() ? "robustness.relative_std around the estimates"
                                                        : "the person's distribution (the fit's log covariance)")
     << "\n";
  if (p.tuned)
    os << "  tuned " << core::ToString(p.controller) << "-DMJLS for stable-fraction: "
       << Format(p.tuned->result.initial.value, 6) << " -> " << Format(p.tuned->result.best.value, 6) << " ("
       << p.tuned->result.evaluations << " evaluations, " << core::ToString(p.tuned->result.outcome.termination)
       << ")\n";
  const hri::SafeRegion& region = *p.certificate.region;
  os << "  safe region: K_v in [" << Format(region.K_v[0]) << ", " << Format(region.K_v[1]) << "] x B_v in ["
     << Format(region.B_v[0]) << ", " << Format(region.B_v[1]) << "]\n";
  os << "  " << p.certificate.result.Statement() << "\n";
  for (const std::string& w : p.certificate.outcome.warnings) os << "  warning: " << w << "\n";
  return os.str();
}

}  // namespace

bool PersonalizeOptions::IsValid(std::string* why) const {
  if (tune_evals < 0) return *why = "tune_evals: expected an integer >= 0 (0: no tuning)", false;
  if (tune_plants < 1) return *why = "tune_plants: expected an integer >= 1", false;
  return certify.IsValid(why);
}

Personalization Personalize(const std::string& scenario_name, const identification::IdentificationResult& fit,
                            const nlohmann::json& identification, const std::string& person_yaml,
                            const PersonalizeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  hri::CertifyRequest request = options.certify;
  request.safe_region = true;
  Personalization p;
  p.person = ParseScenario(LoadYamlText(person_yaml, "the identified scenario"));
  std::vector<std::pair<std::string, std::string>> files{{"identification.json", DumpJson(identification) + "\n"},
                                                         {"person.yaml", person_yaml}};
  // The region applies before tuning, so that tuning maximizes the stable share on the region certified.
  const std::string label = options.tune_evals > 0 ? "tuned.yaml" : "person.yaml";
  (void)WithScenarioLabel(label, [&] { return hri::CertifyOptionsFor(request, &p.person); });
  if (options.tune_evals > 0) {
    tuning::TuningRequest tuning_request;
    tuning_request.controller = p.person.controller.value_or(core::DesignMethod::kLqr);
    tuning_request.plants = options.tune_plants;
    tuning_request.threads = request.threads;
    tuning_request.communicator = options.communicator;
    const tuning::Evaluator evaluator(tuning::MakeTuningProblem(p.person, tuning_request));
    tuning::ScenarioTuningOptions tuning_options;
    tuning_options.search.max_evals = options.tune_evals;
    tuning_options.search.communicator = options.communicator;
    tuning_options.search.stop = options.stop;
    if (options.on_evaluation)
      tuning_options.search.on_evaluation = [&](const tuning::HistoryEntry&, bool) { options.on_evaluation(); };
    if (options.stage)
      options.stage(std::string("tuning Q_diag, R on the person's plants (") + kOptimizer + ")", options.tune_evals,
                    "evaluations");
    p.tuned = tuning::TuneScenario(evaluator, tuning_options);
    p.person = p.tuned->tuned;
    files.emplace_back("tuning.json", DumpJson(TuningJson(evaluator, *p.tuned, kOptimizer)) + "\n");
    files.emplace_back("tuned.yaml", EmitScenario(p.person, TunedScenarioHeader(evaluator, p.tuned->result, kOptimizer)));
  }
  hri::ScenarioCertifyOptions certify =
      WithScenarioLabel(label, [&] { return hri::CertifyOptionsFor(request, &p.person); });
  certify.certify.study.progress = options.on_plant;
  if (options.stage)
    certify.stage = [&](const std::string& stage, long long plants) {
      options.stage(stage, plants, plants > 0 ? "plants" : "");
    };
  p.controller = certify.controller;
  p.certificate = hri::CertifyScenario(p.person, certify);
  if (p.certificate.outcome.termination == core::Termination::kNumericalFailure) return p;
  files.emplace_back("certificate.json", DumpJson(CertificateJson(p.certificate, p.person, label, p.controller)));
  p.summary = Summary(scenario_name, fit, p);
  files.emplace_back("summary.txt", p.summary);
  p.files = std::move(files);
  return p;
}

}  // namespace mjls::io
