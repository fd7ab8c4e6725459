// The functions of the Python module that stand on the libraries alone (mjls::core and
// mjls::io, no apps): dlqr, dare, design, mode_radii, mss_radius, mss_stable, stability.

#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "argument_checks.h"
#include "bindings.h"
#include "convert.h"
#include "mjls/core/design.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/mode_detection.h"
#include "mjls/core/riccati.h"
#include "mjls/core/stability.h"
#include "mjls/io/json.h"
#include "mjls/io/problem_file.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {
namespace {

using BadInput = std::invalid_argument;

// A matrix as a 2-D float64 array (a copy, row-major).
py::array_t<double> MatrixArray(const Eigen::MatrixXd& M) {
  py::array_t<double> out({M.rows(), M.cols()});
  auto a = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) a(i, j) = M(i, j);
  return out;
}

// The steady-state LQR of one system by the library's solver (SolveCoupledRiccati on one mode),
// in MATLAB's and python-control's terms: u = −G x, G = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ) = −K of mjls.
struct DareSolution {
  Eigen::MatrixXd X, G;
  Eigen::VectorXcd L;  ///< eigenvalues of A − B G
};

DareSolution SolveDare(const py::object& A, const py::object& B, const py::object& Q, const py::object& R,
                       const py::object& N) {
  const Eigen::MatrixXd a = ToMatrix(A, "A"), b = ToMatrix(B, "B"), q = ToMatrix(Q, "Q"), r = ToMatrix(R, "R");
  const Eigen::Index n = a.rows();
  const auto size = [](const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); };
  if (a.cols() != n) throw BadInput("A: expected a square matrix, got " + size(a));
  if (b.rows() != n) throw BadInput("B: expected " + std::to_string(n) + " rows (as A), got " + size(b));
  std::vector<Eigen::MatrixXd> S;
  if (!N.is_none()) S.push_back(ToMatrix(N, "N"));
  const core::JumpLinearSystem system(core::MarkovChain(Eigen::MatrixXd::Ones(1, 1)), {a}, {b});
  const core::QuadraticWeights weights = io::WithContext("weights", [&] {
    return core::QuadraticWeights::General({q}, {r}, S);
  });
  core::CoupledRiccatiResult result;  // SolveCoupledRiccati checks that the weights fit the system
  {
    py::gil_scoped_release release;
    result = core::SolveCoupledRiccati(system, weights);
  }
  if (!result.converged() || !result.stabilizing)
    RaiseNumericalError("no stabilizing solution of the DARE: " + result.message,
                        {{"termination", core::ToString(result.termination)},
                         {"message", result.message},
                         {"relative_residual", result.relative_residual}});
  DareSolution d{result.P[0], -result.K[0], {}};
  d.L = Eigen::EigenSolver<Eigen::MatrixXd>(a - b * d.G, false).eigenvalues();
  return d;
}

py::array_t<std::complex<double>> ComplexArray(const Eigen::VectorXcd& v) {
  py::array_t<std::complex<double>> out(v.size());
  auto a = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) a(i) = v(i);
  return out;
}

// core::Design on the problem, encoded by io::ToJson: the bytes of `mjls design --json`.
py::dict Design(const py::object& problem, const std::string& method, bool steady_state, double tolerance) {
  core::DesignOptions options;
  if (!core::FromString(method, &options.method))
    throw BadInput("method: expected lqr or rr, got '" + io::EscapeControlCharacters(method) + "'");
  options.steady_state = steady_state;
  options.stability_tolerance = tolerance;
  std::string why;
  if (!options.IsValid(&why)) throw BadInput(why);
  // YAML text (a str with a line break, as mjls.export returns it), a path, or a dict.
  const bool is_text = py::isinstance<py::str>(problem) && problem.cast<std::string>().find('\n') != std::string::npos;
  std::string path;
  const bool from_file = !is_text && AsPath(problem, &path);
  if (!from_file && !is_text && !py::isinstance<py::dict>(problem))
    throw BadInput("problem: expected a path, a dict in the problem-file schema, or its YAML text");
  const YAML::Node node = from_file ? YAML::Node()
                          : is_text ? io::LoadYamlText(problem.cast<std::string>(), "problem (YAML text)")
                                    : ToYaml(problem, "problem");
  core::DesignResult result;
  {
    py::gil_scoped_release release;
    const std::string source = from_file ? path : "problem";
    const core::DesignProblem p = from_file ? io::LoadDesignProblem(path)
                                            : io::WithContext(source, [&] { return io::ParseDesignProblem(node); });
    result = io::WithContext(source, [&] { return core::Design(p, options); });
  }
  const nlohmann::json json = io::ToJson(result);
  if (!result.succeeded()) RaiseNumericalError(result.outcome.message, json);
  return FromJson(json);
}

