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

// Issue 15: a calibration without an answer carries no beta_n that looks like one: beta_n and
// eta_achieved are null, best_beta_n and best_eta say what came closest.
TEST(CalibratePlan, UnreachableAndExhaustedCarryNoBetaButTheBestPoint) {
    // eta_0 = 0.01 above the target: unreachable after the beta_n = 0 run.
    demcal::io::Plan p = demcal::io::plan("calibrate", {{"fidelity", "fast"}, {"eta_target", 0.005}},
                                          {fake_wave(0.0, 0.01)});
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["status"], "unreachable");
    EXPECT_TRUE((*p.result)["beta_n"].is_null()) << p.result->dump();
    EXPECT_TRUE((*p.result)["eta_achieved"].is_null());
    EXPECT_EQ((*p.result)["best_beta_n"], 0.0);
    EXPECT_EQ((*p.result)["best_eta"], 0.01);
    // Two runs allowed, the second misses the target: exhausted, the closer run is the best.
    const json two = {{"fidelity", "fast"}, {"eta_target", 0.03}, {"max_runs", 2}};
    p = demcal::io::plan("calibrate", two, {fake_wave(0.0, 0.01)});
    ASSERT_EQ(p.next.size(), 1u);
    EXPECT_TRUE(p.partial["beta_n"].is_null());  // running: no answer yet either
    const double beta = p.next[0]["params"]["dp_nratio"];
    p = demcal::io::plan("calibrate", two, {fake_wave(0.0, 0.01), fake_wave(beta, 0.02)});
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["status"], "exhausted");
    EXPECT_TRUE((*p.result)["beta_n"].is_null()) << p.result->dump();
    EXPECT_EQ((*p.result)["best_beta_n"], beta);
    EXPECT_EQ((*p.result)["best_eta"], 0.02);
    // Converged: beta_n is the answer.
    p = demcal::io::plan("calibrate", {{"fidelity", "fast"}, {"eta_target", 0.01}}, {fake_wave(0.0, 0.01)});
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["status"], "converged");
    EXPECT_EQ((*p.result)["beta_n"], 0.0);
    EXPECT_EQ((*p.result)["eta_achieved"], 0.01);
}

namespace {

json fake_ucs(double ucs, double e, double nu) {
    return {{"scene", "ucs"}, {"ucs_pa", ucs}, {"youngs_pa", e}, {"poisson", nu}};
}

}  // namespace

TEST(CalibrateStaticPlan, ChildrenAreValidJobsAndTheScalingLawsComeFirst) {
    const json params = {{"fidelity", "fast"},
                         {"targets", {{"ucs_pa", 60e6}, {"youngs_pa", 50e9}}},
                         {"free", {"emod", "pb_ten", "pb_coh"}},
                         {"seed_count", 2}};
    demcal::io::Plan p = demcal::io::plan("calibrate_static", params, {});
    ASSERT_EQ(p.next.size(), 2u);  // a ucs per seed
    for (const auto& c : p.next) {
        EXPECT_EQ(c["scene"], "ucs");
        EXPECT_TRUE(demcal::io::validate("ucs", c["params"]).empty()) << c.dump();
        EXPECT_EQ(c["params"]["packing"], "reference");
    }
    EXPECT_EQ(p.next[1]["params"]["seed"], 2);
    EXPECT_EQ(p.partial["status"], "running");
    // Trial 0 measured twice the target E and UCS (mean over the seeds): the scaling laws halve
    // emod (E ∝ emod) and the strengths (UCS ∝ pb_ten, pb_coh), within the step limit of ln 2.
    p = demcal::io::plan("calibrate_static", params, {fake_ucs(110e6, 95e9, 0.2), fake_ucs(130e6, 105e9, 0.2)});
    ASSERT_EQ(p.next.size(), 2u);
    EXPECT_NEAR(p.next[0]["params"]["emod"].get<double>(), 55e9 / 2.0, 1e-6 * 55e9);
    EXPECT_NEAR(p.next[0]["params"]["pb_emod"].get<double>(), 55e9 / 2.0, 1e-6 * 55e9);
    EXPECT_NEAR(p.next[0]["params"]["pb_ten"].get<double>(), 70e6 / 2.0, 1e-3 * 70e6);
    EXPECT_NEAR(p.next[0]["params"]["pb_coh"].get<double>(), 150e6 / 2.0, 1e-3 * 150e6);
    EXPECT_EQ(p.partial["history"][0]["measured"]["ucs_pa"], 120e6);  // the mean of the seeds
    // Trial 1 on target: converged, parameters ready for model_from.
    p = demcal::io::plan("calibrate_static", params,
                         {fake_ucs(110e6, 95e9, 0.2), fake_ucs(130e6, 105e9, 0.2), fake_ucs(60e6, 50e9, 0.2),
                          fake_ucs(60.5e6, 50.2e9, 0.2)});
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["status"], "converged");
    EXPECT_EQ((*p.result)["iterations"], 2);
    EXPECT_NEAR((*p.result)["parameters"]["emod"].get<double>(), 27.5e9, 1e-3 * 27.5e9);
}

