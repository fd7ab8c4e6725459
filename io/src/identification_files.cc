#include "mjls/io/identification_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mjls/core/format.h"
#include "mjls/core/markov_chain.h"
#include "mjls/io/json.h"
#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace mjls::io {

namespace id = mjls::identification;

namespace {

std::string Format(double v, int precision = 6) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json ErrorsJson(const std::vector<id::ModeEstimate>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : modes) {
    nlohmann::json j = {{"mode", m.mode}};
    AddUncertaintyJson(m, &j);
    out.push_back(j);
  }
  return out;
}

}  // namespace

ScenarioNode LoadScenarioNode(const std::string& path) {
  if (!path.empty()) return {LoadYamlFile(path), path, ""};
  try {
    return {YAML::Load(DefaultScenarioText()), std::string(kDefaultScenarioName) + " (built in)", ""};
  } catch (const YAML::Exception& e) {
    throw BadInput(std::string(kDefaultScenarioName) + " (built in): not valid YAML (" + e.msg + ")");
  }
}

// Only the load side robot.{J_plat, C_plat, jacobian} is needed (and validated
// by identification); other keys are tolerated, the other fields stay 0.
// (scenario_file.h's ParseRobot wants all ten keys, which a log-only scenario
// such as scenarios/identification_example.yaml need not have.)
hri::RobotParameters ReadRobot(const ScenarioNode& scenario) {
  if (!scenario.context.empty())  // the same, its messages prefixed with the context
    return WithContext(scenario.context, [&] { return ReadRobot({scenario.root, scenario.name, ""}); });
  const YAML::Node robot = Require(scenario.root, "", "robot");
  hri::RobotParameters r;
  r.J_plat = ReadDouble(Require(robot, "robot", "J_plat"), "robot.J_plat");
  r.C_plat = ReadDouble(Require(robot, "robot", "C_plat"), "robot.C_plat");
  r.jacobian = ReadDouble(Require(robot, "robot", "jacobian"), "robot.jacobian");
  return r;
}

std::vector<hri::HumanParameters> ReadHumanModes(const ScenarioNode& scenario) {
  const YAML::Node modes = Require(scenario.root, "", "human_modes");
  if (!modes.IsSequence() || modes.size() == 0) {
    throw BadInput(scenario.name + ": human_modes: expected a non-empty list of {J_h, C_h, K_h}");
  }
  std::vector<hri::HumanParameters> out;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string where = ItemKey("human_modes", i);
    hri::HumanParameters h;
    h.J_h = ReadDouble(Require(modes[i], where, "J_h"), where + ".J_h");
    h.C_h = ReadDouble(Require(modes[i], where, "C_h"), where + ".C_h");
    h.K_h = ReadDouble(Require(modes[i], where, "K_h"), where + ".K_h");
    out.push_back(h);
  }
  return out;
}


void AddUncertaintyJson(const id::ModeEstimate& m, nlohmann::json* json) {
  const char* names[3] = {"J_h", "C_h", "K_h"};
  nlohmann::json std_error, ci, model, log_cov = nlohmann::json::array();
  for (int a = 0; a < 3; ++a) {
    std_error[names[a]] = Number(m.std_error[a]);
    ci[names[a]] = nlohmann::json::array({Number(m.ci95[a][0]), Number(m.ci95[a][1])});
    model[names[a]] = m.covariance_model;  // which model each interval came from
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b < 3; ++b) row.push_back(Number(m.log_covariance[a][b]));
    log_cov.push_back(row);
  }
  (*json)["std"] = std_error;
  (*json)["ci95"] = ci;
  (*json)["covariance_model"] = model;
  // The full covariance of log θ, from which the intervals come (the personalize step's input).
  (*json)["log_covariance"] = {{"parameters", {"log J_h", "log C_h", "log K_h"}}, {"matrix", log_cov}};
}

