#pragma once

// Gains given on the command line (`mjls analyze --gains`): the published
// Tables 3 and 5 by name, or a YAML/JSON file.

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "mjls/core/types.h"
#include "mjls/io/json.h"

namespace mjls::io {

/// The sign of a gain file. mjls and the paper write u = K x; MATLAB's dlqr,
/// python-control and Drake write u = −K x (their K is −K of mjls). Every gain
/// mjls prints or writes is u = K x and says so (kGainConventionText).
enum class GainConvention { kUnspecified, kPaper, kNegated };
/// "u = K x" / "u=Kx" → kPaper, "u = -K x" / "u=-Kx" → kNegated (spaces and '*' ignored);
/// throws BadInput("<where>: expected u = K x (the paper's) or u = -K x (MATLAB's dlqr), got '...'").
GainConvention ParseGainConvention(const std::string& text, const std::string& where);
/// The value of an option declaring the convention (the CLI's --gain-convention, Python's
/// gain_convention=): kUnspecified when not given (""), else ParseGainConvention(text, name).
GainConvention GainConventionOption(const std::string& text, const std::string& name);
/// The help text of --gain-convention (stability, analyze).
inline constexpr char kGainConventionHelp[] =
    "sign of the gains file: u=Kx (the paper's and mjls's, the default) or u=-Kx (MATLAB's dlqr, python-control, "
    "Drake); a file may say it itself with convention: u = -K x";

/// Table 3 (lqr) or Table 5 (rr) of the paper (reference/paper_results.yaml),
/// one 1×4 gain [K1 K2 K3 K_int] per mode.
std::vector<Eigen::MatrixXd> PublishedGains(core::DesignMethod table);

/// "paper-lqr" (Table 3), "paper-rr" (Table 5), or a YAML/JSON file holding
/// {"gains": [[K1, K2, K3, K_int], ...]} (one entry per mode; a list of rows
/// when there are several inputs) and optionally "convention" (or
/// "gain_convention", as mjls writes it): "u = K x" or "u = -K x". The JSON
/// written by `mjls design` ("modes": [{"K": ...}, ...]) and by `mjls analyze`
/// ("gains") is accepted as is. `declared` is the command line's
/// --gain-convention; it must agree with the file's when both are given (the
/// published tables are u = K x). Without either, u = K x. Returns the gains as
/// u = K x. Checks `modes` gains of inputs × states each. Throws BadInput naming
/// the file and the field, e.g. "g.json: gains[2]: expected 1x4 ..., got 1x3".
std::vector<Eigen::MatrixXd> LoadGains(const std::string& source, int modes, int inputs, int states,
                                       GainConvention declared = GainConvention::kUnspecified);

/// The file's content of LoadGains already read (`name` heads the messages).
std::vector<Eigen::MatrixXd> ParseGains(const YAML::Node& root, const std::string& name, int modes, int inputs,
                                        int states, GainConvention declared = GainConvention::kUnspecified);

/// The `source` of LoadGains as a reader sees it ("Table 3 (paper-lqr)", or the path).
std::string DescribeGains(const std::string& source);

}  // namespace mjls::io
