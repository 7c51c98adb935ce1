#pragma once
// BracketingSolver: an ask/tell root finder for the calibration loop (SPEC §4.5).
//
// What: finds x in [x_min, x_max] with f(x) = 0 (in calibrate: f(beta_n) = eta_sim - eta_target)
// when every evaluation of f is a whole simulation run, possibly on a remote worker. The solver
// never calls f. The caller asks next_x(), runs the simulation, and tells the result back; it may
// also tell evaluations it made for its own reasons (the beta_n = 0 run that gives eta0).
//
// How:
//   1. search: until two evaluations of opposite sign are known, step from the evaluation with the
//      smallest |f| in the direction where |f| falls (from a monotonicity hint, or the slope to
//      its nearest evaluated neighbour), by a secant estimate overshot by 10 % (so the step tends
//      to cross the root and close a bracket; from the third secant step on the overshoot grows
//      by expansion_factor per step) but capped by a step limit that grows geometrically
//      (initial_step * expansion_factor^k), never outside [x_min, x_max]. If the direction points
//      beyond a limit whose evaluation has the same sign, the target is unreachable (with a hint
//      at once; without one, after the other limit has been evaluated too).
//   2. bracket: regula falsi with Illinois / Anderson–Björck end weighting inside the tightest
//      sign-change bracket; each proposal is strictly inside the bracket and at least x_tol/2
//      from its ends; three steps in a row that fail to halve the bracket force one bisection
//      (worst case: the bracket halves every four evaluations).
//   Converged when |f| <= f_tol at an evaluated point, or when the bracket is <= x_tol wide.
//
// Why: each evaluation costs minutes, so the solver must use every point it has (including points
// told from outside), propose no point twice, and stop with a reason a user can act on.
// Rejected: full Brent (inverse quadratic steps): its state machine is hard to drive from
// outside, and it gains little over Anderson–Björck on the smooth, monotone eta(beta_n) of a
// calibration. A callback-style solver: the caller cannot block on a remote run inside a callback.

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace demcal {

enum class Monotonicity { unknown, increasing, decreasing };

// Settings of one solve. x and f have the caller's units (calibrate: beta_n [-], eta [-]).
struct BracketingSolverDef {
    double x_min = 0.0;        // [x] lower limit of the search interval
    double x_max = 1.0;        // [x] upper limit of the search interval
    double first_guess = 0.5;  // [x] first point to evaluate; clamped into [x_min, x_max]
    // [x] optional interval expected to hold the root; its ends are tried before free expansion.
    std::optional<std::pair<double, double>> bracket_hint;
    double f_tol = 1e-6;        // [f] converged when |f(x)| <= f_tol
    double x_tol = 1e-6;        // [x] converged when the sign-change bracket is <= x_tol wide; > 0
    double initial_step = 0.0;  // [x] first search step; 0 = 10 % of (x_max - x_min)
    double expansion_factor = 2.0;  // [-] growth of the search step limit per step, > 1
    int max_evaluations = 30;       // [-] budget, counting evaluations told from outside too
    Monotonicity monotonicity = Monotonicity::unknown;  // of f over [x_min, x_max], if known
};

enum class SolverStatus {
    running,      // next_x() holds a proposal
    converged,    // best() is the solution
    unreachable,  // no sign change can be found inside [x_min, x_max]; see reason()
    exhausted,    // max_evaluations used up; best() is the best point so far
    failed,       // a told f was not finite
};

struct SolverEvaluation {
    double x;  // [x]
    double f;  // [f]
};

class BracketingSolver {
  public:
    // Throws InputError (core/error.h) naming the field when def is invalid.
    explicit BracketingSolver(const BracketingSolverDef& def);

    // ---- the loop
    // The next x to evaluate while status() == running; empty otherwise. Never an x already told.
    std::optional<double> next_x() const;
    // Records f(x). x is normally next_x(), but any finite x in [x_min, x_max] is accepted.
    // Must only be called while running (asserted).
    void tell(double x, double f);

    // ---- results
    SolverStatus status() const { return status_; }
    // Why the solver stopped (empty while running).
    const std::string& reason() const { return reason_; }
    // The solution once converged; otherwise the evaluation with the smallest |f| (empty before
    // the first evaluation).
    std::optional<SolverEvaluation> best() const;
    // The current sign-change bracket [lo, hi], if one is known.
    std::optional<std::pair<double, double>> bracket() const;
    // Every evaluation, in the order told.
    const std::vector<SolverEvaluation>& history() const { return history_; }

  private:
    enum class Side { none, lo, hi };

    void update_bracket(double x, double f);
    void find_bracket_in_history();
    void plan();
    void plan_bracket_step();
    void plan_search_step();
    // The search's stages (plan_search_step).
    struct SearchDirection {
        int d = 0;                                   // +1 towards x_max, -1 towards x_min, 0 unknown
        double slope = 0.0;                          // secant slope from the nearest evaluation
        const SolverEvaluation* nearest = nullptr;  // the evaluation nearest the best one
        bool has_slope() const { return nearest && slope != 0.0 && std::isfinite(slope); }
    };
    SearchDirection search_direction(const SolverEvaluation& b, int s) const;
    void plan_undirected_step(const SolverEvaluation& b, int s);
    void plan_directed_step(const SolverEvaluation& b, int s, const SearchDirection& dir);
    void finish_same_sign_at_both_limits(int s);
    double limit_in(int dir) const;
    static const char* side_name(int dir);
    void finish(SolverStatus status, std::string reason);
    bool evaluated(double x) const;
    double min_separation(double x) const;

    // configuration
    BracketingSolverDef def_;
    // runtime state
    std::vector<SolverEvaluation> history_;
    SolverStatus status_ = SolverStatus::running;
    std::string reason_;
    double next_ = 0.0;
    std::optional<SolverEvaluation> solution_;
    double step_limit_ = 0.0;  // [x] current cap of a search step
    int secant_steps_ = 0;     // secant steps taken in the search phase
    // sign-change bracket: true values and Illinois-weighted values
    bool has_bracket_ = false;
    double lo_ = 0.0, f_lo_ = 0.0, w_lo_ = 0.0;
    double hi_ = 0.0, f_hi_ = 0.0, w_hi_ = 0.0;
    Side last_replaced_ = Side::none;
    double width_ref_ = 0.0;       // bracket width at the last halving
    int steps_since_halving_ = 0;  // bracket steps since then
};

}  // namespace demcal
