#include "scenario.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "cli_support.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/uncertainty_bound.h"

namespace mjls::apps {
namespace {

double ReadPositive(const YAML::Node& node, const std::string& where) {
  const double v = ReadDouble(node, where);
  if (!(v > 0.0) || !std::isfinite(v))
    throw BadInput(where + ": expected a positive finite number, got " + node.Scalar());
  return v;
}
double ReadFinite(const YAML::Node& node, const std::string& where) {
  const double v = ReadDouble(node, where);
  if (!std::isfinite(v)) throw BadInput(where + ": expected a finite number, got " + node.Scalar());
  return v;
}
double ReadNonNegative(const YAML::Node& node, const std::string& where) {
  const double v = ReadFinite(node, where);
  if (v < 0.0) throw BadInput(where + ": expected a number >= 0, got " + node.Scalar());
  return v;
}
std::uint64_t ReadSeed(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected an integer >= 0");
  const std::string text = node.Scalar();
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    throw BadInput(where + ": expected an integer >= 0, got " + text);
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    throw BadInput(where + ": expected an integer < 2^64, got " + text);
  }
}
// [lo, hi] with lo <= hi, both finite and >= 0.
void ReadRange(const YAML::Node& node, const std::string& where, double out[2]) {
  if (!node.IsSequence() || node.size() != 2) throw BadInput(where + ": expected [lo, hi]");
  out[0] = ReadNonNegative(node[0], where + "[0]");
  out[1] = ReadNonNegative(node[1], where + "[1]");
  if (out[0] > out[1]) throw BadInput(where + ": expected [lo, hi] with lo <= hi");
}
bool ReadBool(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected true or false");
  const std::string t = node.Scalar();
  if (t == "true" || t == "True" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "False" || t == "no" || t == "off") return false;
  throw BadInput(where + ": expected true or false, got " + t);
}

core::HumanParameters ReadHuman(const YAML::Node& node, const std::string& where) {
  RejectUnknownKeys(node, where, {"J_h", "C_h", "K_h"});
  core::HumanParameters h;
  h.J_h = ReadDouble(Require(node, where, "J_h"), where + ".J_h");
  h.C_h = ReadDouble(Require(node, where, "C_h"), where + ".C_h");
  h.K_h = ReadDouble(Require(node, where, "K_h"), where + ".K_h");
  h.Validate(where);
  return h;
}

core::HumanRelativeStd ReadRelativeStd(const YAML::Node& node, const std::string& where) {
  RejectUnknownKeys(node, where, {"J_h", "C_h", "K_h"});
  core::HumanRelativeStd r;
  r.J_h = ReadNonNegative(Require(node, where, "J_h"), where + ".J_h");
  r.C_h = ReadNonNegative(Require(node, where, "C_h"), where + ".C_h");
  r.K_h = ReadNonNegative(Require(node, where, "K_h"), where + ".K_h");
  for (double v : {r.J_h, r.C_h, r.K_h})
    if (v > 10.0) throw BadInput(where + ": expected relative standard deviations in [0, 10]");
  return r;
}

}  // namespace

core::RobotParameters ParseRobot(const YAML::Node& node, const std::string& where) {
  RejectUnknownKeys(node, where,
                    {"K_s", "jacobian", "J_plat", "C_plat", "J_m", "C_m", "J_p", "C_p", "N_p", "rho"});
  core::RobotParameters r;
  auto get = [&](const char* key) { return ReadDouble(Require(node, where, key), JoinKey(where, key)); };
  r.K_s = get("K_s");
  r.jacobian = get("jacobian");
  r.J_plat = get("J_plat");
  r.C_plat = get("C_plat");
  r.J_m = get("J_m");
  r.C_m = get("C_m");
  r.J_p = get("J_p");
  r.C_p = get("C_p");
  r.N_p = get("N_p");
  r.rho = get("rho");
  r.Validate();  // "robot.J_plat: expected a positive number, got ..."
  return r;
}

