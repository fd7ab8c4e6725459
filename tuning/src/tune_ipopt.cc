// The Ipopt driver: a smooth formulation on the unit box. Objective: the smooth
// max of the radii (worst-radius) or −margin (impedance-margin); constraints:
// the performance floor (ratio − floor ≥ 0, dc_tolerance − |dc − 1| ≥ 0 per
// mode). Gradients and the constraint Jacobian by central differences (one-sided
// at the bounds) from the same 2d evaluations; a limited-memory Hessian.

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "run.h"

namespace mjls::tuning::internal {
namespace {

constexpr double kStep = 1e-3;  // central-difference step on the unit box

class SmoothProblem : public Ipopt::TNLP {
 public:
  SmoothProblem(Run* run, std::vector<double> start) : run_(run), start_(std::move(start)) {}

  struct StopRequested {};  // a budget ran out inside a finite difference
  std::exception_ptr error;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(start_.size());
    m = static_cast<Ipopt::Index>(run_->problem().num_constraints());
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::fill(x_l, x_l + n, 0.0);
    std::fill(x_u, x_u + n, 1.0);
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 2e19);  // Ipopt's +∞
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    if (init_x) std::copy(start_.begin(), start_.begin() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return Guard([&] { f = run_->Score(At(x, n), false, true); });
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return Guard([&] {
      Differences(x, n);
      std::copy(grad_.begin(), grad_.end(), g);
    });
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    return Guard([&] {
      const Evaluation& e = At(x, n);
      std::copy(e.constraints.begin(), e.constraints.begin() + m, g);
    });
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {  // dense structure, row-major
      for (Ipopt::Index i = 0, k = 0; i < m; ++i)
        for (Ipopt::Index j = 0; j < n; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      return true;
    }
    return Guard([&] {
      Differences(x, n);
      std::copy(jac_.begin(), jac_.end(), values);
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !error && !run_->ShouldStop();
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

 private:
  template <typename F>
  bool Guard(F f) {
    if (error) return false;
    try {
      if (run_->ShouldStop()) return false;
      f();
      return true;
    } catch (...) {
      error = std::current_exception();  // never across Ipopt
      return false;
    }
  }

  const Evaluation& At(const Ipopt::Number* x, Ipopt::Index n) {
    return run_->At(std::vector<double>(x, x + n));
  }

  // Central differences of the smooth score and of the constraints at x
  // (cached for the last x: eval_grad_f and eval_jac_g ask at the same point).
  void Differences(const Ipopt::Number* x, Ipopt::Index n) {
    const std::vector<double> u(x, x + n);
    if (u == diff_at_) return;
    const int m = run_->problem().num_constraints();
    grad_.assign(n, 0.0);
    jac_.assign(static_cast<std::size_t>(m) * n, 0.0);
    for (Ipopt::Index j = 0; j < n; ++j) {
      std::vector<double> up = u, down = u;
      up[j] = std::min(1.0, u[j] + kStep);
      down[j] = std::max(0.0, u[j] - kStep);
      const double h = up[j] - down[j];
      const Evaluation ep = run_->At(up);  // copies: the memo may grow
      if (run_->ShouldStop()) throw StopRequested();
      const Evaluation em = run_->At(down);
      grad_[j] = (run_->Score(ep, false, true) - run_->Score(em, false, true)) / h;
      for (int i = 0; i < m; ++i) jac_[static_cast<std::size_t>(i) * n + j] = (ep.constraints[i] - em.constraints[i]) / h;
    }
    diff_at_ = u;
  }

  Run* run_;
  std::vector<double> start_;
  std::vector<double> diff_at_, grad_, jac_;
};

}  // namespace

std::string RunIpopt(const std::vector<double>& start_unit, Run* run) {
  Ipopt::SmartPtr<SmoothProblem> problem = new SmoothProblem(run, start_unit);
  // Scale the objective so that its gradient at the start has norm 0.1: the
  // first quasi-Newton step (identity Hessian) then moves a tenth of the unit
  // box, not into a far region where the radii explode.
  const int n = static_cast<int>(start_unit.size());
  std::vector<double> g(n);
  // A stored error is rethrown; a stop inside a finite difference is "interrupted"
  // (run->stop_reason() says which budget).
  auto stopped = [&problem]() -> std::string {
    if (problem->error) {
      try {
        std::rethrow_exception(problem->error);
      } catch (const SmoothProblem::StopRequested&) {
      }
    }
    return "interrupted";
  };
  if (!problem->eval_grad_f(n, start_unit.data(), true, g.data())) return stopped();
  double norm = 0.0;
  for (double v : g) norm += v * v;
  norm = std::sqrt(norm);
  const double scaling = norm > 1e-12 ? 0.1 / norm : 1.0;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("max_iter", 100000);  // the evaluation budget stops it
  app->Options()->SetNumericValue("tol", 1e-6);
  app->Options()->SetNumericValue("acceptable_tol", 1e-4);
  app->Options()->SetNumericValue("obj_scaling_factor", scaling);
  app->Options()->SetStringValue("nlp_scaling_method", "none");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return "failure: Ipopt did not initialize";
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(problem);
  if (problem->error) return stopped();
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return "converged";
    case Ipopt::User_Requested_Stop: return "interrupted";
    case Ipopt::Maximum_Iterations_Exceeded: return "max_evals";
    case Ipopt::Infeasible_Problem_Detected: return "failure: Ipopt found the floor locally infeasible";
    default: return "failure: Ipopt status " + std::to_string(static_cast<int>(status));
  }
}

}  // namespace mjls::tuning::internal
