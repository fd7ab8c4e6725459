// The NLopt drivers: derivative-free local algorithms (BOBYQA, COBYLA,
// Nelder–Mead, Sbplx) with multistart, and global ones (DIRECT-L, CRS2, ISRES,
// MLSL around BOBYQA), all on the unit box of the parameters. COBYLA and ISRES
// take the performance floor as inequality constraints; the other local ones
// run inside NLopt's augmented Lagrangian; the global ones see an exact penalty
// (Run::Score).

#include <nlopt.h>

#include <exception>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "run.h"

namespace mjls::tuning::internal {
namespace {

constexpr double kInitialStep = 0.1;  // of the unit box: ~1/10 of each range
constexpr double kLocalXtol = 1e-5;   // unit-box step that counts as converged
constexpr int kSubproblemEvals = 6;   // × (d + 1): one augmented-Lagrangian subproblem

struct Algorithm {
  const char* name;
  nlopt_algorithm id;
  bool global;
  bool constraints;  // takes inequality constraints
};
constexpr Algorithm kAlgorithms[] = {
    {"LN_BOBYQA", NLOPT_LN_BOBYQA, false, false},  {"LN_COBYLA", NLOPT_LN_COBYLA, false, true},
    {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false, false}, {"LN_SBPLX", NLOPT_LN_SBPLX, false, false},
    {"GN_DIRECT_L", NLOPT_GN_DIRECT_L, true, false}, {"GN_CRS2_LM", NLOPT_GN_CRS2_LM, true, false},
    {"GN_ISRES", NLOPT_GN_ISRES, true, true},      {"GN_MLSL_LDS", NLOPT_G_MLSL_LDS, true, false},
};

struct Context {
  Run* run = nullptr;
  nlopt_opt opt = nullptr;
  bool penalized = true;
  bool feasibility = false;  // phase 1: minimize the violation until a feasible point appears
  int limit = 0;  // this optimizer run stops when the run has made this many evaluations
  std::exception_ptr error;  // callbacks never throw into NLopt
};

bool Halt(Context* c) {
  if (c->error || c->run->ShouldStop() || c->run->evaluations() >= c->limit ||
      (c->feasibility && c->run->best() != nullptr)) {
    nlopt_force_stop(c->opt);
    return true;
  }
  return false;
}

double Objective(unsigned n, const double* u, double* /*grad: derivative-free*/, void* data) {
  auto* c = static_cast<Context*>(data);
  if (Halt(c)) return kStoppedScore;
  try {
    const Evaluation& e = c->run->At(std::vector<double>(u, u + n));
    return c->feasibility ? e.violation : c->run->Score(e, c->penalized);
  } catch (...) {
    c->error = std::current_exception();
    nlopt_force_stop(c->opt);
    return kStoppedScore;
  }
}

// NLopt wants fc(x) ≤ 0; our constraints are feasible when ≥ 0.
void Constraints(unsigned m, double* result, unsigned n, const double* u, double* /*grad*/, void* data) {
  auto* c = static_cast<Context*>(data);
  if (Halt(c)) {
    for (unsigned i = 0; i < m; ++i) result[i] = 0.0;
    return;
  }
  try {
    const Evaluation& e = c->run->At(std::vector<double>(u, u + n));
    for (unsigned i = 0; i < m; ++i) result[i] = -e.constraints[i];
  } catch (...) {
    c->error = std::current_exception();
    nlopt_force_stop(c->opt);
  }
}

using Handle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)>;

Handle Make(nlopt_algorithm id, unsigned n) { return Handle(nlopt_create(id, n), &nlopt_destroy); }

std::string Describe(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED: return "converged";
    case NLOPT_MAXEVAL_REACHED: return "max_evals";
    case NLOPT_MAXTIME_REACHED: return "max_seconds";
    case NLOPT_FORCED_STOP: return "interrupted";
    case NLOPT_ROUNDOFF_LIMITED: return "failure: NLopt stopped on round-off";
    case NLOPT_OUT_OF_MEMORY: return "failure: NLopt ran out of memory";
    case NLOPT_INVALID_ARGS: return "failure: NLopt rejected its arguments";
    default: return "failure: NLopt failed";
  }
}

