#include "mjls/io/problem_file.h"

#include <cmath>
#include <stdexcept>

#include "mjls/io/yaml_fields.h"
#include "mjls/core/discretization.h"

namespace mjls::io {

using BadInput = std::invalid_argument;
namespace {


const std::vector<std::string> kTopKeys = {"transition", "modes",       "Q",       "R",      "sample_time",
                                           "terminal",   "horizon",     "tolerance", "robust", "name",
                                           "description", "discount"};
const std::vector<std::string> kModeKeys = {"F", "A", "B", "Q", "R", "S", "H", "E_F", "E_B"};

// The mapping, its known keys, and not a scenario file.
void CheckKeys(const YAML::Node& root) {
  if (!root.IsMap()) throw BadInput("problem file: expected a mapping with transition and modes");
  RefuseScenarioFile(root);
  RejectUnknownKeys(root, "", kTopKeys);
}

core::MarkovChain ReadChain(const YAML::Node& root) {
  const Eigen::MatrixXd transition = ReadMatrix(Require(root, "", "transition"), "transition");
  return core::MarkovChain(transition);  // its messages start with "transition: "
}

// `sample_time:` present: every mode is continuous-time (A, B), discretized by ZOH.
std::optional<double> ReadSampleTime(const YAML::Node& root) {
  if (!root["sample_time"]) return std::nullopt;
  const double T = ReadDouble(root["sample_time"], "sample_time");
  if (!(T > 0.0) || !std::isfinite(T))
    throw BadInput("sample_time: expected a finite number > 0 (seconds; the modes' A, B are discretized by ZOH)");
  return T;
}

// The entries of `modes:`, one per row of the transition matrix.
std::vector<YAML::Node> ModeNodes(const YAML::Node& root, int s) {
  const YAML::Node modes = Require(root, "", "modes");
  if (!modes.IsSequence() || static_cast<int>(modes.size()) != s)
    throw BadInput("modes: expected a list of " + std::to_string(s) + " entries (one per row of transition)");
  std::vector<YAML::Node> nodes;
  for (int i = 0; i < s; ++i) {
    RejectUnknownKeys(modes[i], ItemKey("modes", i), kModeKeys);
    nodes.push_back(modes[i]);
  }
  return nodes;
}

std::string ModeKey(int i) { return ItemKey("modes", i); }

// F_i, B_i of mode i: given (discrete time), or A_i, B_i discretized with sample time T.
// `without_input`: every mode of the file gives no B (a plain stability question,
// x_{k+1} = F_i x_k): B_i is an n×1 zero column, so the system has one input no
// gain can use.
core::DiscretePair ReadPlant(const YAML::Node& mode, int i, const std::optional<double>& T, bool without_input) {
  const std::string where = ModeKey(i);
  if (without_input) {
    const Eigen::MatrixXd M = ReadMatrix(Require(mode, where, T ? "A" : "F"), where + (T ? ".A" : ".F"));
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(M.rows(), 1);
    if (!T) return {M, zero};
    return WithContext(where, [&] { return core::ZeroOrderHold(M, zero, *T); });
  }
  if (T && mode["F"])
    throw BadInput(where + ".F: with sample_time the modes are continuous-time: give A and B (dx/dt = A x + B u), "
                           "not F");
  if (!T && mode["A"])
    throw BadInput(where + ".A: a continuous-time mode needs sample_time: (the ZOH sample time [s]) at the top "
                           "level; or give the discrete-time F");
  const Eigen::MatrixXd B = ReadMatrix(Require(mode, where, "B"), where + ".B");
  if (!T) return {ReadMatrix(Require(mode, where, "F"), where + ".F"), B};
  const Eigen::MatrixXd A = ReadMatrix(Require(mode, where, "A"), where + ".A");
  return WithContext(where, [&] { return core::ZeroOrderHold(A, B, *T); });
}

core::JumpLinearSystem ReadSystem(const YAML::Node& root, bool* without_input = nullptr) {
  core::MarkovChain chain = ReadChain(root);
  const std::optional<double> T = ReadSampleTime(root);
  const std::vector<YAML::Node> modes = ModeNodes(root, chain.num_modes());
  bool no_B = without_input != nullptr;
  for (const YAML::Node& mode : modes) no_B = no_B && mode.IsMap() && !mode["B"];
  if (without_input != nullptr) *without_input = no_B;
  std::vector<Eigen::MatrixXd> F, B;
  std::vector<core::ModeUncertainty> uncertainty;
  for (int i = 0; i < chain.num_modes(); ++i) {
    const core::DiscretePair plant = ReadPlant(modes[i], i, T, no_B);
    F.push_back(plant.F);
    B.push_back(plant.G);
    const std::string where = ModeKey(i);
    const YAML::Node& mode = modes[i];
    const int present = (mode["H"] ? 1 : 0) + (mode["E_F"] ? 1 : 0) + (mode["E_B"] ? 1 : 0);
    if (present != 0 && present != 3) throw BadInput(where + ": expected all of H, E_F, E_B or none of them");
    if (present == 3)
      uncertainty.push_back({ReadMatrix(mode["H"], where + ".H"), ReadMatrix(mode["E_F"], where + ".E_F"),
                             ReadMatrix(mode["E_B"], where + ".E_B")});
  }
  if (!uncertainty.empty() && static_cast<int>(uncertainty.size()) != chain.num_modes())
    throw BadInput("modes: H, E_F, E_B must be given for every mode or for none");
  return WithContext("modes", [&] { return core::JumpLinearSystem(chain, F, B, uncertainty); });
}

// A weight: a number w is w·I (size×size), otherwise a matrix (list of rows).
Eigen::MatrixXd ReadWeight(const YAML::Node& node, const std::string& where, int size) {
  if (node.IsScalar()) return ReadDouble(node, where) * Eigen::MatrixXd::Identity(size, size);
  return ReadMatrix(node, where);
}

// Q (or R) of every mode: one shared at the top level, or one per mode; never both.
std::vector<Eigen::MatrixXd> ReadWeights(const YAML::Node& root, const std::string& key, int size) {
  const YAML::Node modes = root["modes"];
  std::vector<Eigen::MatrixXd> W;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string where = ModeKey(static_cast<int>(i));
    const YAML::Node own = modes[i][key];
    if (root[key] && own)
      throw BadInput(where + "." + key + ": given both here and at the top level (" + key +
                     ": shared by all modes); keep one");
    if (!root[key] && !own)
      throw BadInput(where + "." + key + ": missing required key (or give one " + key +
                     ": for all modes at the top level)");
    W.push_back(own ? ReadWeight(own, where + "." + key, size) : ReadWeight(root[key], key, size));
  }
  return W;
}

// The general cost's extras (core::QuadraticWeights::General): `S` per mode (n×m cross term, MATLAB's N;
// 0 where absent) and `discount` β at the top level; nullopt when the file gives neither.
struct CostExtras {
  std::vector<Eigen::MatrixXd> S;
  double discount = 1.0;
};

std::optional<CostExtras> ReadCostExtras(const YAML::Node& root, int n, int m) {
  const YAML::Node modes = root["modes"];
  bool any = static_cast<bool>(root["discount"]);
  for (std::size_t i = 0; i < modes.size(); ++i) any = any || modes[i]["S"];
  if (!any) return std::nullopt;
  CostExtras extras;
  if (root["discount"]) extras.discount = ReadDouble(root["discount"], "discount");
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const YAML::Node S = modes[i]["S"];
    extras.S.push_back(S ? ReadMatrix(S, ModeKey(static_cast<int>(i)) + ".S") : Eigen::MatrixXd::Zero(n, m));
  }
  return extras;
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
  for (int i = 0; i < s; ++i) terminal.push_back(ReadMatrix(node[i], ItemKey("terminal", i)));
  return terminal;
}