// A, and the chain P checked against it (argument_checks.h).
core::MarkovChain Chain(const std::vector<Eigen::MatrixXd>& A, const py::object& P) {
  return ChainOfTransition(A.size(), ToMatrix(P, "P"));
}

std::vector<Eigen::MatrixXd> SquareMatrices(const py::object& A) {
  const std::vector<Eigen::MatrixXd> out = ToMatrices(A, "A");
  CheckSquareMatrices(out, "A");
  return out;
}

// The matrices of a second-moment question (mss_radius, mss_stable, stability): square, finite and
// within the CLI's bound on s·n² (core::CheckSecondMomentSize, the message of `mjls stability`).
std::vector<Eigen::MatrixXd> SecondMomentMatrices(const py::object& A) {
  const std::vector<Eigen::MatrixXd> out = ToMatrices(A, "A");
  CheckSecondMomentMatrices(out, "A");
  return out;
}

double MssRadius(const py::object& A, const py::object& P) {
  const std::vector<Eigen::MatrixXd> matrices = SecondMomentMatrices(A);
  const core::MarkovChain chain = Chain(matrices, P);
  py::gil_scoped_release release;
  return core::MeanSquareRadius(chain, matrices);
}

bool MssStable(const py::object& A, const py::object& P, double tol) {
  if (!(tol >= 0.0 && tol < 1.0)) throw BadInput("tol: expected a number in [0, 1)");
  const std::vector<Eigen::MatrixXd> matrices = SecondMomentMatrices(A);
  const core::MarkovChain chain = Chain(matrices, P);
  py::gil_scoped_release release;
  return core::Assess(chain, matrices, core::StabilityCriterion::kMeanSquare, tol).stable;
}

// With detector=: A is s lists of s matrices, A[i][l] = F_i + B_i K_l (true mode i, the gain of
// detected mode l), flattened in core::CrossClosedLoop's order; the plain loop is A[i][i].
std::vector<Eigen::MatrixXd> CrossMatrices(const py::object& A) {
  std::vector<std::vector<Eigen::MatrixXd>> rows;  // none: CheckCrossMatrices's message
  if (py::isinstance<py::list>(A) || py::isinstance<py::tuple>(A))
    for (std::size_t i = 0; i < py::len(A); ++i) rows.push_back(ToMatrices(A[py::int_(i)], io::ItemKey("A", i)));
  return CheckCrossMatrices(rows, "A");
}

// Both criteria's three-valued verdicts of x_{k+1} = A_theta x_k (no structural knowledge: no B);
// with a detector, also core::AssessDetector encoded by io::ToJson: the CLI's "detector" block.
py::object Stability(const py::object& A, const py::object& P, double tol, const py::object& detector) {
  if (!(tol >= 0.0 && tol < 1.0)) throw BadInput("tol: expected a number in [0, 1)");
  const bool with_detector = !detector.is_none();
  const std::vector<Eigen::MatrixXd> cross = with_detector ? CrossMatrices(A) : std::vector<Eigen::MatrixXd>();
  std::vector<Eigen::MatrixXd> matrices;
  if (with_detector) {
    const std::size_t s = static_cast<std::size_t>(py::len(A));
    for (std::size_t i = 0; i < s; ++i) matrices.push_back(cross[i * s + i]);
  } else {
    matrices = SecondMomentMatrices(A);
  }
  const core::MarkovChain chain = Chain(matrices, P);
  const Eigen::MatrixXd Psi = with_detector ? ToMatrix(detector, "detector") : Eigen::MatrixXd();
  if (with_detector) (void)core::CheckDetector(Psi, chain.num_modes());  // its message names "detector"
  nlohmann::json out;
  {
    py::gil_scoped_release release;
    if (with_detector) {
      core::DetectionToleranceOptions options;
      options.stability_tolerance = tol;
      out["detector"] = io::ToJson(core::AssessDetector(chain, cross, Psi, options));
    }
    nlohmann::json modes = nlohmann::json::array();
    std::vector<core::StabilityVerdict> verdicts;
    for (const auto& Ai : matrices) {
      verdicts.push_back(core::AssessMatrix(Ai, core::StabilityCriterion::kPerMode, tol));
      modes.push_back(io::VerdictJson(verdicts.back(), io::kPerModeRule));
    }
    out["tolerance"] = tol;
    out["modes"] = modes;
    out["per_mode"] = io::VerdictJson(core::CombinePerMode(verdicts, tol), io::kPerModeRule);
    out["mean_square"] = io::VerdictJson(core::AssessMeanSquare(chain, matrices, tol), io::kMeanSquareRule);
  }
  return FromJson(out);
}

}  // namespace

