#pragma once
// Scene `calibrate`: the paper's dp_nratio calibration method end to end (SPEC §4.5,
// physics.md §6), as a plain function over wave-run summaries.
//
// A composite like `sweep`: calibrate_step() decides the next wave run from the runs done so
// far (beta_n = 0 for eta_0, then a bracketing root finder seeded by the paper's Eq. 3.6 inverse
// and the Kelvin-Voigt estimator), so demcal-run and the server's worker pool drive the same
// code. Nothing here runs a simulation.

#include <optional>
#include <string>
#include <vector>

#include "core/scenes/calibration_status.h"
#include "core/scenes/scene_sweep.h"

namespace demcal {

struct CalibrateDef {
    WaveDef wave;                           // the base run (statics calibrated first: paper §4 (1))
    double eta_target = 0.05;               // [-] measured energy attenuation
    std::optional<double> station_spacing;  // [m] spacing eta_target was measured over
    EtaMeasure measure = EtaMeasure::peak;  // which definition the target uses (the paper: peak)
    double tolerance = 0.02;                // [-] relative: |eta_sim - eta_target| <= tol * target
    int max_runs = 10;                      // wave runs in all, the beta_n = 0 run included
    double beta_max = 1.0;                  // [-] PFC's convention; above it: unreachable
};

struct CalibrationStep {
    double dp_nratio = 0.0;
    double eta = 0.0;
};

struct CalibrateResult {
    CalibrationStatus status = CalibrationStatus::running;
    std::string reason;
    double eta_target = 0.0;                // [-] as given
    double eta_target_model = 0.0;          // [-] converted to the model's gauge spacing
    std::optional<double> beta_n;           // the calibrated dp_nratio: set only when converged
    std::optional<double> eta_achieved;     // [-] the eta it gives (only when converged)
    // The run closest to the target so far, whatever the status: what an unreachable or
    // exhausted calibration can offer, without passing for an answer.
    std::optional<double> best_beta_n;
    std::optional<double> best_eta;         // [-]
    std::optional<double> eta0;
    std::optional<double> first_guess_paper;  // Eq. 3.6 inverse (paper-compatible)
    std::optional<double> first_guess_kv;     // Kelvin-Voigt estimator
    int iterations = 0;                     // wave runs done
    std::vector<CalibrationStep> history;
};

struct CalibratePlan {
    std::optional<WaveDef> next;  // the next wave run, or empty when finished
    CalibrateResult result;       // so far / final
};

void validate(const CalibrateDef& def);
// Given the runs done so far (in the order this function asked for them), the next run or the
// result. Deterministic: replaying the same points gives the same answer.
CalibratePlan calibrate_step(const CalibrateDef& def, const std::vector<WavePoint>& done);

}  // namespace demcal
