// Ask/tell bracketing root finder; see root_finding.h for the method.
#include "core/analysis/root_finding.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace demcal {

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();
// A secant step in the search phase is lengthened by this factor, so that it tends to land just
// past the root and close a bracket instead of creeping up on it from one side.
constexpr double secant_overshoot = 1.1;
// Bracket steps allowed without halving the bracket before one bisection is forced.
constexpr int steps_per_halving = 3;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

void require(bool ok, const char* field, const std::string& message) {
    if (!ok) throw InputError(field, message);
}

}  // namespace

BracketingSolver::BracketingSolver(const BracketingSolverDef& def) : def_(def) {
    require(std::isfinite(def.x_min) && std::isfinite(def.x_max) && def.x_min < def.x_max, "/x_min",
            "need finite x_min < x_max, got [" + num(def.x_min) + ", " + num(def.x_max) + "]");
    require(std::isfinite(def.first_guess), "/first_guess",
            "must be finite, got " + num(def.first_guess));
    if (def.bracket_hint) {
        const auto [a, b] = *def.bracket_hint;
        require(std::isfinite(a) && std::isfinite(b) && a < b && a >= def.x_min && b <= def.x_max,
                "/bracket_hint",
                "need x_min <= lo < hi <= x_max, got [" + num(a) + ", " + num(b) + "]");
    }
    require(std::isfinite(def.f_tol) && def.f_tol >= 0.0, "/f_tol",
            "must be finite and >= 0, got " + num(def.f_tol));
    require(std::isfinite(def.x_tol) && def.x_tol > 0.0, "/x_tol",
            "must be finite and > 0, got " + num(def.x_tol));
    require(std::isfinite(def.initial_step) && def.initial_step >= 0.0, "/initial_step",
            "must be finite and >= 0 (0 = automatic), got " + num(def.initial_step));
    require(std::isfinite(def.expansion_factor) && def.expansion_factor > 1.0, "/expansion_factor",
            "must be finite and > 1, got " + num(def.expansion_factor));
    require(def.max_evaluations >= 1, "/max_evaluations",
            "must be >= 1, got " + std::to_string(def.max_evaluations));

    def_.first_guess = std::clamp(def.first_guess, def.x_min, def.x_max);
    step_limit_ = def.initial_step > 0.0 ? def.initial_step : 0.1 * (def.x_max - def.x_min);
    next_ = def_.first_guess;
}

std::optional<double> BracketingSolver::next_x() const {
    if (status_ != SolverStatus::running) return std::nullopt;
    return next_;
}

std::optional<SolverEvaluation> BracketingSolver::best() const {
    if (solution_) return solution_;
    if (history_.empty()) return std::nullopt;
    return *std::min_element(history_.begin(), history_.end(),
                             [](const SolverEvaluation& a, const SolverEvaluation& b) {
                                 return std::abs(a.f) < std::abs(b.f);
                             });
}

std::optional<std::pair<double, double>> BracketingSolver::bracket() const {
    if (!has_bracket_) return std::nullopt;
    return std::make_pair(lo_, hi_);
}

void BracketingSolver::finish(SolverStatus status, std::string reason) {
    status_ = status;
    reason_ = std::move(reason);
}

bool BracketingSolver::evaluated(double x) const {
    return std::any_of(history_.begin(), history_.end(),
                       [x](const SolverEvaluation& e) { return e.x == x; });
}

// Smallest distance between two points worth distinguishing near x: half of x_tol, and never
// less than a few ulps so that x + separation != x.
double BracketingSolver::min_separation(double x) const {
    return std::max(0.5 * def_.x_tol, 8.0 * eps * std::max(1.0, std::abs(x)));
}

void BracketingSolver::tell(double x, double f) {
    assert(status_ == SolverStatus::running);
    assert(std::isfinite(x) && x >= def_.x_min && x <= def_.x_max);
    if (status_ != SolverStatus::running || !(x >= def_.x_min && x <= def_.x_max)) return;
    if (!std::isfinite(f)) {
        history_.push_back({x, f});
        finish(SolverStatus::failed,
               "f is not finite at x = " + num(x) + ": the evaluation failed");
        return;
    }
    history_.push_back({x, f});
    if (std::abs(f) <= def_.f_tol) {
        solution_ = SolverEvaluation{x, f};
        finish(SolverStatus::converged, "|f| = " + num(std::abs(f)) +
                                            " <= f_tol = " + num(def_.f_tol) + " at x = " + num(x));
        return;
    }
    if (has_bracket_) {
        update_bracket(x, f);
    } else {
        find_bracket_in_history();
    }
    if (has_bracket_) {
        const double width = hi_ - lo_;
        if (width <= def_.x_tol || width <= 4.0 * eps * std::max(std::abs(lo_), std::abs(hi_))) {
            solution_ = std::abs(f_lo_) <= std::abs(f_hi_) ? SolverEvaluation{lo_, f_lo_}
                                                           : SolverEvaluation{hi_, f_hi_};
            finish(SolverStatus::converged, "the sign change is bracketed by [" + num(lo_) + ", " +
                                                num(hi_) +
                                                "], narrower than x_tol = " + num(def_.x_tol));
            return;
        }
    }
    if (static_cast<int>(history_.size()) >= def_.max_evaluations) {
        const SolverEvaluation b = *best();
        finish(SolverStatus::exhausted, "budget of " + std::to_string(def_.max_evaluations) +
                                            " evaluations used; best |f| = " + num(std::abs(b.f)) +
                                            " at x = " + num(b.x));
        return;
    }
    plan();
}