namespace {

YAML::Node LoadRoot(const std::string& path) {
  if (path.empty()) {
    try {
      return YAML::Load(DefaultScenarioText());
    } catch (const YAML::Exception& e) {
      throw BadInput("embedded scenarios/srpar_paper.yaml: " + e.msg);
    }
  }
  return LoadYamlFile(path);
}

// Prefixes errors with the file name.
template <typename F>
auto WithFile(const std::string& path, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw BadInput((path.empty() ? std::string("scenarios/srpar_paper.yaml (embedded)") : path) + ": " +
                   e.what());
  }
}

}  // namespace

core::RobotParameters LoadScenarioRobot(const std::string& path) {
  const YAML::Node root = LoadRoot(path);
  return WithFile(path, [&] { return ParseRobot(Require(root, "", "robot")); });
}

Scenario ParseScenario(const YAML::Node& root) {
  RejectUnknownKeys(root, "", {"sample_time", "robot", "human_modes", "transition", "lqr", "rr",
                               "impedance", "robustness", "simulation"});
  Scenario sc;
  sc.sample_time = ReadPositive(Require(root, "", "sample_time"), "sample_time");
  sc.robot = ParseRobot(Require(root, "", "robot"));

  // transition first: it fixes the number of modes.
  sc.transition = ReadMatrix(Require(root, "", "transition"), "transition");
  const core::MarkovChain chain(sc.transition);  // "transition: row 1 sums to ..."
  const int s = chain.num_modes();
  const YAML::Node modes = Require(root, "", "human_modes");
  if (!modes.IsSequence() || static_cast<int>(modes.size()) != s)
    throw BadInput("human_modes: expected a list of " + std::to_string(s) +
                   " {J_h, C_h, K_h} (one per row of transition)");
  for (int i = 0; i < s; ++i) sc.human_modes.push_back(ReadHuman(modes[i], "human_modes[" + std::to_string(i) + "]"));

  {  // lqr
    const YAML::Node n = Require(root, "", "lqr");
    RejectUnknownKeys(n, "lqr", {"Q_diag", "R", "terminal", "horizon"});
    sc.lqr.Q_diag = ReadVector(Require(n, "lqr", "Q_diag"), "lqr.Q_diag");
    if (sc.lqr.Q_diag.size() != 4) throw BadInput("lqr.Q_diag: expected 4 numbers (one per state of x)");
    for (int k = 0; k < 4; ++k)
      if (!(sc.lqr.Q_diag(k) >= 0.0) || !std::isfinite(sc.lqr.Q_diag(k)))
        throw BadInput("lqr.Q_diag[" + std::to_string(k) + "]: expected a number >= 0");
    sc.lqr.R = ReadPositive(Require(n, "lqr", "R"), "lqr.R");
    sc.lqr.terminal = ReadPositive(Require(n, "lqr", "terminal"), "lqr.terminal");
    sc.lqr.horizon = ReadInt(Require(n, "lqr", "horizon"), "lqr.horizon");
    if (sc.lqr.horizon < 1) throw BadInput("lqr.horizon: expected an integer >= 1");
  }
  {  // rr
    const YAML::Node n = Require(root, "", "rr");
    RejectUnknownKeys(n, "rr", {"mu", "alpha", "uncertainty", "bound"});
    sc.rr.mu = ReadDouble(Require(n, "rr", "mu"), "rr.mu");  // .inf: the exact limit
    if (!(sc.rr.mu > 0.0)) throw BadInput("rr.mu: expected a positive number or .inf, got " + n["mu"].Scalar());
    sc.rr.alpha = ReadPositive(Require(n, "rr", "alpha"), "rr.alpha");
    const YAML::Node u = Require(n, "rr", "uncertainty");
    if (u.IsScalar()) {
      if (u.Scalar() != "derived")
        throw BadInput("rr.uncertainty: expected `derived` or a list of per-mode {H, E_F, E_B}, got " + u.Scalar());
      sc.rr.derived = true;
    } else {
      if (!u.IsSequence() || static_cast<int>(u.size()) != s)
        throw BadInput("rr.uncertainty: expected `derived` or a list of " + std::to_string(s) +
                       " per-mode {H, E_F, E_B}");
      sc.rr.derived = false;
      for (int i = 0; i < s; ++i) {
        const std::string w = "rr.uncertainty[" + std::to_string(i) + "]";
        RejectUnknownKeys(u[i], w, {"H", "E_F", "E_B"});
        core::ModeUncertainty m;
        m.H = ReadMatrix(Require(u[i], w, "H"), w + ".H");
        m.E_F = ReadMatrix(Require(u[i], w, "E_F"), w + ".E_F");
        m.E_B = ReadMatrix(Require(u[i], w, "E_B"), w + ".E_B");
        if (m.H.rows() != 4) throw BadInput(w + ".H: expected 4 rows (n x q)");
        if (m.E_F.cols() != 4) throw BadInput(w + ".E_F: expected 4 columns (l x n)");
        if (m.E_B.cols() != 1 || m.E_B.rows() != m.E_F.rows())
          throw BadInput(w + ".E_B: expected " + std::to_string(m.E_F.rows()) + "x1 (l x m)");
        sc.rr.matrices.push_back(m);
      }
    }
    if (n["bound"]) {
      if (!sc.rr.derived) throw BadInput("rr.bound: only meaningful with `uncertainty: derived`");
      const YAML::Node b = n["bound"];
      RejectUnknownKeys(b, "rr.bound", {"samples", "coverage", "inflation", "rank_H", "rank_E", "seed"});
      sc.rr.has_bound = true;
      core::UncertaintyBoundOptions& o = sc.rr.bound;
      if (b["samples"]) o.samples = ReadInt(b["samples"], "rr.bound.samples");
      if (b["coverage"]) o.coverage = ReadFinite(b["coverage"], "rr.bound.coverage");
      if (b["inflation"]) o.inflation = ReadFinite(b["inflation"], "rr.bound.inflation");
      if (b["rank_H"]) o.rank_H = ReadInt(b["rank_H"], "rr.bound.rank_H");
      if (b["rank_E"]) o.rank_E = ReadInt(b["rank_E"], "rr.bound.rank_E");
      if (b["seed"]) o.seed = ReadSeed(b["seed"], "rr.bound.seed");
      std::string why;
      if (!o.IsValid(&why)) throw BadInput("rr.bound." + why);
    }
  }
  {  // impedance
    const YAML::Node n = Require(root, "", "impedance");
    RejectUnknownKeys(n, "impedance", {"K_v", "B_v", "epsilon", "reference"});
    sc.impedance.K_v = ReadNonNegative(Require(n, "impedance", "K_v"), "impedance.K_v");
    sc.impedance.B_v = ReadNonNegative(Require(n, "impedance", "B_v"), "impedance.B_v");
    sc.impedance.epsilon = ReadFinite(Require(n, "impedance", "epsilon"), "impedance.epsilon");
    const std::string ref = ReadString(Require(n, "impedance", "reference"), "impedance.reference");
    if (!core::FromString(ref, &sc.impedance.reference))
      throw BadInput("impedance.reference: expected torque or force, got " + ref);
  }
  {  // robustness
    const YAML::Node n = Require(root, "", "robustness");
    RejectUnknownKeys(n, "robustness",
                      {"plants_per_mode", "relative_std", "K_v", "B_v", "grid", "seed", "tolerance"});
    sc.robustness.plants_per_mode = ReadInt(Require(n, "robustness", "plants_per_mode"), "robustness.plants_per_mode");
    if (sc.robustness.plants_per_mode < 1) throw BadInput("robustness.plants_per_mode: expected an integer >= 1");
    sc.robustness.relative_std = ReadRelativeStd(Require(n, "robustness", "relative_std"), "robustness.relative_std");
    ReadRange(Require(n, "robustness", "K_v"), "robustness.K_v", sc.robustness.K_v);
    ReadRange(Require(n, "robustness", "B_v"), "robustness.B_v", sc.robustness.B_v);
    const YAML::Node g = Require(n, "robustness", "grid");
    const std::string grid_error = "robustness.grid: expected two integers >= 1";
    if (!g.IsSequence() || g.size() != 2) throw BadInput(grid_error);
    for (int k = 0; k < 2; ++k) {
      int v = 0;
      try {
        v = ReadInt(g[k], "robustness.grid[" + std::to_string(k) + "]");
      } catch (const std::invalid_argument&) {
        throw BadInput(grid_error);
      }
      if (v < 1) throw BadInput(grid_error + ", got " + g[k].Scalar());
      sc.robustness.grid[k] = v;
    }
    const double tests = static_cast<double>(sc.robustness.plants_per_mode) * sc.robustness.grid[0] *
                         sc.robustness.grid[1];
    if (tests > 1e8)
      throw BadInput("robustness: plants_per_mode x grid = " + std::to_string(tests) +
                     " tests, expected at most 1e8 (memory: two radii per test)");
    sc.robustness.seed = ReadSeed(Require(n, "robustness", "seed"), "robustness.seed");
    if (n["tolerance"]) {
      sc.robustness.tolerance = ReadNonNegative(n["tolerance"], "robustness.tolerance");
      if (!(sc.robustness.tolerance < 1.0)) throw BadInput("robustness.tolerance: expected a number in [0, 1)");
    }
  }
  {  // simulation: every key optional (defaults of core::InteractionOptions)
    const YAML::Node n = Require(root, "", "simulation");
    RejectUnknownKeys(n, "simulation",
                      {"controller", "K_v", "B_v", "duration", "seed", "initial_mode", "mode_period",
                       "reference", "human_torque", "phi_m_feedback"});
    SimulationScenario& sim = sc.simulation;
    core::InteractionOptions& o = sim.options;
    o.impedance = sc.impedance;
    o.human_amplitude.assign(static_cast<std::size_t>(s), 0.0);
    o.human_amplitude[0] = 2.0;
    if (n["controller"]) {
      const std::string c = ReadString(n["controller"], "simulation.controller");
      if (!core::FromString(c, &sim.controller))
        throw BadInput("simulation.controller: expected lqr or rr, got " + c);
    }
    if (n["K_v"]) o.impedance.K_v = ReadNonNegative(n["K_v"], "simulation.K_v");
    if (n["B_v"]) o.impedance.B_v = ReadNonNegative(n["B_v"], "simulation.B_v");
    if (n["duration"]) o.duration = ReadPositive(n["duration"], "simulation.duration");
    if (!std::isfinite(o.duration) || o.duration / sc.sample_time > 5e7)
      throw BadInput("simulation.duration: expected at most 5e7 samples");
    if (n["seed"]) o.seed = ReadSeed(n["seed"], "simulation.seed");
    if (n["initial_mode"]) {
      const int m = ReadInt(n["initial_mode"], "simulation.initial_mode");
      if (m < 1 || m > s)
        throw BadInput("simulation.initial_mode: expected a mode between 1 and " + std::to_string(s));
      o.initial_mode = m - 1;
    }
    if (n["mode_period"]) o.mode_period = ReadPositive(n["mode_period"], "simulation.mode_period");
    if (n["reference"]) {
      const YAML::Node r = n["reference"];
      RejectUnknownKeys(r, "simulation.reference", {"amplitude", "frequency"});
      if (r["amplitude"]) o.reference_amplitude = ReadFinite(r["amplitude"], "simulation.reference.amplitude");
      if (r["frequency"]) o.reference_frequency = ReadNonNegative(r["frequency"], "simulation.reference.frequency");
    }
    if (n["human_torque"]) {
      const YAML::Node h = n["human_torque"];
      RejectUnknownKeys(h, "simulation.human_torque", {"amplitude", "frequency"});
      if (h["amplitude"]) {
        const Eigen::VectorXd a = ReadVector(h["amplitude"], "simulation.human_torque.amplitude");
        if (a.size() != s)
          throw BadInput("simulation.human_torque.amplitude: expected " + std::to_string(s) + " numbers (one per mode)");
        for (int i = 0; i < s; ++i) {
          if (!std::isfinite(a(i))) throw BadInput("simulation.human_torque.amplitude: expected finite numbers");
          o.human_amplitude[i] = a(i);
        }
      }
      if (h["frequency"]) o.human_frequency = ReadNonNegative(h["frequency"], "simulation.human_torque.frequency");
    }
    if (n["phi_m_feedback"]) o.phi_m_feedback = ReadBool(n["phi_m_feedback"], "simulation.phi_m_feedback");
    std::string why;
    if (!o.IsValid(&why)) throw BadInput("simulation." + why);
  }
  return sc;
}

