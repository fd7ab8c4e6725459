#include "mjls/hri/published.h"

#include <cmath>
#include <stdexcept>

namespace mjls::hri {

bool PublishedNumber::WithinRounding(double ours) const {
  return std::abs(ours - value) <= half_unit * (1.0 + 1e-12);
}

double HalfUnitOfLastDigit(const std::string& text) {
  std::size_t used = 0;
  try {
    (void)std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument("published number: expected a decimal number, got '" + text + "'");
  const std::size_t exponent = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, exponent);
  const int power = exponent == std::string::npos ? 0 : std::stoi(text.substr(exponent + 1));
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, power - decimals);
}

PublishedNumber ParsePublishedNumber(const std::string& text) {
  const double half_unit = HalfUnitOfLastDigit(text);  // validates
  return {std::stod(text), half_unit};
}

std::vector<Eigen::MatrixXd> PublishedResults::Values(const std::vector<std::vector<PublishedNumber>>& gains) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& row : gains) {
    Eigen::MatrixXd K(1, static_cast<Eigen::Index>(row.size()));
    for (std::size_t c = 0; c < row.size(); ++c) K(0, static_cast<Eigen::Index>(c)) = row[c].value;
    out.push_back(K);
  }
  return out;
}

}  // namespace mjls::hri
