#include "mjls/hri/srpar.h"

#include <cmath>
#include <stdexcept>

#include "mjls/core/discretization.h"
#include "mjls/core/format.h"
#include "checks.h"

namespace mjls::hri {
using internal::RequireNonNegative;
using internal::RequirePositive;

namespace {

struct RobotField {
  RobotParameter id;
  const char* name;
  double RobotParameters::*member;
};
constexpr RobotField kRobotFields[] = {
    {RobotParameter::kK_s, "K_s", &RobotParameters::K_s},
    {RobotParameter::kJacobian, "jacobian", &RobotParameters::jacobian},
    {RobotParameter::kJ_plat, "J_plat", &RobotParameters::J_plat},
    {RobotParameter::kC_plat, "C_plat", &RobotParameters::C_plat},
    {RobotParameter::kJ_m, "J_m", &RobotParameters::J_m},
    {RobotParameter::kC_m, "C_m", &RobotParameters::C_m},
    {RobotParameter::kJ_p, "J_p", &RobotParameters::J_p},
    {RobotParameter::kC_p, "C_p", &RobotParameters::C_p},
    {RobotParameter::kN_p, "N_p", &RobotParameters::N_p},
    {RobotParameter::kRho, "rho", &RobotParameters::rho},
};
const RobotField& Field(RobotParameter p) { return kRobotFields[static_cast<int>(p)]; }

}  // namespace

const char* ToString(RobotParameter p) { return Field(p).name; }

bool FromString(const std::string& name, RobotParameter* parameter) {
  for (const RobotField& f : kRobotFields) {
    if (name == f.name) {
      *parameter = f.id;
      return true;
    }
  }
  return false;
}

std::vector<RobotParameter> AllRobotParameters() {
  std::vector<RobotParameter> out;
  for (const RobotField& f : kRobotFields) out.push_back(f.id);
  return out;
}

std::vector<std::string> RobotParameterNames() {
  std::vector<std::string> out;
  for (const RobotField& f : kRobotFields) out.push_back(f.name);
  return out;
}

double Get(const RobotParameters& r, RobotParameter p) { return r.*(Field(p).member); }
void Set(RobotParameter p, double v, RobotParameters* r) { r->*(Field(p).member) = v; }

void RobotParameters::Validate() const {
  RequirePositive(K_s, "robot.K_s");
  RequirePositive(jacobian, "robot.jacobian");
  RequirePositive(J_plat, "robot.J_plat");
  RequireNonNegative(C_plat, "robot.C_plat");
  RequireNonNegative(J_m, "robot.J_m");
  RequireNonNegative(C_m, "robot.C_m");
  RequireNonNegative(J_p, "robot.J_p");
  RequireNonNegative(C_p, "robot.C_p");
  RequirePositive(N_p, "robot.N_p");
  RequirePositive(rho, "robot.rho");
  if (!(J_m + J_p > 0.0))
    throw std::invalid_argument("robot.J_m: J_m + J_p must be positive (the motor side needs inertia)");
}

void HumanParameters::Validate(const std::string& where) const {
  RequirePositive(J_h, where + ".J_h");
  RequireNonNegative(C_h, where + ".C_h");
  RequireNonNegative(K_h, where + ".K_h");
}

bool HumanRelativeStd::IsValid(std::string* why) const {
  const double values[3] = {J_h, C_h, K_h};
  const char* names[3] = {"J_h", "C_h", "K_h"};
  for (int k = 0; k < 3; ++k) {
    if (!(values[k] >= 0.0) || !(values[k] <= 10.0)) {
      if (why != nullptr)
        *why = std::string(names[k]) + ": expected a relative standard deviation in [0, 10], got " +
               core::FormatNumber(values[k]);
      return false;
    }
  }
  return true;
}

SrparContinuous BuildSrparContinuous(const RobotParameters& r, const HumanParameters& h) {
  r.Validate();
  h.Validate("human");
  const double J_l = r.J_plat + h.J_h;
  const double C_l = r.C_plat + h.C_h;
  const double K_l = h.K_h;
  const double M = r.M_meq();
  const double Bm = r.B_meq();
  const double J = r.jacobian;
  const double rn = r.rho * r.N_p;
  SrparContinuous c;
  c.A = Eigen::MatrixXd::Zero(3, 3);
  c.A(0, 0) = -C_l / J_l;
  c.A(0, 1) = -r.K_s / M - (K_l + r.K_s * J * J) / J_l;
  c.A(1, 0) = 1.0;
  c.A(2, 0) = -1.0 / (r.K_s * J);
  c.B = Eigen::MatrixXd::Zero(3, 1);
  c.B(0, 0) = r.K_s / rn * (C_l / J_l - Bm / M) + rn * r.K_s * r.C_m / M;
  c.B(2, 0) = 1.0 / (rn * J);
  c.B_tau_h = Eigen::MatrixXd::Zero(3, 1);
  c.B_tau_h(0, 0) = r.K_s * J / J_l;
  c.C2 = Eigen::MatrixXd::Zero(2, 3);
  c.C2(0, 0) = -1.0 / (r.K_s * J);
  c.C2(1, 2) = 1.0;
  c.D2 = Eigen::MatrixXd::Zero(2, 1);
  c.D2(0, 0) = 1.0 / (rn * J);
  return c;
}

SrparDiscrete BuildSrparDiscrete(const RobotParameters& robot, const HumanParameters& human,
                                 double sample_time) {
  const SrparContinuous c = BuildSrparContinuous(robot, human);
  // One ZOH for both inputs (ω_m and τ_h): exp of the 5×5 augmented matrix.
  Eigen::MatrixXd inputs(3, 2);
  inputs << c.B, c.B_tau_h;
  const core::DiscretePair d = core::ZeroOrderHold(c.A, inputs, sample_time);
  SrparDiscrete p;
  p.F = Eigen::MatrixXd::Zero(4, 4);
  p.F.topLeftCorner(3, 3) = d.F;
  p.F(3, 1) = -sample_time;  // C_a T_s with C_a = [0 −1 0]
  p.F(3, 3) = 1.0;
  p.B = Eigen::MatrixXd::Zero(4, 1);
  p.B.topRows(3) = d.G.col(0);
  p.B_tau_h = Eigen::MatrixXd::Zero(4, 1);
  p.B_tau_h.topRows(3) = d.G.col(1);
  p.B_r = Eigen::MatrixXd::Zero(4, 1);
  p.B_r(3, 0) = sample_time;
  p.C2 = Eigen::MatrixXd::Zero(2, 4);
  p.C2.leftCols(3) = c.C2;
  p.D2 = c.D2;
  return p;
}

core::JumpLinearSystem BuildSrparJumpSystem(const RobotParameters& robot,
                                      const std::vector<HumanParameters>& humans,
                                      const core::MarkovChain& chain, double sample_time,
                                      std::vector<core::ModeUncertainty> uncertainty) {
  if (static_cast<int>(humans.size()) != chain.num_modes())
    throw std::invalid_argument("human_modes: expected one entry per mode of the transition matrix (" +
                                std::to_string(chain.num_modes()) + "), got " +
                                std::to_string(humans.size()));
  std::vector<Eigen::MatrixXd> F, B;
  for (std::size_t i = 0; i < humans.size(); ++i) {
    humans[i].Validate(internal::ItemKey("human_modes", static_cast<int>(i)));
    const SrparDiscrete p = BuildSrparDiscrete(robot, humans[i], sample_time);
    F.push_back(p.F);
    B.push_back(p.B);
  }
  return core::JumpLinearSystem(chain, std::move(F), std::move(B), std::move(uncertainty));
}

std::mt19937_64 PlantStream(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(sequence);
}

HumanParameters PerturbHuman(const HumanParameters& nominal, const HumanRelativeStd& relative_std,
                             std::mt19937_64& stream) {
  // A fresh distribution per parameter, so no cached normal carries over
  // from one plant's draws to the next.
  auto draw = [&stream](double mean, double rel, bool strictly_positive) {
    const double sigma = std::abs(rel * mean);
    if (!(sigma > 0.0)) return mean;  // no spread (std::normal_distribution needs σ > 0)
    std::normal_distribution<double> normal(mean, sigma);
    for (;;) {
      const double value = normal(stream);
      if (strictly_positive ? value > 0.0 : value >= 0.0) return value;
    }
  };
  HumanParameters h;
  h.J_h = draw(nominal.J_h, relative_std.J_h, true);
  h.C_h = draw(nominal.C_h, relative_std.C_h, false);
  h.K_h = draw(nominal.K_h, relative_std.K_h, false);
  return h;
}

const char* ToString(ReferenceConversion conversion) {
  return conversion == ReferenceConversion::kTorque ? "torque" : "force";
}

bool FromString(const std::string& name, ReferenceConversion* conversion) {
  if (name == "torque") {
    *conversion = ReferenceConversion::kTorque;
    return true;
  }
  if (name == "force") {
    *conversion = ReferenceConversion::kForce;
    return true;
  }
  return false;
}

Eigen::MatrixXd ImpedanceClosedLoop(const SrparDiscrete& plant, const Eigen::MatrixXd& K,
                                    const ImpedanceParameters& impedance, double jacobian) {
  // z = [ω_l; φ_l] = (C2 + D2 K) x; with zero references τ_d = −B_v ω_l − K_v φ_l
  // and r = c τ_d enters through B_r (eqs. 16–18).
  const double c = impedance.reference == ReferenceConversion::kTorque ? 1.0 : 1.0 / jacobian;
  Eigen::MatrixXd gains(1, 2);
  gains << -impedance.B_v, -impedance.K_v;
  return plant.F + plant.B * K + c * plant.B_r * gains * (plant.C2 + plant.D2 * K);
}

}  // namespace mjls::hri