// Illinois update with the Anderson–Björck factor: the new point replaces the end whose f has
// its sign. When the same end is replaced twice in a row, the kept end's weight is scaled by
// m = 1 - f_new / f_old (f_old: the replaced value), or by 1/2 (plain Illinois) when m <= 0. This
// pulls the next regula-falsi point towards the kept end, and pulls hard when f barely fell
// (a flat or multiple root), where the fixed Illinois 1/2 needs many steps.
void BracketingSolver::update_bracket(double x, double f) {
    if (!(x > lo_ && x < hi_)) return;  // a point told from outside the bracket adds nothing
    const auto factor = [f](double f_old) {
        const double m = 1.0 - f / f_old;
        return m > 0.0 ? m : 0.5;
    };
    if (sign_of(f) == sign_of(f_lo_)) {
        if (last_replaced_ == Side::lo) w_hi_ *= factor(f_lo_);
        lo_ = x;
        f_lo_ = f;
        w_lo_ = f;
        last_replaced_ = Side::lo;
    } else {
        if (last_replaced_ == Side::hi) w_lo_ *= factor(f_hi_);
        hi_ = x;
        f_hi_ = f;
        w_hi_ = f;
        last_replaced_ = Side::hi;
    }
    ++steps_since_halving_;
    if (hi_ - lo_ <= 0.5 * width_ref_) {
        width_ref_ = hi_ - lo_;
        steps_since_halving_ = 0;
    }
}

// The narrowest pair of x-adjacent evaluations whose f have opposite signs.
void BracketingSolver::find_bracket_in_history() {
    std::vector<SolverEvaluation> sorted = history_;
    std::sort(sorted.begin(), sorted.end(),
              [](const SolverEvaluation& a, const SolverEvaluation& b) { return a.x < b.x; });
    double best_width = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
        const SolverEvaluation& a = sorted[i];
        const SolverEvaluation& b = sorted[i + 1];
        if (sign_of(a.f) * sign_of(b.f) < 0 && b.x - a.x < best_width) {
            best_width = b.x - a.x;
            lo_ = a.x;
            f_lo_ = w_lo_ = a.f;
            hi_ = b.x;
            f_hi_ = w_hi_ = b.f;
            has_bracket_ = true;
        }
    }
    if (has_bracket_) {
        last_replaced_ = Side::none;
        width_ref_ = hi_ - lo_;
        steps_since_halving_ = 0;
    }
}

void BracketingSolver::plan() {
    if (has_bracket_) {
        plan_bracket_step();
    } else {
        plan_search_step();
    }
    assert(status_ != SolverStatus::running || (std::isfinite(next_) && !evaluated(next_)));
}

void BracketingSolver::plan_bracket_step() {
    const double width = hi_ - lo_;
    const double mid = lo_ + 0.5 * width;
    const double sep = std::min(min_separation(mid), 0.25 * width);
    double x = lo_ - w_lo_ * width / (w_hi_ - w_lo_);  // weighted regula falsi
    if (steps_since_halving_ >= steps_per_halving || !std::isfinite(x) || x <= lo_ || x >= hi_) {
        x = mid;
    }
    // Keep clear of the ends: a point within x_tol/2 of an end either closes the bracket to
    // <= x_tol or moves that end by a useful amount.
    x = std::clamp(x, lo_ + sep, hi_ - sep);
    if (!(x > lo_ && x < hi_)) x = mid;  // only when sep rounds away (bracket at ulp scale)
    next_ = x;
}

// The search before a bracket exists, in three stages: which way |f| falls (search_direction),
// then a step without a known direction (plan_undirected_step) or towards the root
// (plan_directed_step). Every evaluation so far has the sign of the best one, else a bracket
// would exist.
void BracketingSolver::plan_search_step() {
    const SolverEvaluation b = *best();
    const int s = sign_of(b.f);
    const SearchDirection dir = search_direction(b, s);
    const bool hinted = def_.monotonicity != Monotonicity::unknown;

    // A monotone f whose root lies beyond an evaluated limit: nothing more to try.
    if (hinted && b.x == limit_in(dir.d)) {
        finish(SolverStatus::unreachable,
               "f = " + num(b.f) + " at " + side_name(dir.d) + " = " + num(b.x) +
                   " and f is declared monotone: the root lies beyond " + side_name(dir.d));
        return;
    }
    // The first guess, unless a monotonicity hint already shows the root is on its far side.
    if (!evaluated(def_.first_guess) && (!hinted || dir.d * (def_.first_guess - b.x) > 0.0)) {
        next_ = def_.first_guess;
        return;
    }
    if (dir.d == 0) {
        plan_undirected_step(b, s);
    } else {
        plan_directed_step(b, s, dir);
    }
}

