#pragma once

// The design problem file of `mjls design` (schema in README.md).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "mjls/core/jump_linear_system.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"

namespace mjls::apps {

/// A validated design problem: the system, its weights and terminal P_i(N),
/// the recursion's options and (with `robust:`) the RR-DMJLS options.
struct DesignProblem {
  core::JumpLinearSystem system;
  core::QuadraticWeights weights;
  std::vector<Eigen::MatrixXd> terminal;
  core::RecursionOptions recursion;
  /// Present when the file has a `robust:` section.
  std::optional<core::RobustOptions> robust;
};

/// Parses and validates a problem; throws std::invalid_argument naming the key
/// (e.g. "modes[1].B: expected 3x1, got 2x1").
DesignProblem ParseDesignProblem(const YAML::Node& root);
DesignProblem LoadDesignProblem(const std::string& path);

}  // namespace mjls::apps
