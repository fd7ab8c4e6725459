#pragma once

// The file formats the commands read and write (scenario, gains, published
// numbers, MAT logs and results) live in mjls::io; the commands use their names
// as their own. What is the CLI's alone stays here.

#include "cli_support.h"
#include "mjls/hri/design.h"
#include "mjls/io/gains_file.h"
#include "mjls/io/mat_file.h"
#include "mjls/io/paper_results_file.h"
#include "mjls/io/scenario_file.h"

namespace mjls::apps {

using io::DefaultScenarioText;
using io::DescribeGains;
using io::DropPerModeScenarioKeys;
using io::EmitScenario;
using io::GainConvention;
using io::GainConventionOption;
using io::IsMatFile;
using io::LoadGains;
using io::LoadScenario;
using io::LoadScenarioRobot;
using io::MatlabName;
using io::PaperResults;
using io::PaperResultsText;
using io::ParseGainConvention;
using io::ParseGains;
using io::ParsePaperResults;
using io::ParseRobot;
using io::ParseScenario;
using io::PermuteScenarioModes;
using io::PublishedGains;
using io::ReadLogFile;
using io::ReadLogMat;
using io::RefuseProblemFile;
using io::TunedScenarioText;
using io::kGainConventionHelp;
using io::kGainConventionText;

}  // namespace mjls::apps