// Direction in which |f| falls: +1 towards x_max, -1 towards x_min, 0 unknown; from the
// monotonicity hint, else from the secant slope to the evaluation nearest the best one.
BracketingSolver::SearchDirection BracketingSolver::search_direction(const SolverEvaluation& b, int s) const {
    SearchDirection dir;
    for (const SolverEvaluation& e : history_) {
        if (e.x != b.x && (!dir.nearest || std::abs(e.x - b.x) < std::abs(dir.nearest->x - b.x))) {
            dir.nearest = &e;
        }
    }
    if (dir.nearest) dir.slope = (b.f - dir.nearest->f) / (b.x - dir.nearest->x);
    if (def_.monotonicity != Monotonicity::unknown) {
        dir.d = def_.monotonicity == Monotonicity::increasing ? -s : s;
    } else if (dir.has_slope()) {
        dir.d = -s * sign_of(dir.slope);
    }
    return dir;
}

double BracketingSolver::limit_in(int dir) const { return dir > 0 ? def_.x_max : def_.x_min; }

const char* BracketingSolver::side_name(int dir) { return dir > 0 ? "x_max" : "x_min"; }

void BracketingSolver::finish_same_sign_at_both_limits(int s) {
    finish(SolverStatus::unreachable,
           "f has the same sign at both limits (f(x_min = " + num(def_.x_min) + ") and f(x_max = " +
               num(def_.x_max) + ") are both " + (s > 0 ? "positive" : "negative") +
               "): no root is bracketed in [x_min, x_max]");
}

// No usable slope: step beyond the outermost evaluation on the wider side first.
void BracketingSolver::plan_undirected_step(const SolverEvaluation& b, int s) {
    double x_lo = b.x, x_hi = b.x;
    for (const SolverEvaluation& e : history_) {
        x_lo = std::min(x_lo, e.x);
        x_hi = std::max(x_hi, e.x);
    }
    const int first_dir = (def_.x_max - b.x >= b.x - def_.x_min) ? 1 : -1;
    for (int dir : {first_dir, -first_dir}) {
        const double edge = dir > 0 ? x_hi : x_lo;
        if (edge == limit_in(dir)) continue;
        if (def_.bracket_hint) {
            const double end = dir > 0 ? def_.bracket_hint->second : def_.bracket_hint->first;
            if (dir * (end - edge) > 0.0 && !evaluated(end)) {
                next_ = end;
                return;
            }
        }
        const double step = std::max(step_limit_, min_separation(edge));
        next_ = std::clamp(edge + dir * step, def_.x_min, def_.x_max);
        step_limit_ *= def_.expansion_factor;
        return;
    }
    finish_same_sign_at_both_limits(s);
}

// A known direction: the other limit once if the slope points beyond this one, a local minimum
// of |f| if an evaluation already lies that way, else a (growing) secant step towards the root.
void BracketingSolver::plan_directed_step(const SolverEvaluation& b, int s, const SearchDirection& dir) {
    const int d = dir.d;
    if (b.x == limit_in(d)) {
        // No hint: the slope says the root is beyond this limit; check the other limit once.
        if (!evaluated(limit_in(-d))) {
            next_ = limit_in(-d);
            return;
        }
        finish_same_sign_at_both_limits(s);
        return;
    }
    for (const SolverEvaluation& e : history_) {
        if (d * (e.x - b.x) > 0.0) {
            finish(SolverStatus::unreachable,
                   "f is not monotone: |f| has a local minimum near x = " + num(b.x) +
                       " (f = " + num(b.f) +
                       ") without a sign change; tell a point beyond it "
                       "or narrow [x_min, x_max]");
            return;
        }
    }
    if (def_.bracket_hint) {
        const double end = d > 0 ? def_.bracket_hint->second : def_.bracket_hint->first;
        if (d * (end - b.x) > 0.0 && !evaluated(end)) {
            next_ = end;
            return;
        }
    }
    double step = step_limit_;
    if (dir.has_slope()) {
        const double secant = -b.f / dir.slope;  // signed distance to the secant root
        if (d * secant > 0.0) {
            // Secant steps that keep landing short of the root (a flat or multiple root, a convex
            // approach) get a geometrically growing overshoot from the third one on, so that the
            // search closes a bracket instead of creeping up on the root from one side.
            double overshoot = secant_overshoot;
            if (secant_steps_ >= 2) overshoot *= std::pow(def_.expansion_factor, secant_steps_ - 1);
            step = std::min(step, overshoot * std::abs(secant));
            ++secant_steps_;
        }
    }
    step = std::max(step, min_separation(b.x));
    next_ = std::clamp(b.x + d * step, def_.x_min, def_.x_max);
    step_limit_ *= def_.expansion_factor;
}

}  // namespace demcal
