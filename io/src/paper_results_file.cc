#include "mjls/io/paper_results_file.h"

#include "mjls/io/yaml_fields.h"
#include "mjls/io/scenario_file.h"

namespace mjls::io {
namespace {

hri::PublishedNumber ReadPublished(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected a number");
  try {
    return hri::ParsePublishedNumber(node.Scalar());
  } catch (const std::invalid_argument&) {
    throw BadInput(where + ": expected a decimal number, got " + node.Scalar());
  }
}

std::vector<std::vector<hri::PublishedNumber>> ReadGains(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence()) throw BadInput(where + ": expected a list of per-mode gains");
  std::vector<std::vector<hri::PublishedNumber>> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string w = ItemKey(where, i);
    if (!node[i].IsSequence()) throw BadInput(w + ": expected [K1, K2, K3, K_int]");
    std::vector<hri::PublishedNumber> row;
    for (std::size_t c = 0; c < node[i].size(); ++c)
      row.push_back(ReadPublished(node[i][c], ItemKey(w, c)));
    out.push_back(row);
  }
  return out;
}

void ReadRobustness(const YAML::Node& n, hri::PublishedResults* p) {
  p->plants_per_mode = ReadInt(Require(n, "robustness", "plants_per_mode"), "robustness.plants_per_mode");
  const YAML::Node rs = Require(n, "robustness", "relative_std");
  p->relative_std.J_h = ReadDouble(Require(rs, "robustness.relative_std", "J_h"), "robustness.relative_std.J_h");
  p->relative_std.C_h = ReadDouble(Require(rs, "robustness.relative_std", "C_h"), "robustness.relative_std.C_h");
  p->relative_std.K_h = ReadDouble(Require(rs, "robustness.relative_std", "K_h"), "robustness.relative_std.K_h");
  const std::string vw = "robustness.variable_impedance";
  const YAML::Node v = Require(n, "robustness", "variable_impedance");
  for (int k = 0; k < 2; ++k) {
    p->K_v[k] = ReadDouble(Require(v, vw, "K_v")[k], vw + ".K_v[" + std::to_string(k) + "]");
    p->B_v[k] = ReadDouble(Require(v, vw, "B_v")[k], vw + ".B_v[" + std::to_string(k) + "]");
  }
  p->epsilon = ReadDouble(Require(v, vw, "epsilon"), vw + ".epsilon");
  const std::string fw = "robustness.stable_fraction";
  const YAML::Node f = Require(n, "robustness", "stable_fraction");
  p->lqr_minimal_fraction = ReadPublished(Require(f, fw, "lqr_minimal_impedance"), fw + ".lqr_minimal_impedance");
  p->lqr_variable_fraction = ReadPublished(Require(f, fw, "lqr_variable_impedance"), fw + ".lqr_variable_impedance");
  p->rr_minimal_fraction = ReadPublished(Require(f, fw, "rr_minimal_impedance"), fw + ".rr_minimal_impedance");
  p->rr_variable_fraction = ReadPublished(Require(f, fw, "rr_variable_impedance"), fw + ".rr_variable_impedance");
}

void ReadInteraction(const YAML::Node& n, hri::PublishedResults* p) {
  const std::string w = "interaction_test";
  const std::string controller = ReadString(Require(n, w, "controller"), w + ".controller");
  if (!core::FromString(controller, &p->interaction_controller))
    throw BadInput(w + ".controller: expected lqr or rr, got " + controller);
  p->interaction_K_v = ReadDouble(Require(n, w, "K_v"), w + ".K_v");
  p->interaction_B_v = ReadDouble(Require(n, w, "B_v"), w + ".B_v");
  p->K_r = ReadPublished(Require(n, w, "K_r"), w + ".K_r");
  p->B_r = ReadPublished(Require(n, w, "B_r"), w + ".B_r");
}

}  // namespace

hri::PublishedResults ParsePaperResults(const YAML::Node& root) {
  hri::PublishedResults p;
  p.sample_time = ReadDouble(Require(root, "", "sample_time_s"), "sample_time_s");
  const YAML::Node humans = Require(root, "", "human_modes");
  for (std::size_t i = 0; i < humans.size(); ++i) {
    const std::string w = ItemKey("human_modes", i);
    p.human_modes.push_back({ReadDouble(Require(humans[i], w, "J_h"), w + ".J_h"),
                             ReadDouble(Require(humans[i], w, "C_h"), w + ".C_h"),
                             ReadDouble(Require(humans[i], w, "K_h"), w + ".K_h")});
  }
  p.transition = ReadMatrix(Require(root, "", "transition"), "transition");
  const YAML::Node lqr = Require(root, "", "lqr_design");
  p.Q_diag = ReadVector(Require(lqr, "lqr_design", "Q_diag"), "lqr_design.Q_diag");
  p.R = ReadDouble(Require(lqr, "lqr_design", "R"), "lqr_design.R");
  p.terminal = ReadDouble(Require(lqr, "lqr_design", "terminal_P"), "lqr_design.terminal_P");
  p.lqr_gains = ReadGains(Require(root, "", "lqr_gains"), "lqr_gains");
  p.rr_gains = ReadGains(Require(root, "", "rr_gains"), "rr_gains");
  ReadRobustness(Require(root, "", "robustness"), &p);
  ReadInteraction(Require(root, "", "interaction_test"), &p);
  for (const auto& u : Require(root, "", "unknown_here")) p.unknown_here.push_back(u.as<std::string>());
  return p;
}

const hri::PublishedResults& PaperResults() {
  static const hri::PublishedResults results = [] {
    try {
      return ParsePaperResults(YAML::Load(PaperResultsText()));
    } catch (const std::exception& e) {
      // A broken embedded file is a build defect, not the user's input.
      throw std::logic_error(std::string("embedded reference/paper_results.yaml: ") + e.what());
    }
  }();
  return results;
}

}  // namespace mjls::io