SimulationSetUp SetUpSimulation(SimulationRequest request, ScenarioNode scenario) {
  SimulationSetUp out;
  out.robot = ReadRobot(scenario);
  out.human = ReadHumanModes(scenario);
  out.transition = ReadMatrix(Require(scenario.root, "", "transition"), "transition");
  id::SyntheticLogOptions& o = request.log;
  if (request.segment_min || request.segment_max) {
    if (!request.mean_dwell.empty())
      throw std::invalid_argument(
          "mean_dwell/segment_min/segment_max: a mean dwell or dwell segments, not both (segments set the dwell)");
    o.switching = id::ModeSwitching::kSegments;
    if (request.segment_min) o.segment_min = *request.segment_min;
    if (request.segment_max) o.segment_max = *request.segment_max;
  }
  if (request.sample_rate) {
    if (!(*request.sample_rate > 0 && std::isfinite(*request.sample_rate)))
      throw std::invalid_argument("sample_rate: expected a finite number > 0 [Hz], got " +
                                  core::FormatNumber(*request.sample_rate));
    o.sample_rate = *request.sample_rate;
  } else if (scenario.root["sample_time"]) {
    const double ts = ReadDouble(scenario.root["sample_time"], "sample_time");
    if (!(ts > 0)) throw std::invalid_argument(scenario.name + ": sample_time: expected > 0");
    o.sample_rate = 1.0 / ts;
  }
  if (!(request.encoder_counts >= 0)) throw std::invalid_argument("encoder_counts: expected >= 0");
  if (request.encoder_counts > 0) o.encoder_resolution = 2.0 * M_PI / request.encoder_counts;
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  // The readable dwell converted once to the chain per step (core::PerStepChain).
  std::vector<double> dwell = request.mean_dwell;
  std::string where = "mean_dwell";
  const YAML::Node sim = scenario.root["simulation"];
  if (dwell.empty() && o.switching == id::ModeSwitching::kPerStep && sim && sim.IsMap() && sim["mean_dwell"]) {
    where = scenario.name + ": simulation.mean_dwell";
    const Eigen::VectorXd d = ReadVector(sim["mean_dwell"], where);
    dwell.assign(d.data(), d.data() + d.size());
  }
  if (!dwell.empty()) {
    Eigen::VectorXd d = Eigen::VectorXd::Constant(out.transition.rows(), dwell.front());
    if (dwell.size() > 1) d = Eigen::Map<const Eigen::VectorXd>(dwell.data(), static_cast<Eigen::Index>(dwell.size()));
    out.transition = core::PerStepChain(out.transition, d, 1.0 / o.sample_rate, where);
  }
  out.options = o;
  out.scenario = std::move(scenario);
  return out;
}

