// The composite plans as the server drives them: one child at a time finishing, partial results
// visible in between, the same children regardless of who runs them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/scene_registry.h"

using nlohmann::json;

namespace {

json fake_wave(double beta, double eta) {
    return {{"scene", "wave"}, {"dp_nratio", beta}, {"eta_peak_mean", eta}, {"eta_energy_mean", eta},
            {"cp_m_s", 5000.0}, {"boundary_cp_m_s", 5100.0}, {"mean_spacing_m", 1.0},
            {"theory", {{"kelvin_voigt", {{"eta_energy", 0.0}, {"normal_energy_share", 1.0},
                                          {"tau_n_per_dp_nratio_s", 1e-5}}}}}};
}

}  // namespace

TEST(SweepPlan, FirstRunAloneThenTheRestWithItsBoundaryThenPartialsThenTheResult) {
    const json params = {{"fidelity", "fast"}, {"dp_nratio_values", {0.2, 0.4, 0.6}}};
    demcal::io::Plan p = demcal::io::plan("sweep", params, {});
    ASSERT_EQ(p.next.size(), 1u);
    EXPECT_EQ(p.next[0]["params"]["dp_nratio"], 0.0);
    std::vector<json> done = {fake_wave(0.0, 0.01)};
    p = demcal::io::plan("sweep", params, done);
    ASSERT_EQ(p.next.size(), 3u);
    EXPECT_EQ(p.next[0]["params"]["boundary_cp"], 5100.0);  // the first run's boundary, reused
    done.push_back(fake_wave(0.2, 0.02));
    p = demcal::io::plan("sweep", params, done);  // a batch half done: rows so far, nothing new
    EXPECT_TRUE(p.next.empty());
    EXPECT_FALSE(p.result.has_value());
    EXPECT_EQ(p.partial["rows"].size(), 2u);
    EXPECT_EQ(p.partial["points_done"], 2);
    done.push_back(fake_wave(0.4, 0.03));
    done.push_back(fake_wave(0.6, 0.04));
    p = demcal::io::plan("sweep", params, done);
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["rows"].size(), 4u);
    EXPECT_EQ((*p.result)["eta0_peak"], 0.01);
}

TEST(CalibratePlan, AsksForBetaZeroFirstAndOneRunAtATime) {
    const json params = {{"fidelity", "fast"}, {"eta_target", 0.03}};
    demcal::io::Plan p = demcal::io::plan("calibrate", params, {});
    ASSERT_EQ(p.next.size(), 1u);
    EXPECT_EQ(p.next[0]["params"]["dp_nratio"], 0.0);
    p = demcal::io::plan("calibrate", params, {fake_wave(0.0, 0.01)});
    ASSERT_EQ(p.next.size(), 1u);
    const double beta = p.next[0]["params"]["dp_nratio"];
    EXPECT_GT(beta, 0.0);
    EXPECT_LE(beta, 1.0);
    EXPECT_EQ(p.partial["status"], "running");
}
