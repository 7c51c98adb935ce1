// The paper's method end to end on the fast strip, through the JSON layer as the runner and the
// server see it (labelled slow: a genesis of ~800 disks and a dozen wave runs).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "io/scene_registry.h"

using nlohmann::json;

namespace {

json run(const std::string& scene, const json& params) {
    demcal::RunContext ctx;
    ctx.threads = 2;
    return demcal::io::run_scene(scene, params, ctx);
}

}  // namespace

TEST(StripSweep, EtaRisesWithBetaAndTheTableHasThePapersColumns) {
    const json r = run("sweep", {{"fidelity", "fast"}, {"dp_sratio", 0.5},
                                 {"dp_nratio_values", {0.25, 0.5, 0.75, 1.0}}});
    ASSERT_EQ(r["rows"].size(), 5u);  // beta_n = 0 first
    double prev_peak = -1.0, prev_energy = -1.0;
    for (const json& row : r["rows"]) {
        for (const char* col : {"dp_nratio", "eta_peak", "eta_energy", "paper_eq_2_13", "paper_eq_3_6",
                                "consistency_2_13", "consistency_3_6", "kv_eta_energy", "kv_consistency"})
            EXPECT_TRUE(row.contains(col)) << col;
        EXPECT_GT(row["eta_peak"].get<double>(), prev_peak) << row.dump();
        EXPECT_GT(row["eta_energy"].get<double>(), prev_energy) << row.dump();
        prev_peak = row["eta_peak"];
        prev_energy = row["eta_energy"];
    }
    EXPECT_TRUE(r["eta0_peak"].is_number());
    EXPECT_EQ(r["points_done"], 5);
}

TEST(StripWave, ViscousBoundaryAbsorbsAndTheModelIsResolved) {
    const json r = run("wave", {{"fidelity", "fast"}, {"histories", false}});
    const json& d = r["diagnostics"];
    EXPECT_LT(d["reflected_energy_fraction"].get<double>(), 0.05);
    EXPECT_GT(d["particles_per_wavelength"].get<double>(), 10.0);
    EXPECT_LT(d["energy_ledger_residual"].get<double>(), 1e-3);
    EXPECT_LT(d["ambient_velocity_m_s"].get<double>(), 0.02 * 0.01);
    ASSERT_TRUE(r["cp_m_s"].is_number());
    // a bonded disk packing of E* = 55 GPa: C_p between the bar speed of E* and of 2.5 E*
    const double rho = r["bulk_density_kg_m3"], cp = r["cp_m_s"];
    EXPECT_GT(cp, std::sqrt(55e9 / rho));
    EXPECT_LT(cp, std::sqrt(2.5 * 55e9 / rho));
}

TEST(StripCalibrate, RecoversTheDampingRatioThatMadeTheTarget) {
    // 400 Hz: the dashpots' share of eta is 16 times the 100 Hz one, so the round trip is sharp.
    const double beta_true = 0.37;
    const json base = {{"fidelity", "fast"}, {"frequency", 400.0}, {"histories", false}};
    json wave = base;
    wave["dp_nratio"] = beta_true;
    const json w = run("wave", wave);
    json cal = base;
    cal.erase("histories");
    cal["eta_target"] = w["eta_peak_mean"];
    cal["tolerance"] = 0.005;
    cal["max_runs"] = 10;
    const json r = run("calibrate", cal);
    EXPECT_EQ(r["status"], "converged") << r.dump();
    ASSERT_TRUE(r["beta_n"].is_number()) << r.dump();
    EXPECT_NEAR(r["beta_n"].get<double>(), beta_true, 0.02) << r.dump();
    EXPECT_LE(r["iterations"].get<int>(), 8) << r.dump();
}

TEST(StripCalibrate, TargetOutsideTheModelsRangeIsUnreachableNotAnError) {
    // A target of 50 % energy loss by Eq. 2.12 is beyond what the fast strip gives at
    // dp_nratio = beta_max = 1 (1.7e-4 and 7.5e-4 on two realisations of the specimen). The beta_n = 0
    // run, then the beta_max run, and the verdict that dashpots alone cannot supply it. (The
    // other verdict, a target below eta_0, is decided by the first run alone; the fast strip's
    // eta_0 is within +-6e-4 of zero and its sign follows the specimen's realisation, so that
    // branch is tested on a model with a known eta_0: test_sweep_calibrate.cpp, test_plans.cpp.)
    const json r = run("calibrate", {{"fidelity", "fast"}, {"eta_target", 0.5}, {"measure", "energy"}});
    EXPECT_EQ(r["status"], "unreachable") << r.dump();
    ASSERT_EQ(r["history"].size(), 2u) << r.dump();
    EXPECT_EQ(r["history"][0]["dp_nratio"], 0.0);
    EXPECT_EQ(r["history"][1]["dp_nratio"], 1.0);
    EXPECT_LT(r["history"][1]["eta"].get<double>(), 0.5);
    EXPECT_EQ(r["iterations"], 2);
    const std::string reason = r["reason"].get<std::string>();
    EXPECT_NE(reason.find("does not reach the target"), std::string::npos) << reason;
}