// One optimizer run from u0 with at most `budget` evaluations. Local
// algorithms without constraints run inside NLopt's augmented Lagrangian
// (AUGLAG): a smooth treatment of the floor that keeps BOBYQA's quadratic
// models valid near it. The global ones see the exact penalty of Run::Score.
std::string RunOnce(const Algorithm& a, std::vector<double> u0, int budget, Run* run, int num_constraints,
                    bool feasibility = false) {
  const unsigned n = static_cast<unsigned>(u0.size());
  const bool auglag = !feasibility && !a.global && !a.constraints && num_constraints > 0;
  Handle opt = Make(auglag ? NLOPT_AUGLAG : a.id, n);
  Handle local = Make(a.id == NLOPT_G_MLSL_LDS ? NLOPT_LN_BOBYQA : a.id, n);
  Context c;
  c.run = run;
  c.opt = opt.get();
  c.penalized = !a.constraints && !auglag;
  c.feasibility = feasibility;
  c.limit = run->evaluations() + budget;
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  nlopt_set_min_objective(opt.get(), Objective, &c);
  if (!feasibility && (a.constraints || auglag)) {
    const std::vector<double> tol(static_cast<std::size_t>(num_constraints), 0.0);
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(num_constraints), Constraints, &c, tol.data());
  }
  // No NLopt maxeval: it would count memo hits; Context::limit counts evaluations.
  nlopt_set_initial_step1(opt.get(), kInitialStep);
  if (auglag || a.id == NLOPT_G_MLSL_LDS) {
    nlopt_set_xtol_abs1(local.get(), kLocalXtol);
    // Short subproblems, so that the augmented Lagrangian updates its
    // multipliers and penalty within a budget of a few hundred evaluations.
    if (auglag) nlopt_set_maxeval(local.get(), kSubproblemEvals * static_cast<int>(n + 1));
    nlopt_set_initial_step1(local.get(), kInitialStep);
    nlopt_set_local_optimizer(opt.get(), local.get());
  }
  if (!a.global) nlopt_set_xtol_abs1(opt.get(), kLocalXtol);
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), u0.data(), &f);
  if (c.error) std::rethrow_exception(c.error);
  if (r == NLOPT_FORCED_STOP && feasibility && run->best() != nullptr) return "feasible";
  if (r == NLOPT_FORCED_STOP && !run->ShouldStop()) return "max_evals";  // this start's share
  return Describe(r);
}

}  // namespace

std::string RunNlopt(const std::string& name, const std::vector<double>& start_unit, Run* run,
                     const TuneOptions& options) {
  const Algorithm* a = nullptr;
  for (const Algorithm& k : kAlgorithms)
    if (name == k.name) a = &k;
  if (a == nullptr) return "failure: unknown NLopt algorithm " + name;
  nlopt_srand(static_cast<unsigned long>(options.seed));  // the stochastic global algorithms
  const int num_constraints = run->problem().num_constraints();
  if (a->global) return RunOnce(*a, start_unit, run->remaining(), run, num_constraints);

  // Local: the start point, then starts − 1 uniform points of the unit box,
  // each with an equal share of what is left of the budget.
  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::string termination;
  for (int k = 0; k < options.starts && !run->ShouldStop(); ++k) {
    std::vector<double> u0 = start_unit;
    if (k > 0)
      for (double& v : u0) v = uniform(random);
    const int share = std::max(1, run->remaining() / (options.starts - k));
    const int limit = run->evaluations() + share;
    // An infeasible start: first minimize the violation (phase 1), then
    // optimize from the first feasible point found (phase 2).
    if (run->best() == nullptr && run->At(u0).violation > 0.0) {
      if (RunOnce(*a, u0, share, run, num_constraints, true) != "feasible") continue;
      u0 = run->UnitOf(*run->best());
    }
    termination = RunOnce(*a, u0, std::max(1, limit - run->evaluations()), run, num_constraints);
  }
  // Budget left after convergence: restart from the best point with a fresh
  // initial step (a new trust region / simplex) while that improves it.
  while (termination == "converged" && !run->ShouldStop() && run->best() != nullptr) {
    const double before = run->best()->value;
    termination = RunOnce(*a, run->UnitOf(*run->best()), run->remaining(), run, num_constraints);
    if (run->best()->value == before) break;
  }
  return termination;
}

}  // namespace mjls::tuning::internal