TEST(CalibrateStaticPlan, BadTargetsNameTheField) {
    auto first_pointer = [](const json& params) {
        const auto e = demcal::io::validate("calibrate_static", params);
        return e.empty() ? std::string() : e.front().pointer;
    };
    EXPECT_EQ(first_pointer({{"targets", {{"ucs_pa", -1.0}}}}), "/targets/ucs_pa");
    EXPECT_EQ(first_pointer({{"targets", {{"youngs_pa", "big"}}}}), "/targets/youngs_pa");
    EXPECT_EQ(first_pointer({{"targets", {{"poisson", 0.25}}}, {"tolerances", {{"poisson", 0.0}}}}), "/tolerances/poisson");
    EXPECT_EQ(first_pointer({{"targets", {{"density", 1.0}}}}), "/targets/density");
    EXPECT_EQ(first_pointer({{"targets", json::object()}}), "/targets");
    EXPECT_EQ(first_pointer(json::object()), "/targets");
    EXPECT_EQ(first_pointer({{"targets", {{"ucs_pa", 1e8}}}, {"free", {"pb_mcf"}}}), "/free/pb_mcf");
    EXPECT_EQ(first_pointer({{"targets", {{"ucs_pa", 1e8}}}, {"seeds", {1}}, {"seed_count", 2}}), "/seed_count");
    EXPECT_TRUE(first_pointer({{"targets", {{"ucs_pa", 1e8}, {"friction_angle_deg", 30.0}}}}).empty());
}

TEST(ModelFrom, TheCalibratedParametersBecomeTheScenesUnlessNamed) {
    const json calibrated = {{"emod", 40e9}, {"pb_emod", 41e9}, {"pb_ten", 50e6}, {"dp_nratio", 0.0}};
    const json wave = demcal::io::resolved_params(
        "wave", {{"fidelity", "fast"}, {"model_from", calibrated}, {"pb_ten", 60e6}, {"dp_nratio", 0.3}});
    EXPECT_EQ(wave["emod"], 40e9);
    EXPECT_EQ(wave["pb_emod"], 41e9);
    EXPECT_EQ(wave["pb_ten"], 60e6);     // named by the scene's params: theirs
    EXPECT_EQ(wave["dp_nratio"], 0.3);   // the dashpots are the wave's own
    EXPECT_FALSE(wave.contains("model_from"));
    const json sweep = demcal::io::resolved_params("sweep", {{"fidelity", "fast"}, {"model_from", calibrated}});
    EXPECT_EQ(sweep["emod"], 40e9);
    const auto e = demcal::io::validate("calibrate", {{"eta_target", 0.05}, {"model_from", "a-job-id"}});
    ASSERT_FALSE(e.empty());
    EXPECT_EQ(e.front().pointer, "/model_from");
    const auto e2 = demcal::io::validate("ucs", {{"model_from", {{"emod", "x"}}}});
    ASSERT_FALSE(e2.empty());
    EXPECT_EQ(e2.front().pointer, "/model_from/emod");
}

// Issue 15: the genesis warnings about a specimen come once, under specimen_warnings: a static
// test's from the stats it reports (not mixed into its own warnings), a composite's once for all
// its children.
TEST(SpecimenWarnings, OnceUnderTheirOwnKey) {
    json ucs = {{"scene", "ucs"}, {"warnings", {"the scene's own"}},
                {"specimen", {{"particles", 1000}, {"porosity", 0.30}, {"floaters", 50}}}};
    demcal::io::add_specimen_warnings("ucs", {{"fidelity", "fast"}}, ucs);
    ASSERT_EQ(ucs["specimen_warnings"].size(), 2u) << ucs.dump();  // porosity off the target, 5 % floaters
    EXPECT_NE(ucs["specimen_warnings"][0].get<std::string>().find("porosity 0.3 differs"), std::string::npos);
    EXPECT_EQ(ucs["warnings"], json({"the scene's own"}));
    json fine = {{"specimen", {{"particles", 1000}, {"porosity", 0.16}, {"floaters", 0}}}};
    demcal::io::add_specimen_warnings("ucs", {{"fidelity", "fast"}, {"porosity", 0.16}}, fine);
    EXPECT_TRUE(fine["specimen_warnings"].empty());
    // A sweep's children share the specimen: its result says so once.
    json w0 = fake_wave(0.0, 0.01), w1 = fake_wave(0.2, 0.02);
    w0["specimen_warnings"] = w1["specimen_warnings"] = {"porosity 0.2 differs from the target"};
    const json params = {{"fidelity", "fast"}, {"dp_nratio_values", {0.2}}};
    const demcal::io::Plan p = demcal::io::plan("sweep", params, {w0, w1});
    ASSERT_TRUE(p.result.has_value());
    EXPECT_EQ((*p.result)["specimen_warnings"], json({"porosity 0.2 differs from the target"}));
}

// Issue 11, Table 3.2: phi above its target on tension-governed bonds. With fric and the
// cohesion / tension ratio free (pb_fa not), the first step lowers the ratio pb_coh / pb_ten --
// which brings shear failure in and lowers phi (tests/core/test_static.cpp measures it) -- and
// fric, while keeping pb_ten x pb_coh (the UCS's prior) where the on-target UCS needs it.
TEST(CalibrateStaticPlan, PhiTooHighLowersTheCohesionToTensionRatio) {
    const json params = {{"fidelity", "fast"},
                         {"targets", {{"ucs_pa", 120e6}, {"friction_angle_deg", 30.0}}},
                         {"free", {"pb_ten", "pb_coh", "fric"}}};
    demcal::io::Plan p = demcal::io::plan("calibrate_static", params, {});
    ASSERT_EQ(p.next.size(), 2u);  // a ucs and a biaxial
    const json biaxial = {{"scene", "biaxial"}, {"friction_angle_deg", 36.0}};
    p = demcal::io::plan("calibrate_static", params, {fake_ucs(120e6, 70e9, 0.2), biaxial});
    ASSERT_EQ(p.next.size(), 2u);
    const json& next = p.next[0]["params"];
    const double ten = next["pb_ten"], coh = next["pb_coh"], fric = next["fric"];
    EXPECT_LT(coh / ten, 0.95 * 150e6 / 70e6);
    EXPECT_LT(fric, 0.4);
    EXPECT_NEAR(std::log(ten * coh), std::log(70e6 * 150e6), 0.01);
}