Scenario LoadScenario(const std::string& path) {
  const YAML::Node root = LoadRoot(path);
  return WithFile(path, [&] { return ParseScenario(root); });
}

namespace {

// The shortest decimal that reads back to the same double (e.g. 0.1, not
// 0.10000000000000001): full precision without the noise of %.17g.
std::string Shortest(double v) {
  char buffer[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

// Rewrites every floating-point literal of emitted YAML in its shortest exact form.
std::string ShortenNumbers(const std::string& text) {
  static const std::regex number(R"((^|[\s\[,{:])(-?[0-9]+\.[0-9]+(e[-+]?[0-9]+)?|-?[0-9]+e[-+]?[0-9]+)(?=$|[\s\],}]))");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), number);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::size_t start = static_cast<std::size_t>(m.position(2));
    out += text.substr(last, start - last);
    out += Shortest(std::strtod(m.str(2).c_str(), nullptr));
    last = start + m.length(2);
  }
  out += text.substr(last);
  return out;
}

}  // namespace

std::string EmitScenario(const Scenario& sc) {
  YAML::Emitter out;
  out << YAML::DoublePrecision(17);
  out << YAML::Comment("Effective scenario written by mjls (full precision); `mjls reproduce --scenario` reads it back.");
  out << YAML::BeginMap;
  out << YAML::Key << "sample_time" << YAML::Value << sc.sample_time;
  const core::RobotParameters& r = sc.robot;
  out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "K_s" << YAML::Value << r.K_s << YAML::Key << "jacobian" << YAML::Value << r.jacobian
      << YAML::Key << "J_plat" << YAML::Value << r.J_plat << YAML::Key << "C_plat" << YAML::Value << r.C_plat
      << YAML::Key << "J_m" << YAML::Value << r.J_m << YAML::Key << "C_m" << YAML::Value << r.C_m
      << YAML::Key << "J_p" << YAML::Value << r.J_p << YAML::Key << "C_p" << YAML::Value << r.C_p
      << YAML::Key << "N_p" << YAML::Value << r.N_p << YAML::Key << "rho" << YAML::Value << r.rho;
  out << YAML::EndMap;
  out << YAML::Key << "human_modes" << YAML::Value << YAML::BeginSeq;
  for (const auto& h : sc.human_modes)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "J_h" << YAML::Value << h.J_h << YAML::Key << "C_h"
        << YAML::Value << h.C_h << YAML::Key << "K_h" << YAML::Value << h.K_h << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "transition" << YAML::Value;
  EmitMatrix(out, sc.transition);
  out << YAML::Key << "lqr" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "Q_diag" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < sc.lqr.Q_diag.size(); ++k) out << sc.lqr.Q_diag(k);
  out << YAML::EndSeq;
  out << YAML::Key << "R" << YAML::Value << sc.lqr.R << YAML::Key << "terminal" << YAML::Value << sc.lqr.terminal
      << YAML::Key << "horizon" << YAML::Value << sc.lqr.horizon << YAML::EndMap;
  out << YAML::Key << "rr" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "mu" << YAML::Value;
  if (std::isinf(sc.rr.mu)) out << ".inf"; else out << sc.rr.mu;
  out << YAML::Key << "alpha" << YAML::Value << sc.rr.alpha;
  out << YAML::Key << "uncertainty" << YAML::Value;
  if (sc.rr.derived) {
    out << "derived";
    if (sc.rr.has_bound) {
      out << YAML::Key << "bound" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "samples"
          << YAML::Value << sc.rr.bound.samples << YAML::Key << "coverage" << YAML::Value << sc.rr.bound.coverage
          << YAML::Key << "inflation" << YAML::Value << sc.rr.bound.inflation << YAML::Key << "rank_H"
          << YAML::Value << sc.rr.bound.rank_H << YAML::Key << "rank_E" << YAML::Value << sc.rr.bound.rank_E
          << YAML::Key << "seed" << YAML::Value << std::to_string(sc.rr.bound.seed) << YAML::EndMap;
    }
  } else {
    out << YAML::BeginSeq;
    for (const auto& m : sc.rr.matrices) {
      out << YAML::BeginMap << YAML::Key << "H" << YAML::Value;
      EmitMatrix(out, m.H);
      out << YAML::Key << "E_F" << YAML::Value;
      EmitMatrix(out, m.E_F);
      out << YAML::Key << "E_B" << YAML::Value;
      EmitMatrix(out, m.E_B);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  out << YAML::Key << "impedance" << YAML::Value << YAML::BeginMap << YAML::Key << "K_v" << YAML::Value
      << sc.impedance.K_v << YAML::Key << "B_v" << YAML::Value << sc.impedance.B_v << YAML::Key << "epsilon"
      << YAML::Value << sc.impedance.epsilon << YAML::Key << "reference" << YAML::Value
      << core::ToString(sc.impedance.reference) << YAML::EndMap;
  const RobustnessScenario& rb = sc.robustness;
  out << YAML::Key << "robustness" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "plants_per_mode" << YAML::Value << rb.plants_per_mode;
  out << YAML::Key << "relative_std" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "J_h"
      << YAML::Value << rb.relative_std.J_h << YAML::Key << "C_h" << YAML::Value << rb.relative_std.C_h
      << YAML::Key << "K_h" << YAML::Value << rb.relative_std.K_h << YAML::EndMap;
  out << YAML::Key << "K_v" << YAML::Value << YAML::Flow << YAML::BeginSeq << rb.K_v[0] << rb.K_v[1] << YAML::EndSeq;
  out << YAML::Key << "B_v" << YAML::Value << YAML::Flow << YAML::BeginSeq << rb.B_v[0] << rb.B_v[1] << YAML::EndSeq;
  out << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginSeq << rb.grid[0] << rb.grid[1] << YAML::EndSeq;
  out << YAML::Key << "seed" << YAML::Value << std::to_string(rb.seed);
  out << YAML::Key << "tolerance" << YAML::Value << rb.tolerance;
  out << YAML::EndMap;
  const core::InteractionOptions& o = sc.simulation.options;
  out << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "controller" << YAML::Value << core::ToString(sc.simulation.controller);
  out << YAML::Key << "K_v" << YAML::Value << o.impedance.K_v << YAML::Key << "B_v" << YAML::Value << o.impedance.B_v;
  out << YAML::Key << "duration" << YAML::Value << o.duration;
  out << YAML::Key << "seed" << YAML::Value << std::to_string(o.seed);
  out << YAML::Key << "initial_mode" << YAML::Value << o.initial_mode + 1;
  out << YAML::Key << "mode_period" << YAML::Value << o.mode_period;
  out << YAML::Key << "reference" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "amplitude"
      << YAML::Value << o.reference_amplitude << YAML::Key << "frequency" << YAML::Value << o.reference_frequency
      << YAML::EndMap;
  out << YAML::Key << "human_torque" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "amplitude"
      << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double a : o.human_amplitude) out << a;
  out << YAML::EndSeq << YAML::Key << "frequency" << YAML::Value << o.human_frequency << YAML::EndMap;
  out << YAML::Key << "phi_m_feedback" << YAML::Value << (o.phi_m_feedback ? "true" : "false");
  out << YAML::EndMap;
  out << YAML::EndMap;
  return ShortenNumbers(std::string(out.c_str())) + "\n";
}

