// `mjls simulate --log`: synthetic logs for tests and for planning experiments
// (identification/synthetic.h).

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "identify_command.h"
#include "output_files.h"
#include "mjls/identification/log.h"
#include "mjls/io/identification_files.h"

namespace mjls::apps {
namespace {

namespace id = mjls::identification;

struct SimulateArgs {
  std::string log, scenario;
  io::SimulationRequest request;
  std::string mean_dwell;  // "" or seconds, one or one per mode ("1,0.5")
  bool quiet = false;
};

// The request's fields and the log options' as this command's flags.
const std::vector<std::string> kSimulateOptionNames = {
    "mean_dwell", "segment_min", "segment_max", "sample_rate", "encoder_counts", "encoder_resolution",
    "duration", "seed", "initial_mode", "excitation_phi=excitation", "f_min", "f_max", "phi_noise",
    "force_noise", "outlier_rate", "outlier_magnitude", "gaps", "gap_duration", "omega_noise", "tau_h_amplitude=tau_h"};

void RunSimulate(SimulateArgs args) {
  CheckOutputPaths({{"--log", args.log}}, {args.scenario});
  if (!args.mean_dwell.empty()) args.request.mean_dwell = ParseNumberList(args.mean_dwell, "--mean-dwell");
  const io::SimulationSetUp setup = WithFlagNames(
      kSimulateOptionNames, [&] { return io::SetUpSimulation(args.request, LoadScenarioNode(args.scenario)); });
  const id::SyntheticLogOptions& o = setup.options;
  const std::vector<hri::HumanParameters>& human = setup.human;
  const ScenarioNode& scenario = setup.scenario;
  id::ExperimentLog log = id::SimulateLog(setup.robot, human, setup.transition, o);
  const std::string text = id::FormatLogCsv(log);
  WriteFileAtomically(args.log, text);
  if (args.quiet) return;
  int switches = 0;
  std::vector<int> count(human.size() + 1, 0);
  for (std::size_t k = 0; k < log.size(); ++k) {
    ++count[log.mode[k]];
    if (k > 0 && log.mode[k] != log.mode[k - 1]) ++switches;
  }
  std::cout << "wrote " << args.log << ": " << log.size() << " samples at " << o.sample_rate
            << " Hz, " << switches << " mode switch(es), " << o.gaps << " gap(s);";
  for (std::size_t m = 1; m < count.size(); ++m) {
    std::cout << " mode " << m << ": " << count[m] << " samples" << (m + 1 < count.size() ? "," : "");
  }
  std::cout << " (scenario " << scenario.name << ")\n";
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto& o = args->request.log;
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a synthetic experiment log (load side model, multisine F_s)");
  cmd->add_option("--log", args->log, "output CSV log")->required();
  cmd->add_option("--scenario", args->scenario,
                  "scenario with robot, human_modes, transition (default: the built-in " +
                      std::string(kDefaultScenarioName) + ")");
  cmd->add_option("--duration", o.duration, "logged time [s] (gaps excluded)")->capture_default_str();
  cmd->add_option("--sample-rate", args->request.sample_rate,
                  "[Hz] (default: 1/sample_time of the scenario, else 500)");
  cmd->add_option("--seed", o.seed, "random seed")->capture_default_str()->check(kSeed);
  cmd->add_option("--mean-dwell", args->mean_dwell,
                  "mean dwell [s], one for all modes or one per mode (1,0.5): the log's modes follow the chain per "
                  "step with these dwells and the jumps of the scenario's transition (default: the scenario's "
                  "simulation.mean_dwell if it has one, else the transition per sample step as it is)");
  cmd->add_option("--segment-min", args->request.segment_min,
                  "dwell segments instead of the chain per step: shortest dwell [s] (default 1 with --segment-max); "
                  "each segment ends with a jump of the transition's embedded jump chain");
  cmd->add_option("--segment-max", args->request.segment_max, "dwell segments: longest dwell [s] (default 3 with --segment-min)");
  cmd->add_option("--initial-mode", o.initial_mode, "first mode (0: random)")->capture_default_str();
  cmd->add_option("--excitation", o.excitation_phi,
                  "F_s RMS = excitation K_h / jacobian, i.e. about this many rad of phi_l")
      ->capture_default_str();
  cmd->add_option("--f-min", o.f_min, "lowest multisine frequency [Hz]")->capture_default_str();
  cmd->add_option("--f-max", o.f_max, "highest multisine frequency [Hz]")->capture_default_str();
  cmd->add_option("--phi-noise", o.phi_noise, "white noise std on phi_l [rad]")->capture_default_str();
  cmd->add_option("--encoder-counts", args->request.encoder_counts,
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