namespace {

nlohmann::json IdentificationJson(const id::IdentificationResult& result) {
  nlohmann::json modes = nlohmann::json::array();
  const char* names[3] = {"J_h", "C_h", "K_h"};
  for (const auto& m : result.modes) {
    nlohmann::json j;
    j["mode"] = m.mode;
    const double value[3] = {m.estimate.J_h, m.estimate.C_h, m.estimate.K_h};
    for (int a = 0; a < 3; ++a) j[names[a]] = Number(value[a]);
    AddUncertaintyJson(m, &j);
    j["segments"] = m.segments;
    j["samples"] = m.samples;
    j["nrmse"] = Number(m.nrmse);
    // The mode's outcome: what the one-line warnings say, as fields.
    j["status"] = {{"termination", !m.converged      ? "not_converged"
                                   : !m.covariance_ok ? "not_identifiable"
                                                      : "converged"},
                   {"iterations", m.iterations},
                   {"message", m.message}};
    if (m.force_noise > 0 || m.phi_white_noise > 0 || m.omega_white_noise > 0) {
      j["noise_model"] = {{"F_s_N", Number(m.force_noise)}, {"phi_l_rad", Number(m.phi_white_noise)}};
      if (m.sigma_omega > 0) j["noise_model"]["omega_l_rad_s"] = Number(m.omega_white_noise);
    }
    modes.push_back(j);
  }
  return {{"modes", modes}, {"warnings", result.warnings}};
}

// The transition per step and its intervals, dwell times (the keys of the unlabeled path's AddSwitchingJson).
void AddTransitionJson(const id::TransitionEstimate& e, nlohmann::json* json) {
  const Eigen::Index s = e.P.rows();
  const Eigen::MatrixXd rate = (e.P - Eigen::MatrixXd::Identity(s, s)) / e.sample_time;
  (*json)["transition"] = {{"per_sample", ToJson(e.P)},           {"sample_time_s", e.sample_time},
                           {"rate_per_s", ToJson(rate)},           {"ci95_lower", ToJson(e.lower)},
                           {"ci95_upper", ToJson(e.upper)},        {"counts", ToJson(e.counts)},
                           {"estimate", "from the labels: one-step transition counts, 95 % Wilson intervals"}};
  nlohmann::json dwell = nlohmann::json::array(), interval = nlohmann::json::array();
  for (Eigen::Index i = 0; i < s; ++i) {
    dwell.push_back(Number(e.mean_dwell(i)));
    interval.push_back({Number(e.mean_dwell_lower(i)), Number(e.mean_dwell_upper(i))});
  }
  (*json)["dwell_time_s"] = dwell;
  (*json)["dwell_time_s_ci95"] = interval;
}

// The scenario with the identified human_modes and the estimated transition (at
// the scenario's sample_time when it has one; see ResampleTransition).
// `by_K_h`: the modes were decoded (numbered by increasing K_h), and the
// scenario's per-mode keys are renumbered to follow them.
std::string ScenarioWithChain(const ScenarioNode& scenario, const id::IdentificationResult& result,
                              const Eigen::MatrixXd& transition, double logs_sample_time, bool by_K_h) {
  YAML::Node root = YAML::Clone(scenario.root);
  std::string dropped;
  const YAML::Node old = root["human_modes"];
  const std::size_t s = result.modes.size();
  const bool same_count = old && old.IsSequence() && old.size() == s;
  if (by_K_h || !same_count) {
    // Decoded modes are numbered by increasing K_h; the scenario's per-mode keys
    // follow their modes: the scenario's k-th smallest K_h is decoded mode k.
    if (same_count) {
      std::vector<int> order(s);
      std::vector<double> K_h(s);
      for (std::size_t i = 0; i < s; ++i) {
        order[i] = static_cast<int>(i);
        K_h[i] = ReadDouble(Require(old[i], ItemKey("human_modes", i), "K_h"), ItemKey("human_modes", i) + ".K_h");
      }
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return K_h[a] < K_h[b]; });
      root = PermuteScenarioModes(root, order);
    } else {
      // Another number of modes (decoded, or set by the labels): per-mode keys cannot be carried over.
      std::vector<std::string> keys;
      root = DropPerModeScenarioKeys(root, &keys);
      for (const auto& k : keys) dropped += (dropped.empty() ? "" : ", ") + k;
    }
  }
  YAML::Node modes(YAML::NodeType::Sequence);
  for (const auto& m : result.modes) {
    YAML::Node h;
    h["J_h"] = m.estimate.J_h;
    h["C_h"] = m.estimate.C_h;
    h["K_h"] = m.estimate.K_h;
    h.SetStyle(YAML::EmitterStyle::Flow);
    modes.push_back(h);
  }
  root["human_modes"] = modes;
  std::string what;
  {
    double sample_time = logs_sample_time;
    if (root["sample_time"]) sample_time = ReadDouble(root["sample_time"], "sample_time");
    const Eigen::MatrixXd P = ResampleTransition(transition, logs_sample_time, sample_time);
    YAML::Node transition(YAML::NodeType::Sequence);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      YAML::Node row(YAML::NodeType::Sequence);
      for (Eigen::Index j = 0; j < P.cols(); ++j) row.push_back(P(i, j));
      row.SetStyle(YAML::EmitterStyle::Flow);
      transition.push_back(row);
    }
    root["transition"] = transition;
    what = "human_modes and transition (per step of " + Format(sample_time) + " s" +
           (sample_time == logs_sample_time ? "" : ", resampled from the logs' " + Format(logs_sample_time) + " s") +
           ")";
  }
  // The person's spread: per mode, the estimates (medians) and the fit's covariance of their logs, in place of
  // the population's relative_std (docs/certify.md), when every mode has a usable covariance.
  if (YAML::Node robustness = root["robustness"]; robustness && robustness.IsMap()) {
    YAML::Node distribution(YAML::NodeType::Sequence);
    std::string unusable;
    for (const auto& m : result.modes) {
      bool finite = m.covariance_ok;
      YAML::Node covariance(YAML::NodeType::Sequence);
      for (const auto& row : m.log_covariance) {
        YAML::Node r(YAML::NodeType::Sequence);
        for (double v : row) {
          finite = finite && std::isfinite(v);
          r.push_back(v);
        }
        r.SetStyle(YAML::EmitterStyle::Flow);
        covariance.push_back(r);
      }
      if (!finite) unusable += (unusable.empty() ? "" : ", ") + std::to_string(m.mode);
      YAML::Node mean;
      mean["J_h"] = m.estimate.J_h;
      mean["C_h"] = m.estimate.C_h;
      mean["K_h"] = m.estimate.K_h;
      mean.SetStyle(YAML::EmitterStyle::Flow);
      YAML::Node entry;
      entry["mean"] = mean;
      entry["log_covariance"] = covariance;
      distribution.push_back(entry);
    }
    if (unusable.empty()) {
      robustness.remove("relative_std");
      robustness["human_distribution"] = distribution;
      what += " and robustness.human_distribution (per mode, the estimates and the fit's covariance of their logs, "
              "in place of relative_std)";
    } else {
      what += "; robustness keeps its spread (no usable covariance of mode(s) " + unusable + ")";
    }
  }
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(what + " identified by `mjls identify` from the logs; other keys copied from " +
                       scenario.name + (by_K_h ? " (modes renumbered by increasing K_h)" : "") +
                       (dropped.empty() ? "" : "; dropped (per mode, another number of modes): " + dropped));
  out << root;
  return std::string(out.c_str()) + "\n";
}

