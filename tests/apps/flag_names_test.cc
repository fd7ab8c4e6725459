// apps::FlagNames: the libraries' messages name their options ("max_evals: ..."), the CLI
// its flags ("--max-evals: ..."); only the options listed, only before the message's ':'.

#include <string>

#include <gtest/gtest.h>

#include "cli_support.h"
#include "mjls/identification/session.h"
#include "mjls/io/option_text.h"

namespace mjls::apps {
namespace {

TEST(FlagNames, RenamesTheListedOptionsBeforeTheColon) {
  const std::vector<std::string> options{"plants", "grid", "max_evals", "K_v", "bounds"};
  EXPECT_EQ(FlagNames("max_evals: expected an integer >= 1, got 0", options), "--max-evals: expected an integer >= 1, got 0");
  EXPECT_EQ(FlagNames("plants x grid: expected at most 2e9 tests", options), "--plants x --grid: expected at most 2e9 tests");
  EXPECT_EQ(FlagNames("K_v: expected lo <= hi", options), "--K-v: expected lo <= hi");
  EXPECT_EQ(FlagNames("bounds R: given twice", options), "--bounds R: given twice");
  // A scenario's field, an unlisted option and words after the colon stay as they are.
  EXPECT_EQ(FlagNames("robustness.grid: expected two integers", options), "robustness.grid: expected two integers");
  EXPECT_EQ(FlagNames("robustness.plants_per_mode x grid: too many", options),
            "robustness.plants_per_mode x --grid: too many");
  EXPECT_EQ(FlagNames("seed: expected an integer >= 0", options), "seed: expected an integer >= 0");
  EXPECT_EQ(FlagNames("margin: the plants and the grid", options), "margin: the plants and the grid");
  EXPECT_EQ(FlagNames("gridded: expected", options), "gridded: expected");
  EXPECT_EQ(FlagNames("", options), "");
}

TEST(FlagNames, AnEntryOptionEqualsFlagNamesAnotherFlag) {
  const std::vector<std::string> options = {"excitation_phi=excitation", "f_min", "f_max"};
  EXPECT_EQ(FlagNames("excitation_phi: expected a finite number > 0, got 0", options),
            "--excitation: expected a finite number > 0, got 0");
  EXPECT_EQ(FlagNames("f_min/f_max: expected finite 0 < f_min <= f_max", options),
            "--f-min/--f-max: expected finite 0 < f_min <= f_max");
  EXPECT_EQ(FlagNames("excitation: expected", options), "excitation: expected");
}

TEST(FlagNames, APathThatHoldsAnOptionsNameStaysAsItIs) {
  const std::vector<std::string> options = {"gains", "gain_convention", "f_min", "f_max"};
  EXPECT_EQ(FlagNames("gains/matlab.json: gains[2]: expected 1x4", options), "gains/matlab.json: gains[2]: expected 1x4");
  EXPECT_EQ(FlagNames("out/gains: expected a map", options), "out/gains: expected a map");
  EXPECT_EQ(FlagNames("/tmp/gains: expected a map", options), "/tmp/gains: expected a map");
  EXPECT_EQ(FlagNames("gains paper-lqr: the published table does not fit", options),
            "--gains paper-lqr: the published table does not fit");
  EXPECT_EQ(FlagNames("gain_convention: u = -K x contradicts a.json", options),
            "--gain-convention: u = -K x contradicts a.json");
}

TEST(OptionText, OneMessagePerValueNamedByTheCaller) {
  auto message = [](auto parse) {
    try {
      parse();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([] { io::ParseGrid("3", "--grid"); }), "--grid: expected two integers >= 1 as nK,nB, got '3'");
  EXPECT_EQ(message([] { io::ParseGrid("3,0", "grid"); }), "grid: expected two integers >= 1 as nK,nB, got '3,0'");
  EXPECT_EQ(message([] { io::ParseRange("5:1", "--K-v"); }), "--K-v: expected lo:hi with 0 <= lo <= hi, got '5:1'");
  EXPECT_EQ(message([] { io::ParseDesignMethod("x", "controller"); }), "controller: expected lqr or rr, got 'x'");
  EXPECT_EQ(message([] { io::ParseModes("2.0", "modes"); }), "modes: expected a positive number of modes or auto, got '2.0'");
  EXPECT_EQ(message([] { io::ParseParameterBound("R=1", "bounds"); }), "bounds R=1: expected NAME=LO:HI");
  EXPECT_EQ(io::ParseGrid("12,3", "grid"), (std::array<int, 2>{12, 3}));
  EXPECT_EQ(io::ParseRange("0:2.5", "B_v"), (std::array<double, 2>{0.0, 2.5}));
  EXPECT_EQ(io::ParseModes("auto", "modes"), identification::kChooseModes);
  EXPECT_EQ(io::ParseModes("", "modes"), 0);
}

}  // namespace
}  // namespace mjls::apps
