#include "problem_file.h"

#include <cmath>
#include <stdexcept>

#include "cli_support.h"

namespace mjls::apps {
namespace {

// Re-throws a core validation error with the file's key path in front, so
// that "B of mode 2: expected 3x1" reads "modes[1].B: B of mode 2: expected 3x1".
template <typename Fn>
auto WithContext(const std::string& where, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw BadInput(where + ": " + e.what());
  }
}

// The per-mode matrices of `modes:` (uncertainty for every mode or none).
struct ModeMatrices {
  std::vector<Eigen::MatrixXd> F, B, Q, R;
  std::vector<core::ModeUncertainty> uncertainty;
};

ModeMatrices ReadModes(const YAML::Node& root, int s) {
  const YAML::Node modes = Require(root, "", "modes");
  if (!modes.IsSequence() || static_cast<int>(modes.size()) != s)
    throw BadInput("modes: expected a list of " + std::to_string(s) + " entries (one per row of transition)");
  ModeMatrices m;
  for (int i = 0; i < s; ++i) {
    const std::string where = "modes[" + std::to_string(i) + "]";
    const YAML::Node mode = modes[i];
    RejectUnknownKeys(mode, where, {"F", "B", "Q", "R", "H", "E_F", "E_B"});
    m.F.push_back(ReadMatrix(Require(mode, where, "F"), where + ".F"));
    m.B.push_back(ReadMatrix(Require(mode, where, "B"), where + ".B"));
    m.Q.push_back(ReadMatrix(Require(mode, where, "Q"), where + ".Q"));
    m.R.push_back(ReadMatrix(Require(mode, where, "R"), where + ".R"));
    const int present = (mode["H"] ? 1 : 0) + (mode["E_F"] ? 1 : 0) + (mode["E_B"] ? 1 : 0);
    if (present != 0 && present != 3) throw BadInput(where + ": expected all of H, E_F, E_B or none of them");
    if (present == 3)
      m.uncertainty.push_back({ReadMatrix(mode["H"], where + ".H"), ReadMatrix(mode["E_F"], where + ".E_F"),
                               ReadMatrix(mode["E_B"], where + ".E_B")});
  }
  if (!m.uncertainty.empty() && static_cast<int>(m.uncertainty.size()) != s)
    throw BadInput("modes: H, E_F, E_B must be given for every mode or for none");
  return m;
}

// `terminal:` a scale of the identity (default 1) or one matrix per mode.
std::vector<Eigen::MatrixXd> ReadTerminal(const YAML::Node& root, const core::JumpLinearSystem& system) {
  const int s = system.num_modes();
  const YAML::Node node = root["terminal"];
  if (!node || node.IsScalar()) {
    const double scale = node ? ReadDouble(node, "terminal") : 1.0;
    if (!std::isfinite(scale) || scale < 0.0)
      throw BadInput("terminal: expected a finite number >= 0 (P_i(N) = terminal * I)");
    return core::ScaledIdentityTerminal(system, scale);
  }
  if (!node.IsSequence() || static_cast<int>(node.size()) != s)
    throw BadInput("terminal: expected a number or a list of " + std::to_string(s) + " matrices");
  std::vector<Eigen::MatrixXd> terminal;
  for (int i = 0; i < s; ++i) terminal.push_back(ReadMatrix(node[i], "terminal[" + std::to_string(i) + "]"));
  return terminal;
}

core::RecursionOptions ReadRecursion(const YAML::Node& root) {
  core::RecursionOptions recursion;
  if (root["horizon"]) {
    const double horizon = ReadDouble(root["horizon"], "horizon");
    if (!(horizon >= 1.0) || horizon != std::floor(horizon) || horizon > 2e9)
      throw BadInput("horizon: expected an integer number of steps >= 1");
    recursion.max_iterations = static_cast<int>(horizon);
  }
  if (root["tolerance"]) recursion.tolerance = ReadDouble(root["tolerance"], "tolerance");
  std::string why;
  if (!recursion.IsValid(&why)) {
    // core names its own fields; the file calls max_iterations `horizon`.
    if (why.rfind("max_iterations:", 0) == 0) why = "horizon:" + why.substr(std::string("max_iterations:").size());
    throw BadInput(why);
  }
  return recursion;
}

std::optional<core::RobustOptions> ReadRobust(const YAML::Node& root, const core::RecursionOptions& recursion) {
  const YAML::Node r = root["robust"];
  if (!r) return std::nullopt;
  RejectUnknownKeys(r, "robust", {"mu", "alpha", "rcond_warning"});
  core::RobustOptions options;
  options.recursion = recursion;
  if (r["mu"]) options.mu = ReadDouble(r["mu"], "robust.mu");
  if (r["alpha"]) options.alpha = ReadDouble(r["alpha"], "robust.alpha");
  if (r["rcond_warning"]) options.rcond_warning = ReadDouble(r["rcond_warning"], "robust.rcond_warning");
  std::string why;
  if (!options.IsValid(&why)) throw BadInput("robust." + why);
  return options;
}

}  // namespace

DesignProblem ParseDesignProblem(const YAML::Node& root) {
  if (!root.IsMap()) throw BadInput("problem file: expected a mapping with transition and modes");
  RejectUnknownKeys(root, "",
                    {"transition", "modes", "terminal", "horizon", "tolerance", "robust", "name", "description"});
  const Eigen::MatrixXd transition = ReadMatrix(Require(root, "", "transition"), "transition");
  core::MarkovChain chain = WithContext("transition", [&] { return core::MarkovChain(transition); });
  const ModeMatrices m = ReadModes(root, chain.num_modes());
  core::JumpLinearSystem system =
      WithContext("modes", [&] { return core::JumpLinearSystem(chain, m.F, m.B, m.uncertainty); });
  core::QuadraticWeights weights = WithContext("modes", [&] { return core::QuadraticWeights(m.Q, m.R); });
  WithContext("modes", [&] { weights.CheckCompatible(system); });
  std::vector<Eigen::MatrixXd> terminal = ReadTerminal(root, system);
  const core::RecursionOptions recursion = ReadRecursion(root);
  std::optional<core::RobustOptions> robust = ReadRobust(root, recursion);
  return DesignProblem{std::move(system), std::move(weights), std::move(terminal), recursion, robust};
}

DesignProblem LoadDesignProblem(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  try {
    return ParseDesignProblem(root);
  } catch (const std::invalid_argument& e) {
    throw BadInput(path + ": " + e.what());
  }
}

}  // namespace mjls::apps
