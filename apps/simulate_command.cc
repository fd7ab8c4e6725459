// `mjls simulate --log`: synthetic logs for tests and for planning experiments
// (identification/synthetic.h).

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "cli_support.h"
#include "commands.h"
#include "identify_command.h"
#include "output_files.h"
#include "mjls/io/problem_file.h"
#include "file_formats.h"
#include "mjls/core/format.h"
#include "mjls/core/markov_chain.h"
#include "mjls/hri/srpar.h"
#include "mjls/identification/log.h"
#include "mjls/identification/synthetic.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

struct SimulateArgs {
  std::string log, scenario;
  id::SyntheticLogOptions o;
  std::optional<double> segment_min, segment_max;  // given: dwell segments instead of the chain per step
  std::string mean_dwell;                          // "" or seconds, one or one per mode ("1,0.5")
  std::optional<double> sample_rate;  // unset: from the scenario's sample_time, else 500 Hz
  double encoder_counts = 0.0;
  bool quiet = false;
};

void RunSimulate(SimulateArgs args) {
  CheckOutputPaths({{"--log", args.log}}, {args.scenario});
  const ScenarioNode scenario = LoadScenarioNode(args.scenario);
  const hri::RobotParameters robot = ReadRobot(scenario);
  const std::vector<hri::HumanParameters> human = ReadHumanModes(scenario);
  Eigen::MatrixXd transition = ReadMatrix(Require(scenario.root, "", "transition"), "transition");
  if (args.segment_min || args.segment_max) {
    if (!args.mean_dwell.empty()) throw BadInput("--mean-dwell: not with --segment-min/--segment-max (segments set the dwell)");
    args.o.switching = id::ModeSwitching::kSegments;
    if (args.segment_min) args.o.segment_min = *args.segment_min;
    if (args.segment_max) args.o.segment_max = *args.segment_max;
  }
  if (args.sample_rate) {
    if (!(*args.sample_rate > 0 && std::isfinite(*args.sample_rate)))
      throw BadInput("--sample-rate: expected a finite number > 0 [Hz], got " + core::FormatNumber(*args.sample_rate));
    args.o.sample_rate = *args.sample_rate;
  } else if (scenario.root["sample_time"]) {
    const double ts = ReadDouble(scenario.root["sample_time"], "sample_time");
    if (!(ts > 0)) throw BadInput(scenario.name + ": sample_time: expected > 0");
    args.o.sample_rate = 1.0 / ts;
  }
  if (args.encoder_counts < 0) throw BadInput("--encoder-counts: expected >= 0");
  if (args.encoder_counts > 0) args.o.encoder_resolution = 2.0 * M_PI / args.encoder_counts;
  std::string why;
  if (!args.o.IsValid(&why)) throw BadInput("--" + why);
  // The log's chain: `transition` per step, with the readable dwell of
  // --mean-dwell, else the scenario's simulation.mean_dwell (the interaction
  // test's), converted once (core::PerStepChain). Not with dwell segments.
  std::vector<double> dwell;
  std::string dwell_key = "--mean-dwell";
  const YAML::Node sim = scenario.root["simulation"];
  if (!args.mean_dwell.empty()) {
    dwell = ParseNumberList(args.mean_dwell, dwell_key);
  } else if (args.o.switching == id::ModeSwitching::kPerStep && sim && sim.IsMap() && sim["mean_dwell"]) {
    dwell_key = scenario.name + ": simulation.mean_dwell";
    const Eigen::VectorXd d = ReadVector(sim["mean_dwell"], dwell_key);
    dwell.assign(d.data(), d.data() + d.size());
  }
  if (!dwell.empty()) {
    Eigen::VectorXd d = Eigen::VectorXd::Constant(transition.rows(), dwell.front());
    if (dwell.size() > 1) d = Eigen::Map<const Eigen::VectorXd>(dwell.data(), static_cast<Eigen::Index>(dwell.size()));
    transition = core::PerStepChain(transition, d, 1.0 / args.o.sample_rate, dwell_key);
  }
  id::ExperimentLog log = id::SimulateLog(robot, human, transition, args.o);
  const std::string text = id::FormatLogCsv(log);
  WriteFileAtomically(args.log, text);
  if (args.quiet) return;
  int switches = 0;
  std::vector<int> count(human.size() + 1, 0);
  for (std::size_t k = 0; k < log.size(); ++k) {
    ++count[log.mode[k]];
    if (k > 0 && log.mode[k] != log.mode[k - 1]) ++switches;
  }
  std::cout << "wrote " << args.log << ": " << log.size() << " samples at " << args.o.sample_rate
            << " Hz, " << switches << " mode switch(es), " << args.o.gaps << " gap(s);";
  for (std::size_t m = 1; m < count.size(); ++m) {
    std::cout << " mode " << m << ": " << count[m] << " samples" << (m + 1 < count.size() ? "," : "");
  }
  std::cout << " (scenario " << scenario.name << ")\n";
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto& o = args->o;
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a synthetic experiment log (load side model, multisine F_s)");
  cmd->add_option("--log", args->log, "output CSV log")->required();
  cmd->add_option("--scenario", args->scenario,
                  "scenario with robot, human_modes, transition (default: the built-in " +
                      std::string(kDefaultScenarioName) + ")");
  cmd->add_option("--duration", o.duration, "logged time [s] (gaps excluded)")->capture_default_str();
  cmd->add_option("--sample-rate", args->sample_rate,
                  "[Hz] (default: 1/sample_time of the scenario, else 500)");
  cmd->add_option("--seed", o.seed, "random seed")->capture_default_str()->check(kSeed);
  cmd->add_option("--mean-dwell", args->mean_dwell,
                  "mean dwell [s], one for all modes or one per mode (1,0.5): the log's modes follow the chain per "
                  "step with these dwells and the jumps of the scenario's transition (default: the scenario's "
                  "simulation.mean_dwell if it has one, else the transition per sample step as it is)");
  cmd->add_option("--segment-min", args->segment_min,
                  "dwell segments instead of the chain per step: shortest dwell [s] (default 1 with --segment-max); "
                  "each segment ends with a jump of the transition's embedded jump chain");
  cmd->add_option("--segment-max", args->segment_max, "dwell segments: longest dwell [s] (default 3 with --segment-min)");
  cmd->add_option("--initial-mode", o.initial_mode, "first mode (0: random)")->capture_default_str();
  cmd->add_option("--excitation", o.excitation_phi,
                  "F_s RMS = excitation K_h / jacobian, i.e. about this many rad of phi_l")
      ->capture_default_str();
  cmd->add_option("--f-min", o.f_min, "lowest multisine frequency [Hz]")->capture_default_str();
  cmd->add_option("--f-max", o.f_max, "highest multisine frequency [Hz]")->capture_default_str();
  cmd->add_option("--phi-noise", o.phi_noise, "white noise std on phi_l [rad]")->capture_default_str();
  cmd->add_option("--encoder-counts", args->encoder_counts,
                  "quantize phi_l to 2 pi / counts (0: none)");
  cmd->add_option("--encoder-resolution", o.encoder_resolution,
                  "quantize phi_l to this step [rad] (0: none)")->capture_default_str();
  cmd->add_option("--force-noise", o.force_noise, "white noise std on F_s [N]")->capture_default_str();
  cmd->add_option("--outlier-rate", o.outlier_rate, "fraction of F_s samples with a spike")
      ->capture_default_str();
  cmd->add_option("--outlier-magnitude", o.outlier_magnitude,
                  "spikes of +-[0.5, 1] x this [N]")->capture_default_str();
  cmd->add_option("--gaps", o.gaps, "number of gaps (no samples, dynamics continue)")
      ->capture_default_str();
  cmd->add_option("--gap-duration", o.gap_duration, "[s]")->capture_default_str();
  cmd->add_flag("--log-omega", o.log_omega, "log omega_l");
  cmd->add_option("--omega-noise", o.omega_noise, "white noise std on omega_l [rad/s]")
      ->capture_default_str();
  cmd->add_option("--tau-h", o.tau_h_amplitude, "RMS of the human torque multisine [N m]")
      ->capture_default_str();
  cmd->add_flag("--log-tau-h", o.log_tau_h, "log tau_h (else the torque is unmodelled)");
  cmd->add_flag("--piecewise-linear-input", o.piecewise_linear_input,
                "drive the truth with linearly interpolated sampled inputs (exact for "
                "`identify --interpolation linear`)");
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout (errors only)");
  cmd->callback([args] { RunSimulate(*args); });
}

}  // namespace mjls::apps