core::RecursionOptions ReadRecursion(const YAML::Node& root) {
  core::RecursionOptions recursion;
  if (root["horizon"]) {
    const double horizon = ReadDouble(root["horizon"], "horizon");
    if (!(horizon >= 1.0) || horizon != std::floor(horizon) || horizon > core::kMaxRecursionSteps)
      throw BadInput("horizon: expected an integer number of steps in 1.." + std::to_string(core::kMaxRecursionSteps));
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

// Emitters: the decoders above read backwards.

// The common value of every mode's Q (or R), if they are all equal.
std::optional<Eigen::MatrixXd> Shared(const std::vector<Eigen::MatrixXd>& W) {
  for (const auto& Wi : W)
    if (Wi.rows() != W[0].rows() || Wi.cols() != W[0].cols() || Wi != W[0]) return std::nullopt;
  return W[0];
}

// c when every P_i(N) = c·I.
std::optional<double> IdentityScale(const std::vector<Eigen::MatrixXd>& terminal) {
  const double c = terminal[0](0, 0);
  for (const auto& P : terminal)
    if (P != c * Eigen::MatrixXd::Identity(P.rows(), P.cols())) return std::nullopt;
  return c;
}

void EmitNumber(YAML::Emitter& out, double value) {
  if (std::isinf(value)) out << (value > 0 ? ".inf" : "-.inf");
  else out << value;
}

void EmitKeyMatrix(YAML::Emitter& out, const std::string& key, const Eigen::MatrixXd& M) {
  out << YAML::Key << key << YAML::Value;
  EmitMatrix(out, M);
}

void EmitModes(const core::DesignProblem& p, const std::optional<Eigen::MatrixXd>& Q,
               const std::optional<Eigen::MatrixXd>& R, YAML::Emitter& out) {
  const core::JumpLinearSystem& sys = p.system;
  out << YAML::Key << "modes" << YAML::Value << YAML::BeginSeq;
  for (int i = 0; i < sys.num_modes(); ++i) {
    out << YAML::BeginMap;
    EmitKeyMatrix(out, "F", sys.F(i));
    EmitKeyMatrix(out, "B", sys.B(i));
    if (!Q) EmitKeyMatrix(out, "Q", p.weights.Q(i));
    if (!R) EmitKeyMatrix(out, "R", p.weights.R(i));
    if (p.weights.has_cross_term()) EmitKeyMatrix(out, "S", p.weights.S(i));
    if (sys.has_uncertainty()) {
      EmitKeyMatrix(out, "H", sys.uncertainty(i).H);
      EmitKeyMatrix(out, "E_F", sys.uncertainty(i).E_F);
      EmitKeyMatrix(out, "E_B", sys.uncertainty(i).E_B);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void EmitSettings(const core::DesignProblem& p, YAML::Emitter& out) {
  out << YAML::Key << "terminal" << YAML::Value;
  if (const std::optional<double> c = IdentityScale(p.terminal)) {
    out << *c;
  } else {
    out << YAML::BeginSeq;
    for (const auto& P : p.terminal) EmitMatrix(out, P);
    out << YAML::EndSeq;
  }
  out << YAML::Key << "horizon" << YAML::Value << p.recursion.max_iterations;
  out << YAML::Key << "tolerance" << YAML::Value << p.recursion.tolerance;
  if (p.weights.discount() != 1.0) {
    out << YAML::Key << "discount" << YAML::Value;
    EmitNumber(out, p.weights.discount());
  }
  if (!p.robust) return;
  out << YAML::Key << "robust" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "mu" << YAML::Value;
  EmitNumber(out, p.robust->mu);
  out << YAML::Key << "alpha" << YAML::Value << p.robust->alpha;
  if (p.robust->rcond_warning != core::RobustOptions{}.rcond_warning)
    out << YAML::Key << "rcond_warning" << YAML::Value << p.robust->rcond_warning;
  out << YAML::EndMap;
}

}  // namespace

std::string EmitDesignProblem(const core::DesignProblem& p, const std::vector<std::string>& comment) {
  std::vector<Eigen::MatrixXd> Q, R;
  for (int i = 0; i < p.weights.num_modes(); ++i) {
    Q.push_back(p.weights.Q(i));
    R.push_back(p.weights.R(i));
  }
  const std::optional<Eigen::MatrixXd> shared_Q = Shared(Q), shared_R = Shared(R);
  YAML::Emitter out;
  out << YAML::DoublePrecision(17) << YAML::BeginMap;
  EmitKeyMatrix(out, "transition", p.system.chain().transition());
  if (shared_Q) EmitKeyMatrix(out, "Q", *shared_Q);
  if (shared_R) EmitKeyMatrix(out, "R", *shared_R);
  EmitModes(p, shared_Q, shared_R, out);
  EmitSettings(p, out);
  out << YAML::EndMap;
  std::string header;
  for (const auto& line : comment) header += (line.empty() ? "#" : "# " + line) + "\n";
  return header + ShortestDecimals(std::string(out.c_str())) + "\n";
}

void RefuseScenarioFile(const YAML::Node& root) {
  if (!root.IsMap() || root["modes"] || !(root["robot"] || root["human_modes"])) return;
  throw BadInput(
      "this is a scenario file (robot:, human_modes:, lqr:, ...), which mjls analyze, reproduce, tune and calibrate "
      "read with --scenario; mjls design and mjls stability read a problem file (transition:, modes:), and "
      "`mjls export --scenario FILE --problem OUT.yaml` writes the scenario's one");
}

core::DesignProblem ParseDesignProblem(const YAML::Node& root) {
  CheckKeys(root);
  core::JumpLinearSystem system = ReadSystem(root);
  const int n = system.num_states(), m = system.num_inputs();
  const std::vector<Eigen::MatrixXd> Q = ReadWeights(root, "Q", n), R = ReadWeights(root, "R", m);
  const std::optional<CostExtras> extras = ReadCostExtras(root, n, m);
  core::QuadraticWeights weights = WithContext("modes", [&] {
    return extras ? core::QuadraticWeights::General(Q, R, extras->S, extras->discount) : core::QuadraticWeights(Q, R);
  });
  WithContext("modes", [&] { weights.CheckCompatible(system); });
  std::vector<Eigen::MatrixXd> terminal = ReadTerminal(root, system);
  const core::RecursionOptions recursion = ReadRecursion(root);
  std::optional<core::RobustOptions> robust = ReadRobust(root, recursion);
  return core::DesignProblem{std::move(system), std::move(weights), std::move(terminal), recursion, robust};
}

core::DesignProblem LoadDesignProblem(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  return WithContext(path, [&] { return ParseDesignProblem(root); });
}

core::JumpLinearSystem ParseProblemSystem(const YAML::Node& root, bool* without_input) {
  CheckKeys(root);
  core::JumpLinearSystem system = ReadSystem(root, without_input);
  core::CheckSecondMomentSize(system.num_modes(), system.num_states(), "modes");  // before 𝒯 is formed
  return system;
}

core::JumpLinearSystem LoadProblemSystem(const std::string& path, bool* without_input) {
  const YAML::Node root = LoadYamlFile(path);
  return WithContext(path, [&] { return ParseProblemSystem(root, without_input); });
}

}  // namespace mjls::io
