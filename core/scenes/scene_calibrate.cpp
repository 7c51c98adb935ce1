#include "core/scenes/scene_calibrate.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/analysis/attenuation_theory.h"
#include "core/analysis/paper_formulas.h"
#include "core/analysis/root_finding.h"
#include "core/error.h"

namespace demcal {

void validate(const CalibrateDef& d) {
    validate(d.wave);
    if (!std::isfinite(d.eta_target) || d.eta_target <= 0.0 || d.eta_target >= 1.0)
        throw InputError("/eta_target", "must be in (0, 1) (a fraction: 0.05 = 5 %)");
    if (d.station_spacing && !(*d.station_spacing > 0.0))
        throw InputError("/station_spacing", "must be > 0 m");
    if (!(d.tolerance > 0.0 && d.tolerance < 1.0)) throw InputError("/tolerance", "must be in (0, 1)");
    if (d.max_runs < 2 || d.max_runs > 100) throw InputError("/max_runs", "must be in [2, 100]");
    if (!(d.beta_max > 0.0 && d.beta_max <= 10.0)) throw InputError("/beta_max", "must be in (0, 10]");
}

namespace {

// The stages of calibrate_step, in the order it runs them.

double eta_of(const CalibrateDef& d, const WavePoint& p) {
    return d.measure == EtaMeasure::peak ? p.eta_peak : p.eta_energy;
}

// The result so far: the target as given and every run done.
CalibrateResult result_so_far(const CalibrateDef& d, const std::vector<WavePoint>& done) {
    CalibrateResult r;
    r.status = CalibrationStatus::running;
    r.eta_target = d.eta_target;
    r.iterations = static_cast<int>(done.size());
    for (const auto& p : done) r.history.push_back({p.dp_nratio, eta_of(d, p)});
    return r;
}

// The target over the model's gauge spacing [-]: energy decays exponentially with distance, so
// a target measured over another distance is carried over by the power of the ratio.
double target_on_model(const CalibrateDef& d, double spacing) {
    return d.station_spacing ? 1.0 - std::pow(1.0 - d.eta_target, spacing / *d.station_spacing) : d.eta_target;
}

// First guesses: the paper's Eq. 3.6 inverse (paper-compatible numbers) and the Kelvin-Voigt
// estimator on the model's own contacts (physics.md §6), both from the beta_n = 0 run.
void first_guesses(const CalibrateDef& d, const WavePoint& zero, CalibrateResult& r) {
    const double target = r.eta_target_model, eta0 = *r.eta0;
    r.first_guess_paper = paper_eq_3_6_inverse(target, eta0, d.wave.paper);
    if (!(target > eta0 && zero.cp_m_s > 0.0 && zero.kv_tau_n_per_unit_dp_nratio_s > 0.0)) return;
    const double eta_dashpot = 1.0 - (1.0 - target) / (1.0 - eta0);
    const double omega = 2.0 * std::numbers::pi * d.wave.frequency / std::sqrt(3.0);
    const double tau = tau_from_eta(eta_dashpot, zero.cp_m_s, omega, zero.mean_spacing_m);
    const double share = std::max(zero.normal_energy_share, 1e-3);
    if (std::isfinite(tau) && tau > 0.0) r.first_guess_kv = tau / (share * zero.kv_tau_n_per_unit_dp_nratio_s);
}

CalibratePlan finished(CalibrateResult r, const CalibrateDef& d, CalibrationStatus status,
                       const std::string& reason, const WavePoint& best) {
    r.status = status;
    r.reason = reason;
    r.best_beta_n = best.dp_nratio;
    r.best_eta = eta_of(d, best);
    if (status == CalibrationStatus::converged) {  // otherwise no number passes for an answer
        r.beta_n = best.dp_nratio;
        r.eta_achieved = eta_of(d, best);
    }
    return {std::nullopt, std::move(r)};
}

// The beta_n = 0 run alone can decide: the target is met already, or lies below eta_0.
std::optional<CalibratePlan> decided_by_eta0(const CalibrateDef& d, const WavePoint& zero, const CalibrateResult& r) {
    const double target = r.eta_target_model, eta0 = *r.eta0;
    if (std::abs(eta0 - target) <= d.tolerance * target)
        return finished(r, d, CalibrationStatus::converged, "the beta_n = 0 model already matches", zero);
    if (target < eta0)
        return finished(r, d, CalibrationStatus::unreachable,
                        "target " + std::to_string(target) + " is below eta_0 = " + std::to_string(eta0) +
                            ": the model loses more without normal dashpots (scattering, dispersion, "
                            "boundaries, dp_sratio) than the rock does",
                        zero);
    return std::nullopt;
}

// The bracketing root finder on eta(beta_n) - target, replayed over the runs done.
BracketingSolver replayed_solver(const CalibrateDef& d, const CalibrateResult& r, const std::vector<WavePoint>& done) {
    BracketingSolverDef sd;
    sd.x_min = 0.0;
    sd.x_max = d.beta_max;
    const double guess = r.first_guess_kv.value_or(r.first_guess_paper.value_or(0.5 * d.beta_max));
    sd.first_guess = std::clamp(guess, 1e-3 * d.beta_max, d.beta_max);
    sd.f_tol = d.tolerance * r.eta_target_model;
    sd.x_tol = 1e-3;
    sd.max_evaluations = d.max_runs;
    sd.monotonicity = Monotonicity::increasing;
    BracketingSolver solver(sd);
    for (const auto& p : done) {
        if (solver.status() != SolverStatus::running) break;
        solver.tell(p.dp_nratio, eta_of(d, p) - r.eta_target_model);
    }
    return solver;
}

// The next wave run: the base at the solver's beta_n, on the boundary C_p the beta_n = 0 run
// measured (and without a second C_s probe: that run measured C_s of this model).
WaveDef next_run(const CalibrateDef& d, const WavePoint& zero, double beta_n) {
    WaveDef w = d.wave;
    w.specimen.model.linear.dp_nratio = beta_n;
    if (!w.boundary_cp && zero.boundary_cp_m_s > 0.0) w.boundary_cp = zero.boundary_cp_m_s;
    w.measure_cs = false;
    return w;
}

}  // namespace

CalibratePlan calibrate_step(const CalibrateDef& d, const std::vector<WavePoint>& done) {
    CalibrateResult r = result_so_far(d, done);
    if (done.empty()) {
        WaveDef w = d.wave;
        w.specimen.model.linear.dp_nratio = 0.0;  // eta_0: what the model loses without normal dashpots
        return {w, std::move(r)};
    }
    const WavePoint& zero = done.front();
    r.eta_target_model = target_on_model(d, zero.mean_spacing_m);
    r.eta0 = eta_of(d, zero);
    first_guesses(d, zero, r);
    if (auto plan = decided_by_eta0(d, zero, r)) return *plan;

    const BracketingSolver solver = replayed_solver(d, r, done);
    const WavePoint* best = &done.front();
    for (const auto& p : done)
        if (std::abs(eta_of(d, p) - r.eta_target_model) < std::abs(eta_of(d, *best) - r.eta_target_model)) best = &p;
    switch (solver.status()) {
        case SolverStatus::running: {
            r.best_beta_n = best->dp_nratio;
            r.best_eta = eta_of(d, *best);
            return {next_run(d, zero, *solver.next_x()), std::move(r)};
        }
        case SolverStatus::converged:
            return finished(r, d, CalibrationStatus::converged, "|eta_sim - eta_target| within the tolerance", *best);
        case SolverStatus::unreachable:
            return finished(r, d, CalibrationStatus::unreachable,
                            "even dp_nratio = " + std::to_string(d.beta_max) +
                                " does not reach the target: dashpots alone cannot supply this attenuation "
                                "(the paper's conclusion 3); solver: " + solver.reason(),
                            *best);
        case SolverStatus::exhausted:
            return finished(r, d, CalibrationStatus::exhausted, "the run budget ended before convergence; best point reported", *best);
        case SolverStatus::failed:
            return finished(r, d, CalibrationStatus::failed, "a simulated attenuation was not finite", *best);
    }
    return {std::nullopt, std::move(r)};
}

}  // namespace demcal
