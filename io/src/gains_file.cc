#include "mjls/io/gains_file.h"

#include "mjls/io/yaml_fields.h"
#include "mjls/hri/published.h"
#include "mjls/io/paper_results_file.h"

namespace mjls::io {
namespace {

std::string Size(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

// The per-mode gain nodes of a file: "gains" (ours, and `analyze --json`), or
// "modes[i].K" (`design --json`).
std::vector<Eigen::MatrixXd> ReadGainNodes(const YAML::Node& root) {
  if (!root.IsMap()) throw BadInput("file: expected a mapping with gains: [[K1, K2, K3, K_int], ...]");
  std::vector<Eigen::MatrixXd> K;
  if (const YAML::Node gains = root["gains"]) {
    if (!gains.IsSequence() || gains.size() == 0)
      throw BadInput("gains: expected a list with one gain per mode, [[K1, K2, K3, K_int], ...]");
    for (std::size_t i = 0; i < gains.size(); ++i)
      K.push_back(ReadMatrix(gains[i], ItemKey("gains", i)));
    return K;
  }
  const YAML::Node modes = root["modes"];
  if (!modes)
    throw BadInput("gains: missing required key (expected gains: [[K1, K2, K3, K_int], ...] or the JSON of "
                   "mjls design)");
  if (!modes.IsSequence() || modes.size() == 0) throw BadInput("modes: expected a list of modes with K");
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string where = ItemKey("modes", i);
    K.push_back(ReadMatrix(Require(modes[i], where, "K"), where + ".K"));
  }
  return K;
}

void CheckSizes(const std::vector<Eigen::MatrixXd>& K, const std::string& field, int modes, int inputs, int states) {
  if (static_cast<int>(K.size()) != modes)
    throw BadInput(field + ": expected " + std::to_string(modes) + " gains (one per mode), got " +
                   std::to_string(K.size()));
  for (std::size_t i = 0; i < K.size(); ++i) {
    const std::string where = ItemKey(field, i) + (field == "modes" ? ".K" : "");
    if (K[i].rows() != inputs || K[i].cols() != states)
      throw BadInput(where + ": expected " + Size(inputs, states) + " (inputs x states), got " +
                     Size(K[i].rows(), K[i].cols()));
    if (!K[i].allFinite()) throw BadInput(where + ": expected finite numbers");
  }
}

const char* Describe(GainConvention c) { return c == GainConvention::kNegated ? "u = -K x" : "u = K x"; }

// The convention that holds: the file's and the flag's must agree when both are given.
GainConvention Resolve(GainConvention file, GainConvention declared, const std::string& name) {
  if (file != GainConvention::kUnspecified && declared != GainConvention::kUnspecified && file != declared)
    throw BadInput("gain_convention: " + std::string(Describe(declared)) + " contradicts " + name +
                   ", whose gains are " + Describe(file));
  return file != GainConvention::kUnspecified ? file : declared;
}

}  // namespace

GainConvention ParseGainConvention(const std::string& text, const std::string& where) {
  std::string compact;
  for (char c : text)
    if (c != ' ' && c != '*' && c != '\t') compact += c;
  if (compact == "u=Kx") return GainConvention::kPaper;
  if (compact == "u=-Kx") return GainConvention::kNegated;
  throw BadInput(where + ": expected u = K x (the paper's) or u = -K x (MATLAB's dlqr, python-control), got '" + text +
                 "'");
}

GainConvention GainConventionOption(const std::string& text, const std::string& name) {
  return text.empty() ? GainConvention::kUnspecified : ParseGainConvention(text, name);
}

std::vector<Eigen::MatrixXd> PublishedGains(core::DesignMethod table) {
  const hri::PublishedResults& paper = PaperResults();
  return hri::PublishedResults::Values(table == core::DesignMethod::kLqr ? paper.lqr_gains : paper.rr_gains);
}

std::vector<Eigen::MatrixXd> LoadGains(const std::string& source, int modes, int inputs, int states,
                                       GainConvention declared) {
  if (source == "paper-lqr" || source == "paper-rr") {
    Resolve(GainConvention::kPaper, declared, "the published table " + source);
    const std::vector<Eigen::MatrixXd> K =
        PublishedGains(source == "paper-lqr" ? core::DesignMethod::kLqr : core::DesignMethod::kRobust);
    try {
      CheckSizes(K, "gains", modes, inputs, states);
    } catch (const std::invalid_argument& e) {
      throw BadInput("gains " + source + ": the published table does not fit this system: " + e.what());
    }
    return K;
  }
  return ParseGains(LoadYamlFile(source), source, modes, inputs, states, declared);
}

std::vector<Eigen::MatrixXd> ParseGains(const YAML::Node& root, const std::string& name, int modes, int inputs,
                                        int states, GainConvention declared) {
  std::vector<Eigen::MatrixXd> K;
  GainConvention file = GainConvention::kUnspecified;
  try {
    K = ReadGainNodes(root);
    CheckSizes(K, root["gains"] ? "gains" : "modes", modes, inputs, states);
    for (const char* key : {"convention", "gain_convention"})
      if (const YAML::Node c = root[key]) {
        if (!c.IsScalar()) throw BadInput(std::string(key) + ": expected u = K x or u = -K x");
        const GainConvention here = ParseGainConvention(c.Scalar(), key);
        if (file != GainConvention::kUnspecified && here != file)
          throw BadInput("convention and gain_convention: the file declares both signs");
        file = here;
      }
  } catch (const std::invalid_argument& e) {
    throw BadInput(name + ": " + e.what());
  }
  if (Resolve(file, declared, name) == GainConvention::kNegated)
    for (Eigen::MatrixXd& k : K) k = -k;
  return K;
}

std::string DescribeGains(const std::string& source) {
  if (source == "paper-lqr") return "Table 3 (paper-lqr)";
  if (source == "paper-rr") return "Table 5 (paper-rr)";
  return source;
}

}  // namespace mjls::io