void DefineCoreFunctions(py::module_& m) {
  using py::arg;
  m.def(
      "dlqr",
      [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R, const py::object& N) {
        const DareSolution d = SolveDare(A, B, Q, R, N);
        return py::make_tuple(MatrixArray(d.G), MatrixArray(d.X), ComplexArray(d.L));
      },
      arg("A"), arg("B"), arg("Q"), arg("R"), arg("N") = py::none(),
      "K, S, E = dlqr(A, B, Q, R, N=None): MATLAB's and python-control's dlqr, u = -K x (mjls's own gains\n"
      "are u = K x: this K is -K of mjls.design). S solves the DARE, E = eig(A - B K); cost sum x'Qx + u'Ru + 2x'Nu.\n"
      "Solved by Newton-Kleinman (core::SolveCoupledRiccati on one mode). Raises mjls.NumericalError without a\n"
      "stabilizing solution.");
  m.def(
      "dare",
      [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R, const py::object& S) {
        const DareSolution d = SolveDare(A, B, Q, R, S);
        return py::make_tuple(MatrixArray(d.X), ComplexArray(d.L), MatrixArray(d.G));
      },
      arg("A"), arg("B"), arg("Q"), arg("R"), arg("S") = py::none(),
      "X, L, G = dare(A, B, Q, R, S=None): python-control's dare. X = A'XA - (A'XB + S)(B'XB + R)^-1(B'XA + S') + Q\n"
      "(scipy.linalg.solve_discrete_are's X), G = (B'XB + R)^-1(B'XA + S'), L = eig(A - B G); u = -G x.");
  m.def("design", &Design, arg("problem"), py::kw_only(), arg("method") = "lqr", arg("steady_state") = false,
        arg("stability_tolerance") = core::kStabilityTolerance,
        "LQR-DMJLS (method='lqr') or RR-DMJLS ('rr') gains of a problem (a path, or a dict in the problem-file\n"
        "schema); the dict of `mjls design --json` (modes[i]['K'], ['P'] as arrays, u = K x).");
  m.def("mode_radii", [](const py::object& A) { return ToArray(core::ModeSpectralRadii(SquareMatrices(A))); },
        arg("A"), "The spectral radius r(A_i) of each square matrix of the list A, as an array.");
  m.def("mss_radius", &MssRadius, arg("A"), arg("P"),
        "r(T) of x_{k+1} = A_theta x_k, theta a Markov chain with transition matrix P: mean-square stable iff < 1.");
  m.def("mss_stable", &MssStable, arg("A"), arg("P"), py::kw_only(), arg("tol") = core::kStabilityTolerance,
        "True iff mss_radius(A, P) is decided stable: below 1 - (tol + its error bound).");
  m.def("stability", &Stability, arg("A"), arg("P"), py::kw_only(), arg("tol") = core::kStabilityTolerance,
        arg("detector") = py::none(),
        "Three-valued verdicts of x_{k+1} = A_theta x_k: {'modes': [...], 'per_mode': {...}, 'mean_square': {...}},\n"
        "each {'radius', 'radius_bound', 'verdict': 'stable'|'unstable'|'undecided', 'stable', 'marginal_structural',\n"
        "'jordan_block_at_one', 'rule'}; undecided when the radius is within tol + radius_bound of 1. r(T) is on the\n"
        "|lambda|^2 scale. detector=Psi (s x s, Psi[j][l] = P(mode l detected | mode j)): A is then s lists of s\n"
        "matrices, A[i][l] = F_i + B_i K_l (the gain of the detected mode l), the plain loop A[i][i], and the result\n"
        "has 'detector': the pair-chain verdict and the detection tolerance, as `mjls stability --detector` writes.");
}

}  // namespace mjls::python
