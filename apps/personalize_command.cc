// `mjls personalize LOG... --out DIR [--scenario FILE] [--modes S|auto] [--tune-evals N]
//   [--K-v lo:hi] [--B-v lo:hi] [--grid nK,nB] [--margin m] [--plants N] [--confidence c]
//   [--seed S] [--threads T] [--quiet]`: from one person's logs to a controller certified for
//   that person, in one command. The steps are those of `mjls identify --scenario-out`,
//   optionally `mjls tune` on the person's plants, and `mjls certify --region safe`, by the
//   same library calls, so that each file in DIR equals what those commands write
//   (docs/certify.md, "From logs to a certificate").

#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "commands.h"
#include "file_formats.h"
#include "certify_command.h"
#include "identify_command.h"
#include "mjls/io/personalize.h"
#include "output_files.h"
#include "processes.h"
#include "progress.h"
#include "report.h"

namespace mjls::apps {
namespace {

struct PersonalizeArgs {
  std::vector<std::string> logs;
  std::string scenario, columns, out;
  IdentifySettings identify;
  int tune_evals = 0;
  int tune_plants = 50;
  CertifyFlags certify;  // region safe; its threads are the run's
  bool quiet = false;
};

// The options' names in io::Personalize's messages, as this command's flags.
std::vector<std::string> PersonalizeOptionNames() {
  std::vector<std::string> names = kCertifyOptionNames;
  names.insert(names.end(), {"tune_evals", "tune_plants"});
  return names;
}

void RunPersonalize(const PersonalizeArgs& args) {
  if (args.out.empty()) throw BadInput("--out: expected a directory");
  io::PersonalizeOptions options;
  options.tune_evals = args.tune_evals;
  options.tune_plants = args.tune_plants;
  options.certify = CertifyRequestOf(args.certify);
  std::string why;
  if (!options.IsValid(&why)) throw BadInput(FlagNames(why, PersonalizeOptionNames()));
  const identification::SessionOptions session_options = SessionOptionsOf(args.identify);
  options.communicator = Processes();
  const identification::LogColumnMap columns = ParseColumnsFlag(args.columns);
  RejectRepeatedInputs(args.logs, "logs");
  CheckOutputDirectory("--out", args.out, "certificate.json");
  const IdentifySetup setup = SetUpIdentify(session_options, LoadScenarioNode(args.scenario));

  ProgressReporter progress("mjls personalize", args.quiet);
  const std::vector<identification::ExperimentLog> logs = ReadLogs(args.logs, columns, &progress);
  const IdentifyOutputs identified = RunIdentification(setup, logs, {/*scenario=*/true, false}, &progress);
  if (!identified.failure.empty()) throw NumericalFailure(identified.failure + "; nothing written");
  options.stage = [&progress](const std::string& stage, long long count, const std::string& unit) {
    progress.Phase(stage, count, unit);
  };
  options.on_evaluation = [&progress] { progress.Advance(); };
  options.on_plant = progress.Callback();
  const io::Personalization p = WithFlagNames(PersonalizeOptionNames(), [&] {
    return io::Personalize(setup.scenario.name, identified.fit, identified.json, identified.scenario, options);
  });
  if (p.certificate.outcome.termination == core::Termination::kNumericalFailure)
    throw NumericalFailure(p.certificate.outcome.message +
                           " (a smaller --B-v range, a smaller --margin or --tune-evals N); nothing written");
  progress.Finish();
  if (!Reports()) return;
  WriteDirectoryAtomically(args.out, p.files);
  if (!args.quiet) std::cout << p.summary << "  wrote " << args.out << "\n";
}

}  // namespace

void RegisterPersonalizeCommand(CLI::App& app) {
  auto args = std::make_shared<PersonalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "personalize",
      "From one person's logs to a controller certified for that person: identify the modes (as mjls identify "
      "--scenario-out), optionally tune Q_diag and R on the person's plants (--tune-evals), then find the stiffest "
      "safe impedance region and certify it on plants drawn afresh (as mjls certify --region safe). Writes DIR: "
      "identification.json, person.yaml, [tuning.json, tuned.yaml], certificate.json, summary.txt");
  cmd->add_option("logs", args->logs, "logs, as mjls identify reads them (CSV or .mat)")->required();
  cmd->add_option("--out", args->out, "output directory, replaced as a whole (new, empty, or an earlier run's)")
      ->required();
  cmd->add_option("--scenario", args->scenario,
                  "scenario with the robot, the design and robustness: (default: the built-in " +
                      std::string(kDefaultScenarioName) + ")");
  cmd->add_option("--columns", args->columns, "names in the logs, as mjls identify --columns");
  cmd->add_option("--modes", args->identify.modes,
                  "number of modes S or auto (logs without a mode column need it), as mjls identify --modes");
  cmd->add_flag("--ignore-mode-column", args->identify.ignore_mode_column,
                "decode the modes from the data even when the logs have a mode column");
  cmd->add_option("--tune-evals", args->tune_evals,
                  "tune Q_diag and R for stable-fraction on the person's plants with this many evaluations before "
                  "certifying (0: the scenario's weights)")
      ->capture_default_str();
  cmd->add_option("--tune-plants", args->tune_plants, "plants per mode of the tuning study")->capture_default_str();
  AddCertificateFlags(cmd, &args->certify);
  cmd->add_option("--threads", args->certify.threads, "worker threads (default: the hardware count)")->check(kAtLeastOne);
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr, no summary on stdout (errors only)");
  cmd->callback([args] { RunPersonalize(*args); });
}

}  // namespace mjls::apps
