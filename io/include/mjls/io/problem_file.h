#pragma once

// The design problem file of `mjls design` and `mjls stability` (schema in docs/cli.md).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "mjls/core/design.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/resource_bounds.h"

namespace mjls::io {

/// Parses and validates a problem; throws std::invalid_argument naming the key
/// (e.g. "modes[1].B: expected 3x1, got 2x1"). A scenario file is refused as
/// such (RefuseScenarioFile).
core::DesignProblem ParseDesignProblem(const YAML::Node& root);
core::DesignProblem LoadDesignProblem(const std::string& path);

/// The bound of ParseProblemSystem on s·n², the size of the mean-square
/// (second-moment) operator whose spectral radius `mjls stability` computes.
inline constexpr long long kMaxSecondMomentSize = core::kMaxSecondMomentSize;

/// The system alone (transition; each mode's F and B, or A and B with
/// sample_time; H, E_F, E_B if given): what `mjls stability` reads. The design
/// keys (Q, R, terminal, horizon, tolerance, robust) may be absent and are not read.
/// With `without_input` (not null), modes may all give no B (only F, or A with
/// sample_time): a plain stability question x_{k+1} = F_i x_k, read as one input
/// with B_i = 0, and *without_input says so. More than kMaxSecondMomentSize for
/// s·n² is BadInput naming the limit.
core::JumpLinearSystem ParseProblemSystem(const YAML::Node& root, bool* without_input = nullptr);
core::JumpLinearSystem LoadProblemSystem(const std::string& path, bool* without_input = nullptr);

/// The problem as a problem file that ParseDesignProblem reads back to the same
/// doubles (shortest exact decimals): Q and R written once at the top level
/// when every mode has the same, terminal as a number when every P_i(N) is the
/// same multiple of I. `comment` (lines without "# ") heads the file.
std::string EmitDesignProblem(const core::DesignProblem& problem, const std::vector<std::string>& comment);

/// Throws std::invalid_argument saying which commands read it if `root` is a scenario file
/// (robot: or human_modes:, no modes:).
void RefuseScenarioFile(const YAML::Node& root);

}  // namespace mjls::io
