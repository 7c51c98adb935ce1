// The sweep and calibration logic alone, on synthetic wave-run summaries (no simulation): the
// plan functions must do the paper's method and stop with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/scenes/scene_calibrate.h"
#include "core/scenes/scene_sweep.h"

using namespace demcal;

namespace {

// A smooth increasing eta(beta_n): eta0 plus a dashpot part.
WavePoint synthetic(double beta, double eta0 = 0.01) {
    WavePoint p;
    p.dp_nratio = beta;
    p.eta_peak = eta0 + 0.04 * beta + 0.01 * beta * beta;
    p.eta_energy = p.eta_peak;
    p.cp_m_s = 5000.0;
    p.mean_spacing_m = 1.0;
    p.normal_energy_share = 0.8;
    p.kv_tau_n_per_unit_dp_nratio_s = 1e-5;
    return p;
}

CalibrateResult drive(const CalibrateDef& d, const std::function<WavePoint(double)>& sim, int* runs) {
    std::vector<WavePoint> done;
    for (int k = 0; k < 50; ++k) {
        const CalibratePlan p = calibrate_step(d, done);
        if (!p.next) {
            *runs = static_cast<int>(done.size());
            return p.result;
        }
        done.push_back(sim(p.next->specimen.model.linear.dp_nratio));
    }
    ADD_FAILURE() << "calibration did not stop";
    return {};
}

}  // namespace

TEST(Calibrate, FindsTheBetaOfAReachableTargetInFewRuns) {
    CalibrateDef d;
    const double beta_true = 0.437;
    d.eta_target = synthetic(beta_true).eta_peak;
    d.tolerance = 0.002;
    int runs = 0;
    const CalibrateResult r = drive(d, [](double b) { return synthetic(b); }, &runs);
    EXPECT_EQ(r.status, CalibrationStatus::converged) << r.reason;
    ASSERT_TRUE(r.beta_n.has_value());
    EXPECT_NEAR(*r.beta_n, beta_true, 0.02);
    EXPECT_LE(runs, 8);
    ASSERT_TRUE(r.first_guess_paper.has_value());
    EXPECT_TRUE(r.eta0.has_value());
    EXPECT_EQ(r.history.front().dp_nratio, 0.0);  // beta_n = 0 first, for eta_0
}

TEST(Calibrate, TargetBelowEta0IsUnreachableWithAReason) {
    CalibrateDef d;
    d.eta_target = 0.005;
    int runs = 0;
    const CalibrateResult r = drive(d, [](double b) { return synthetic(b); }, &runs);
    EXPECT_EQ(r.status, CalibrationStatus::unreachable);
    EXPECT_NE(r.reason.find("eta_0"), std::string::npos) << r.reason;
    EXPECT_EQ(runs, 1);
}

TEST(Calibrate, TargetNeedingBetaAboveOneIsUnreachable) {
    CalibrateDef d;
    d.eta_target = synthetic(1.6).eta_peak;
    int runs = 0;
    const CalibrateResult r = drive(d, [](double b) { return synthetic(b); }, &runs);
    EXPECT_EQ(r.status, CalibrationStatus::unreachable);
    EXPECT_NE(r.reason.find("conclusion 3"), std::string::npos) << r.reason;
}

TEST(Calibrate, StationSpacingConvertsTheTarget) {
    CalibrateDef d;
    d.eta_target = 0.1;
    d.station_spacing = 2.0;  // measured over 2 m; the model's gauges are 1 m apart
    const CalibratePlan p = calibrate_step(d, {synthetic(0.0)});
    // 10 % over 2 m is 5.13 % per metre: two 1 m losses in series give the 2 m loss back
    EXPECT_NEAR(p.result.eta_target_model, 0.0513167, 1e-7);
    const double kept = 1.0 - p.result.eta_target_model;
    EXPECT_NEAR(1.0 - kept * kept, 0.1, 1e-12);
}

TEST(Sweep, RowsCarryThePaperColumnsAndConsistency) {
    SweepDef d;
    d.dp_nratio = {0.01, 0.5, 0.99};
    const std::vector<double> values = sweep_values(d);
    ASSERT_EQ(values.size(), 4u);
    EXPECT_EQ(values.front(), 0.0);
    std::vector<WavePoint> pts;
    for (double b : values) pts.push_back(synthetic(b, 0.042));
    const SweepResult r = summarize_sweep(d, pts);
    ASSERT_EQ(r.rows.size(), 4u);
    ASSERT_TRUE(r.eta0_peak.has_value());
    EXPECT_DOUBLE_EQ(*r.eta0_peak, 0.042);
    // Eq. 2.13 at 0.01 is 4.00 %, Eq. 3.6 with eta0 4.2 % is 4.24 % (paper-compatible)
    EXPECT_NEAR(r.rows[1].paper_eq_2_13, 0.0400, 5e-5);
    EXPECT_NEAR(r.rows[1].paper_eq_3_6, 0.0424, 5e-5);
    EXPECT_NEAR(r.rows[3].paper_eq_2_13, 0.0887, 5e-5);
    EXPECT_NEAR(r.rows[3].paper_eq_3_6, 0.1298, 5e-5);
}

TEST(Sweep, ConsistencyIsTheorySimulatedRatio) {
    // A simulated eta_peak of half the paper's Eq. 3.6 value at beta_n = 0.5 (7.03 %, physics.md
    // §6) is a consistency of 2; one equal to the paper's simulated 12.61 % at 0.99 is 12.98 / 12.61.
    SweepDef d;
    d.dp_nratio = {0.5, 0.99};
    WavePoint zero = synthetic(0.0, 0.042), half = synthetic(0.5, 0.042), high = synthetic(0.99, 0.042);
    zero.eta_peak = 0.042;
    half.eta_peak = 0.5 * 0.0703;
    high.eta_peak = 0.1261;
    const SweepResult r = summarize_sweep(d, {zero, half, high});
    ASSERT_EQ(r.rows.size(), 3u);
    EXPECT_NEAR(r.rows[1].consistency_3_6, 2.0, 2e-3);              // 7.03 is rounded
    EXPECT_NEAR(r.rows[2].consistency_3_6, 12.98 / 12.61, 1e-3);
    EXPECT_NEAR(r.rows[1].consistency_2_13, 0.05657 / (0.5 * 0.0703), 1e-3);
}

TEST(Sweep, DefaultPointsAreThePapersAndTheFirstRunMeasuresTheBoundaryAlone) {
    SweepDef d;
    const std::vector<double> v = sweep_values(d);
    ASSERT_EQ(v.size(), 100u);  // beta_n = 0 and 0.01 ... 0.99
    EXPECT_EQ(v[0], 0.0);
    EXPECT_NEAR(v[1], 0.01, 1e-15);
    EXPECT_NEAR(v[99], 0.99, 1e-12);
    ASSERT_EQ(sweep_runs_to_start(d, {}).size(), 1u);
    EXPECT_FALSE(sweep_runs_to_start(d, {}).front().boundary_cp.has_value());
    WavePoint first = synthetic(0.0);
    first.boundary_cp_m_s = 6543.0;
    const std::vector<WaveDef> batch = sweep_runs_to_start(d, {first});
    ASSERT_EQ(batch.size(), 99u);
    for (const WaveDef& w : batch) EXPECT_EQ(w.boundary_cp.value_or(0.0), 6543.0);
    EXPECT_TRUE(sweep_runs_to_start(d, {first, synthetic(0.01)}).empty());  // the batch is running
    EXPECT_EQ(dp_nratio_range(0.1, 0.5, 0.1).size(), 5u);
}