void AddSwitchingJson(const id::SessionResult& report, nlohmann::json* json) {
  const id::SwitchingResult& r = report.switching;
  const Eigen::Index s = r.transition.rows();
  const Eigen::MatrixXd rate = (r.transition - Eigen::MatrixXd::Identity(s, s)) / r.sample_time;
  const id::TransitionEstimate& c = r.chain;
  (*json)["transition"] = {{"per_sample", ToJson(r.transition)},
                           {"sample_time_s", r.sample_time},
                           {"rate_per_s", ToJson(rate)},
                           {"ci95_lower", ToJson(c.lower)},
                           {"ci95_upper", ToJson(c.upper)},
                           {"counts", ToJson(c.counts)},
                           {"estimate", "from the HMM: expected one-step transition counts, 95 % Wilson intervals"}};
  // dwell_time_s as on the labeled path: the chain's mean dwell T_s/(1 − p_ii).
  nlohmann::json dwell = nlohmann::json::array(), interval = nlohmann::json::array(), runs = nlohmann::json::array();
  for (Eigen::Index i = 0; i < s; ++i) {
    dwell.push_back(Number(c.mean_dwell(i)));
    interval.push_back({Number(c.mean_dwell_lower(i)), Number(c.mean_dwell_upper(i))});
  }
  for (double d : r.dwell_time_s) runs.push_back(Number(d));
  (*json)["dwell_time_s"] = dwell;
  (*json)["dwell_time_s_ci95"] = interval;
  (*json)["decoded_run_s"] = runs;
  (*json)["log_likelihood"] = r.log_likelihood;
  (*json)["hmm"] = {{"parameters", r.parameters},
                    {"samples", r.samples},
                    {"em_iterations", r.em_iterations},
                    {"reseeds", r.reseeds},
                    {"ambiguous_fraction", r.ambiguous_fraction},
                    {"short_runs", r.short_runs},
                    {"short_run_samples", r.short_run_samples}};
  if (report.output_error.empty()) {
    (*json)["uncertainty"] = {{"std", "output_error"}, {"segmentation", "taken as known"}};
  } else {
    (*json)["uncertainty"] = {{"std", "bootstrap"},
                              {"segmentation", "re-estimated in every replicate"},
                              {"output_error", ErrorsJson(report.output_error)}};
  }
  if (!report.selection.empty()) {
    nlohmann::json table = nlohmann::json::array();
    for (const auto& row : report.selection) {
      table.push_back({{"modes", row.modes},
                       {"log_likelihood", row.log_likelihood},
                       {"parameters", row.parameters},
                       {"bic", row.bic},
                       {"status", row.fitted ? "fitted" : "not_fitted"},
                       {"reason", row.reason}});
    }
    (*json)["model_selection"] = table;
  }
  if (report.bootstrap) {
    const id::BootstrapResult& b = *report.bootstrap;
    (*json)["bootstrap"] = {
        {"replicates", b.replicates}, {"failed", b.failed}, {"label_accuracy", b.label_accuracy}};
  }
}

}  // namespace

