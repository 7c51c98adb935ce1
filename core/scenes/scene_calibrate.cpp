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

CalibratePlan calibrate_step(const CalibrateDef& d, const std::vector<WavePoint>& done) {
    CalibratePlan plan;
    CalibrateResult& r = plan.result;
    r.status = "running";
    r.eta_target = d.eta_target;
    r.iterations = static_cast<int>(done.size());
    auto eta_of = [&](const WavePoint& p) { return d.measure == EtaMeasure::peak ? p.eta_peak : p.eta_energy; };
    for (const auto& p : done) r.history.push_back({p.dp_nratio, eta_of(p)});
    if (done.empty()) {
        WaveDef w = d.wave;
        w.model.linear.dp_nratio = 0.0;  // eta_0: what the model loses without normal dashpots
        plan.next = w;
        return plan;
    }
    const WavePoint& zero = done.front();
    const double spacing = zero.mean_spacing_m;
    // A target measured over another distance: energy decays exponentially with distance.
    const double target = d.station_spacing ? 1.0 - std::pow(1.0 - d.eta_target, spacing / *d.station_spacing)
                                            : d.eta_target;
    r.eta_target_model = target;
    const double eta0 = eta_of(zero);
    r.eta0 = eta0;
    const double tol = d.tolerance * target;

    // First guesses: the paper's Eq. 3.6 inverse (paper-compatible numbers) and the Kelvin-Voigt
    // estimator on the model's own contacts (physics.md §6).
    r.first_guess_paper = paper_eq_3_6_inverse(target, eta0, d.wave.paper);
    if (target > eta0 && zero.cp_m_s > 0.0 && zero.kv_tau_n_per_unit_dp_nratio_s > 0.0) {
        const double eta_dashpot = 1.0 - (1.0 - target) / (1.0 - eta0);
        const double omega = 2.0 * std::numbers::pi * d.wave.frequency / std::sqrt(3.0);
        const double tau = tau_from_eta(eta_dashpot, zero.cp_m_s, omega, spacing);
        const double share = std::max(zero.normal_energy_share, 1e-3);
        if (std::isfinite(tau) && tau > 0.0) r.first_guess_kv = tau / (share * zero.kv_tau_n_per_unit_dp_nratio_s);
    }

    auto keep_best = [&](const WavePoint& best) {
        r.best_beta_n = best.dp_nratio;
        r.best_eta = eta_of(best);
    };
    auto finish = [&](const std::string& status, const std::string& reason, std::optional<WavePoint> best) {
        r.status = status;
        r.reason = reason;
        if (best) {
            keep_best(*best);
            if (status == "converged") {
                r.beta_n = best->dp_nratio;
                r.eta_achieved = eta_of(*best);
            }
        }
        return plan;
    };
    if (std::abs(eta0 - target) <= tol) return finish("converged", "the beta_n = 0 model already matches", zero);
    if (target < eta0)
        return finish("unreachable",
                      "target " + std::to_string(target) + " is below eta_0 = " + std::to_string(eta0) +
                          ": the model loses more without normal dashpots (scattering, dispersion, "
                          "boundaries, dp_sratio) than the rock does",
                      zero);

    BracketingSolverDef sd;
    sd.x_min = 0.0;
    sd.x_max = d.beta_max;
    double guess = r.first_guess_kv.value_or(r.first_guess_paper.value_or(0.5 * d.beta_max));
    sd.first_guess = std::clamp(guess, 1e-3 * d.beta_max, d.beta_max);
    sd.f_tol = tol;
    sd.x_tol = 1e-3;
    sd.max_evaluations = d.max_runs;
    sd.monotonicity = Monotonicity::increasing;
    BracketingSolver solver(sd);
    for (const auto& p : done) {
        if (solver.status() != SolverStatus::running) break;
        solver.tell(p.dp_nratio, eta_of(p) - target);
    }
    // best point so far
    const WavePoint* best = &done.front();
    for (const auto& p : done)
        if (std::abs(eta_of(p) - target) < std::abs(eta_of(*best) - target)) best = &p;
    switch (solver.status()) {
        case SolverStatus::running: {
            WaveDef w = d.wave;
            w.model.linear.dp_nratio = *solver.next_x();
            if (!w.boundary_cp && zero.boundary_cp_m_s > 0.0) w.boundary_cp = zero.boundary_cp_m_s;
            w.measure_cs = false;  // the beta_n = 0 run measured C_s of this model
            plan.next = w;
            if (best) keep_best(*best);
            return plan;
        }
        case SolverStatus::converged:
            return finish("converged", "|eta_sim - eta_target| within the tolerance", *best);
        case SolverStatus::unreachable:
            return finish("unreachable",
                          "even dp_nratio = " + std::to_string(d.beta_max) +
                              " does not reach the target: dashpots alone cannot supply this attenuation "
                              "(the paper's conclusion 3); solver: " + solver.reason(),
                          *best);
        case SolverStatus::exhausted:
            return finish("exhausted", "the run budget ended before convergence; best point reported", *best);
        case SolverStatus::failed:
            return finish("failed", "a simulated attenuation was not finite", *best);
    }
    return plan;
}

}  // namespace demcal