std::vector<core::ModeUncertainty> ResolveUncertainty(const Scenario& sc) {
  if (!sc.rr.derived) return sc.rr.matrices;
  // sc.rr.bound: the documented defaults unless `rr.bound:` overrides them.
  return core::DeriveSrparUncertainty(sc.robot, sc.human_modes, sc.robustness.relative_std, sc.sample_time,
                                      sc.rr.bound);
}

core::JumpLinearSystem NominalSystem(const Scenario& sc, bool with_uncertainty) {
  return core::BuildSrparJumpSystem(sc.robot, sc.human_modes, core::MarkovChain(sc.transition), sc.sample_time,
                                    with_uncertainty ? ResolveUncertainty(sc) : std::vector<core::ModeUncertainty>{});
}

core::QuadraticWeights Weights(const Scenario& sc) {
  const Eigen::MatrixXd Q = sc.lqr.Q_diag.asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, sc.lqr.R);
  const std::size_t s = sc.human_modes.size();
  return core::QuadraticWeights(std::vector<Eigen::MatrixXd>(s, Q), std::vector<Eigen::MatrixXd>(s, R));
}

ScenarioDesign DesignControllers(const Scenario& sc, bool with_rr) {
  ScenarioDesign d;
  const core::QuadraticWeights w = Weights(sc);
  core::RecursionOptions rec;
  rec.max_iterations = sc.lqr.horizon;
  rec.tolerance = 0.0;  // exactly N steps: a finite-horizon design, as the paper's P_i(N)
  {
    const core::JumpLinearSystem sys = NominalSystem(sc, false);
    d.lqr = core::SolveLqrRecursion(sys, w, core::ScaledIdentityTerminal(sys, sc.lqr.terminal), rec);
    if (d.lqr.termination == core::Termination::kDiverged)
      throw NumericalFailure("LQR-DMJLS recursion diverged: " + d.lqr.message);
  }
  if (with_rr) {
    d.uncertainty = ResolveUncertainty(sc);
    const core::JumpLinearSystem sys = core::BuildSrparJumpSystem(
        sc.robot, sc.human_modes, core::MarkovChain(sc.transition), sc.sample_time, d.uncertainty);
    core::RobustOptions ro;
    ro.mu = sc.rr.mu;
    ro.alpha = sc.rr.alpha;
    ro.recursion = rec;
    d.rr = core::SolveRobustRecursion(sys, w, core::ScaledIdentityTerminal(sys, sc.lqr.terminal), ro);
    if (d.rr.termination == core::Termination::kDiverged)
      throw NumericalFailure("RR-DMJLS recursion diverged: " + d.rr.message);
  }
  return d;
}

core::RobustnessOptions StudyOptions(const Scenario& sc, core::ReferenceConversion reference, int threads) {
  core::RobustnessOptions o;
  o.plants = sc.robustness.plants_per_mode;
  o.relative_std = sc.robustness.relative_std;
  o.K_v_min = sc.robustness.K_v[0];
  o.K_v_max = sc.robustness.K_v[1];
  o.B_v_min = sc.robustness.B_v[0];
  o.B_v_max = sc.robustness.B_v[1];
  o.grid_K = sc.robustness.grid[0];
  o.grid_B = sc.robustness.grid[1];
  o.epsilon = sc.impedance.epsilon;
  o.reference = reference;
  o.seed = sc.robustness.seed;
  o.tolerance = sc.robustness.tolerance;
  o.threads = threads;
  return o;
}

}  // namespace mjls::apps
