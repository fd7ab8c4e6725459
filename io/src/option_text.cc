#include "mjls/io/option_text.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "mjls/identification/session.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::io {
namespace {

std::invalid_argument Expected(const std::string& name, const std::string& what, const std::string& text) {
  return std::invalid_argument(name + ": expected " + what + ", got '" + EscapeControlCharacters(text) + "'");
}

}  // namespace

identification::RobustLoss ParseLoss(const std::string& text, const std::string& name) {
  identification::RobustLoss loss;
  if (!identification::FromString(text, &loss)) throw Expected(name, "huber, cauchy or none", text);
  return loss;
}

identification::CovarianceModel ParseCovariance(const std::string& text, const std::string& name) {
  identification::CovarianceModel model;
  if (!identification::FromString(text, &model)) throw Expected(name, "hac, filtered or white", text);
  return model;
}

identification::InputInterpolation ParseInterpolation(const std::string& text, const std::string& name) {
  identification::InputInterpolation interpolation;
  if (!identification::FromString(text, &interpolation)) throw Expected(name, "cubic or linear", text);
  return interpolation;
}

// The upper caps are checked by the options the count goes to (SessionOptions::IsValid).
int ParseModes(const std::string& text, const std::string& name) {
  if (text.empty()) return 0;
  if (text == "auto") return identification::kChooseModes;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v < 1 || v > std::numeric_limits<int>::max())
    throw Expected(name, "a positive number of modes or auto", text);
  return static_cast<int>(v);
}

tuning::Objective ParseObjective(const std::string& text, const std::string& name) {
  tuning::Objective objective;
  if (!tuning::FromString(text, &objective))
    throw Expected(name, "stable-fraction, worst-radius, robust-region or impedance-margin", text);
  return objective;
}

tuning::ParameterBound ParseParameterBound(const std::string& spec, const std::string& name) {
  const std::string where = name + " " + EscapeControlCharacters(spec);
  const auto eq = spec.find('='), colon = spec.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq)
    throw std::invalid_argument(where + ": expected NAME=LO:HI");
  tuning::ParameterBound b;
  const std::string parameter = spec.substr(0, eq);
  if (!tuning::FromString(parameter, &b.parameter))
    throw std::invalid_argument(where + ": unknown parameter '" + EscapeControlCharacters(parameter) + "'");
  b.lower = ParseNumber(spec.substr(eq + 1, colon - eq - 1), where + " (LO)");
  b.upper = ParseNumber(spec.substr(colon + 1), where + " (HI)");
  return b;
}

core::DesignMethod ParseDesignMethod(const std::string& text, const std::string& name) {
  core::DesignMethod method;
  if (!core::FromString(text, &method)) throw Expected(name, "lqr or rr", text);
  return method;
}

hri::ReferenceConversion ParseReference(const std::string& text, const std::string& name) {
  hri::ReferenceConversion reference;
  if (!hri::FromString(text, &reference)) throw Expected(name, "torque or force", text);
  return reference;
}

hri::StudyCase ParseStudyCase(const std::string& text, const std::string& name) {
  hri::StudyCase study_case;
  if (!hri::FromString(text, &study_case)) throw Expected(name, "variable or minimal", text);
  return study_case;
}

std::array<int, 2> ParseGrid(const std::string& text, const std::string& name) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw Expected(name, "two integers >= 1 as nK,nB", text);
  std::array<int, 2> grid{};
  for (int k = 0; k < 2; ++k) {
    const std::string part = k == 0 ? text.substr(0, comma) : text.substr(comma + 1);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 6)
      throw Expected(name, "two integers >= 1 as nK,nB", text);
    grid[k] = std::stoi(part);
    if (grid[k] < 1) throw Expected(name, "two integers >= 1 as nK,nB", text);
  }
  return grid;
}

std::array<double, 2> ParseRange(const std::string& text, const std::string& name) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw Expected(name, "lo:hi with 0 <= lo <= hi", text);
  std::array<double, 2> v{};
  try {
    v[0] = ParseNumber(text.substr(0, colon), name);
    v[1] = ParseNumber(text.substr(colon + 1), name);
  } catch (const std::invalid_argument&) {
    throw Expected(name, "lo:hi with 0 <= lo <= hi", text);
  }
  if (!(v[0] >= 0.0) || !(v[0] <= v[1]) || !std::isfinite(v[1])) throw Expected(name, "lo:hi with 0 <= lo <= hi", text);
  return v;
}

std::vector<hri::RobotParameter> ParseRobotParameters(const std::string& text, const std::string& name) {
  std::vector<hri::RobotParameter> out;
  for (const auto& item : SplitList(text)) {
    hri::RobotParameter p;
    if (!hri::FromString(item, &p))
      throw std::invalid_argument(name + ": unknown robot parameter '" + item +
                                  "' (expected K_s, jacobian, J_plat, C_plat, J_m, C_m, J_p, C_p, N_p, rho)");
    out.push_back(p);
  }
  return out;
}

}  // namespace mjls::io