SessionSetUp SetUpSession(identification::SessionOptions options, ScenarioNode scenario) {
  if (scenario.root["human_modes"] && scenario.root["human_modes"].IsSequence())
    options.expected_modes = static_cast<int>(scenario.root["human_modes"].size());
  options.expected_source = scenario.name;
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const hri::RobotParameters robot = ReadRobot(scenario);
  return {std::move(scenario), robot, std::move(options)};
}

nlohmann::json SessionJson(const id::SessionResult& result) {
  nlohmann::json json = IdentificationJson(result.fit);
  if (result.labeled)
    AddTransitionJson(result.chain, &json);
  else
    AddSwitchingJson(result, &json);
  return json;
}

std::string ScenarioWithModes(const ScenarioNode& scenario, const id::SessionResult& result) {
  return result.labeled ? ScenarioWithChain(scenario, result.fit, result.chain.P, result.chain.sample_time, false)
                        : ScenarioWithChain(scenario, result.fit, result.switching.transition,
                                            result.switching.sample_time, true);
}

std::string LabelsCsv(const std::vector<id::ExperimentLog>& logs, const id::SwitchingResult& result) {
  const bool several = logs.size() > 1;
  std::string out = several ? "log,t,mode,probability\n" : "t,mode,probability\n";
  char buffer[128];
  for (std::size_t i = 0; i < logs.size(); ++i) {
    for (std::size_t k = 0; k < logs[i].size(); ++k) {
      int n = several ? std::snprintf(buffer, sizeof buffer, "%zu,", i + 1) : 0;
      out.append(buffer, n);
      n = std::snprintf(buffer, sizeof buffer, "%.10g,%d,%.6g\n", logs[i].t[k], result.labels[i].mode[k],
                        result.labels[i].probability[k]);
      out.append(buffer, n);
    }
  }
  return out;
}

Eigen::MatrixXd ResampleTransition(const Eigen::MatrixXd& P, double h, double sample_time) {
  if (std::abs(sample_time - h) <= 1e-9 * h) return P;
  const Eigen::Index s = P.rows();
  Eigen::MatrixXd out = ((P - Eigen::MatrixXd::Identity(s, s)) * (sample_time / h)).exp();
  for (Eigen::Index i = 0; i < s; ++i) {
    out.row(i) = out.row(i).cwiseMax(0.0);
    out.row(i) /= out.row(i).sum();
  }
  return out;
}

}  // namespace mjls::io
