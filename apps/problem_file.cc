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

}  // namespace

DesignProblem ParseDesignProblem(const YAML::Node& root) {
  if (!root.IsMap()) throw BadInput("problem file: expected a mapping with transition and modes");
  RejectUnknownKeys(root, "",
                    {"transition", "modes", "terminal", "horizon", "tolerance", "robust", "name",
                     "description"});
  const Eigen::MatrixXd transition = ReadMatrix(Require(root, "", "transition"), "transition");
  core::MarkovChain chain = WithContext("transition", [&] { return core::MarkovChain(transition); });
  const int s = chain.num_modes();

  const YAML::Node modes = Require(root, "", "modes");
  if (!modes.IsSequence() || static_cast<int>(modes.size()) != s)
    throw BadInput("modes: expected a list of " + std::to_string(s) +
                   " entries (one per row of transition)");
  std::vector<Eigen::MatrixXd> F, B, Q, R;
  std::vector<core::ModeUncertainty> uncertainty;
  int with_uncertainty = 0;
  for (int i = 0; i < s; ++i) {
    const std::string where = "modes[" + std::to_string(i) + "]";
    const YAML::Node mode = modes[i];
    RejectUnknownKeys(mode, where, {"F", "B", "Q", "R", "H", "E_F", "E_B"});
    F.push_back(ReadMatrix(Require(mode, where, "F"), where + ".F"));
    B.push_back(ReadMatrix(Require(mode, where, "B"), where + ".B"));
    Q.push_back(ReadMatrix(Require(mode, where, "Q"), where + ".Q"));
    R.push_back(ReadMatrix(Require(mode, where, "R"), where + ".R"));
    const int present = (mode["H"] ? 1 : 0) + (mode["E_F"] ? 1 : 0) + (mode["E_B"] ? 1 : 0);
    if (present != 0 && present != 3)
      throw BadInput(where + ": expected all of H, E_F, E_B or none of them");
    if (present == 3) {
      ++with_uncertainty;
      uncertainty.push_back({ReadMatrix(mode["H"], where + ".H"),
                             ReadMatrix(mode["E_F"], where + ".E_F"),
                             ReadMatrix(mode["E_B"], where + ".E_B")});
    }
  }
  if (with_uncertainty != 0 && with_uncertainty != s)
    throw BadInput("modes: H, E_F, E_B must be given for every mode or for none");

  core::JumpLinearSystem system = WithContext("modes", [&] {
    return core::JumpLinearSystem(chain, F, B, uncertainty);
  });
  core::QuadraticWeights weights = WithContext("modes", [&] { return core::QuadraticWeights(Q, R); });
  WithContext("modes", [&] { weights.CheckCompatible(system); });

  std::vector<Eigen::MatrixXd> terminal;
  const YAML::Node terminal_node = root["terminal"];
  if (!terminal_node || terminal_node.IsScalar()) {
    const double scale = terminal_node ? ReadDouble(terminal_node, "terminal") : 1.0;
    if (!std::isfinite(scale) || scale < 0.0)
      throw BadInput("terminal: expected a finite number >= 0 (P_i(N) = terminal * I)");
    terminal = core::ScaledIdentityTerminal(system, scale);
  } else {
    if (!terminal_node.IsSequence() || static_cast<int>(terminal_node.size()) != s)
      throw BadInput("terminal: expected a number or a list of " + std::to_string(s) + " matrices");
    for (int i = 0; i < s; ++i)
      terminal.push_back(ReadMatrix(terminal_node[i], "terminal[" + std::to_string(i) + "]"));
  }

  core::RecursionOptions recursion;
  if (root["horizon"]) {
    const double horizon = ReadDouble(root["horizon"], "horizon");
    if (!(horizon >= 1.0) || horizon != std::floor(horizon) || horizon > 2e9)
      throw BadInput("horizon: expected an integer number of steps >= 1");
    recursion.max_iterations = static_cast<int>(horizon);
  }
  if (root["tolerance"]) recursion.tolerance = ReadDouble(root["tolerance"], "tolerance");
  std::string why;
  if (!recursion.IsValid(&why)) throw BadInput(why);

  std::optional<core::RobustOptions> robust;
  if (const YAML::Node r = root["robust"]) {
    RejectUnknownKeys(r, "robust", {"mu", "alpha", "rcond_warning"});
    core::RobustOptions options;
    options.recursion = recursion;
    if (r["mu"]) options.mu = ReadDouble(r["mu"], "robust.mu");
    if (r["alpha"]) options.alpha = ReadDouble(r["alpha"], "robust.alpha");
    if (r["rcond_warning"]) options.rcond_warning = ReadDouble(r["rcond_warning"], "robust.rcond_warning");
    if (!options.IsValid(&why)) throw BadInput(why);
    robust = options;
  }
  return DesignProblem{std::move(system), std::move(weights), std::move(terminal), recursion,
                       robust};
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
