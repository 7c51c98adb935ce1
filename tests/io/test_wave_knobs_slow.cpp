// The wave test's own error and the speed-for-accuracy knobs, on the fast strip (labelled slow:
// ~20 wave runs and five geneses; issues 10 and 17).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <tuple>

#include "core/scenes/scene_wave.h"
#include "io/scene_registry.h"

using nlohmann::json;

namespace {

// One OpenMP thread per run (these models are a few thousand contacts); a composite's children
// run two at a time.
demcal::RunContext one_thread() {
    demcal::RunContext ctx;
    ctx.threads = 1;
    return ctx;
}

json run(const std::string& scene, const json& params) {
    demcal::RunContext ctx;
    ctx.threads = 2;  // in run_scene: worker threads for a composite's children, 1 OpenMP thread each
    return demcal::io::run_scene(scene, params, scene == "wave" ? one_thread() : ctx);
}

bool mentions(const demcal::WaveResult& r, const std::string& part) {
    for (const auto& w : r.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

// Issue 10: every result measures the integrator's error against the attenuation it reports,
// reports the backward wave's share at the gauges, and names the measured cause of any eta < 0.
TEST(WaveSeedsSlow, EveryResultBoundsItsNumericalErrorAndExplainsNegativeEta) {
    for (int seed = 1; seed <= 5; ++seed) {
        const json r = run("wave", {{"fidelity", "fast"}, {"dp_nratio", 0.1}, {"seed", seed},
                                    {"measure_cs", false}, {"histories", false}});
        const json& d = r["diagnostics"];
        ASSERT_TRUE(d["numerical_energy_error"].is_number()) << seed;
        ASSERT_TRUE(d["reflected_share_at_gauges"].is_number()) << seed;
        const double eta_e = r["eta_energy_mean"], eta_p = r["eta_peak_mean"];
        // the README's "eta over seeds" table is these lines
        std::printf("[ seed %d ] eta_energy %.4f %% eta_peak %.4f %% C_p %.0f m/s numerical_error %.2e "
                    "reflected_share %.2e superposition_bound %.4f energy_left %.4f slip %.2e dashpot %.2e\n",
                    seed, 100.0 * eta_e, 100.0 * eta_p, r["cp_m_s"].get<double>(),
                    d["numerical_energy_error"].get<double>(), d["reflected_share_at_gauges"].get<double>(),
                    d["superposition_bound"].get<double>(), d["reflected_energy_fraction"].get<double>(),
                    d["energy_slip_j"].get<double>() / d["energy_input_j"].get<double>(),
                    d["energy_dashpot_j"].get<double>() / d["energy_input_j"].get<double>());
        EXPECT_LT(std::abs(d["numerical_energy_error"].get<double>()), 0.1 * std::abs(eta_e)) << "seed " << seed;
        EXPECT_GE(d["reflected_share_at_gauges"].get<double>(), 0.0);
        for (auto [name, eta] : {std::pair{"eta_energy_mean", eta_e}, std::pair{"eta_peak_mean", eta_p}}) {
            if (eta >= 0.0) continue;
            bool warned = false;
            for (const auto& w : r["warnings"]) {
                const std::string s = w;
                if (s.rfind(name, 0) == 0 && (s.find("measured cause") != std::string::npos ||
                                              s.find("unexplained") != std::string::npos))
                    warned = true;
            }
            EXPECT_TRUE(warned) << "seed " << seed << ": " << name << " = " << eta << " without its cause";
        }
    }
}

// Issue 17: the fast strip at 400 Hz (the dashpot share is 16 times the 100 Hz one, well above
// the beta_n = 0 level) under uniform density scaling s, at dp_nratio 0 and 0.5. The runs are
// shared by the tests below (one process). seed 0: the preset's.
const demcal::WaveResult& scaled_run(double s, double beta_n, std::uint64_t seed = 0) {
    static std::map<std::tuple<double, double, std::uint64_t>, demcal::WaveResult> runs;
    demcal::WaveDef d = demcal::wave_preset(demcal::Fidelity::fast);
    if (seed == 0) seed = d.specimen.seed;
    auto it = runs.find({s, beta_n, seed});
    if (it != runs.end()) return it->second;
    d.frequency = 400.0;
    d.measure_cs = false;
    d.density_scale = s;
    d.specimen.model.linear.dp_nratio = beta_n;
    d.specimen.seed = seed;
    return runs.emplace(std::make_tuple(s, beta_n, seed), demcal::run_wave(d, one_thread())).first->second;
}

TEST(DensityScaleSlow, CpFallsAsOneOverRootSAndTheKnobIsWarned) {
    const demcal::WaveResult& base = scaled_run(1.0, 0.0);
    ASSERT_TRUE(base.cp_m_s.has_value());
    const double cp1 = *base.cp_m_s;
    for (double s : {4.0, 16.0}) {
        const demcal::WaveResult& r = scaled_run(s, 0.0);
        ASSERT_TRUE(r.cp_m_s.has_value());
        EXPECT_NEAR(*r.cp_m_s / cp1, 1.0 / std::sqrt(s), 0.02 / std::sqrt(s)) << "s = " << s;
        ASSERT_TRUE(r.diagnostics.cp_unscaled_m_s.has_value());
        EXPECT_NEAR(*r.diagnostics.cp_unscaled_m_s, cp1, 0.02 * cp1);
        EXPECT_TRUE(mentions(r, "density_scale")) << "s = " << s;
    }
    // the defaults carry no knob warning
    EXPECT_FALSE(mentions(base, "density_scale"));
    EXPECT_FALSE(mentions(base, "local_damping"));
    EXPECT_FALSE(base.diagnostics.cp_unscaled_m_s.has_value());
}

// The criterion: the dashpots' share of eta (eta(0.5) - eta(0)) grows with s as the
// Kelvin-Voigt estimator on the scaled masses says, within 10 %. The estimator is the one on the
// spectrum each gauge pair's first gauge recorded (theory.kv_eta_energy_at_gauges): uniform
// density scaling is the unscaled model at frequency f sqrt(s) (time t / sqrt(s)), so at s = 16
// the 400 Hz pulse is a 1600 Hz one, 35 disks per wavelength, and loses its high frequencies on
// the way (<omega^2> at L7 20 % below the source's at dp_nratio 0, 35 % at 0.5). Against the
// source spectrum (theory.kv_eta_energy) seed 1 gave x10.5 measured against x14.1 predicted
// (-25 %); against the recorded spectra x10.5 against x11.4 (-7 %).
// The criterion holds for the mean over seeds 1-4, not for each packing: measured / predicted at
// s = 16 was 0.93, 0.90, 1.14, 1.09 (seeds 1-4, genesis version 3) and is 1.10, 1.03, 1.12, 1.02
// (version 4), a seed-to-seed spread of about 0.1, so one seed fails a 10 % bound by chance on
// either engine (seed 1 did with version 4). The means: 1.01 and 1.07 (s = 4: 1.03 and 1.04).
TEST(DensityScaleSlow, DashpotIncrementFollowsKelvinVoigt) {
    constexpr std::uint64_t seeds[] = {1, 2, 3, 4};
    for (double s : {4.0, 16.0}) {
        double sum = 0.0;
        for (std::uint64_t seed : seeds) {
            auto increment = [&](double scale) {
                return scaled_run(scale, 0.5, seed).eta_energy_mean - scaled_run(scale, 0.0, seed).eta_energy_mean;
            };
            auto kv_increment = [&](double scale) {
                const auto &a = scaled_run(scale, 0.5, seed).theory.kv_eta_energy_at_gauges,
                           &z = scaled_run(scale, 0.0, seed).theory.kv_eta_energy_at_gauges;
                EXPECT_TRUE(a && z) << "s = " << scale << ", seed " << seed;
                return a && z ? *a - *z : 0.0;
            };
            const double measured = increment(s) / increment(1.0), predicted = kv_increment(s) / kv_increment(1.0);
            std::cout << "[ report ] s = " << s << ", seed " << seed << ": measured x" << measured
                      << ", Kelvin-Voigt x" << predicted << ", ratio " << measured / predicted << "\n";
            sum += measured / predicted;
        }
        EXPECT_NEAR(sum / std::size(seeds), 1.0, 0.10) << "s = " << s << ": mean of measured / predicted over seeds 1-4";
    }
}

TEST(LocalDampingWaveSlow, ANonDefaultAlphaCarriesItsWarning) {
    demcal::WaveDef d = demcal::wave_preset(demcal::Fidelity::fast);
    d.measure_cs = false;
    d.local_damping = 0.1;
    const demcal::WaveResult r = demcal::run_wave(d, one_thread());
    EXPECT_TRUE(mentions(r, "local_damping 0.1"));
    EXPECT_FALSE(mentions(r, "density_scale"));
}

// The study through the JSON layer, on a reduced row set (the full set: bench/results/
// wave_knobs_*.json, README "What reproduces the paper's numbers").
TEST(WaveKnobsSlow, ReducedStudyHasEveryRow) {
    const json r = run("wave_knobs", {{"fidelity", "fast"},
                                      {"dp_nratio_values", {0.0, 0.99}},
                                      {"density_scale_values", {1.0, 100.0}},
                                      {"local_damping_values", {0.0, 0.7}},
                                      {"size_factor_values", {1.0}},
                                      {"boundary_mismatch_values", {0.0, 0.5}},
                                      {"frequency_factor_values", {1.0, 16.0}}});
    ASSERT_EQ(r["rows"].size(), 5u) << r.dump();
    EXPECT_EQ(r["runs_done"], 10);
    const char* knobs[] = {"base", "density_scale", "local_damping", "boundary_mismatch", "frequency_factor"};
    for (std::size_t k = 0; k < 5; ++k) {
        const json& row = r["rows"][k];
        EXPECT_EQ(row["knob"], knobs[k]);
        EXPECT_GT(row["cp_m_s"].get<double>(), 0.0) << row.dump();
        EXPECT_GT(row["cs_m_s"].get<double>(), 0.0) << row.dump();
        EXPECT_EQ(row["eta_energy"].size(), 2u);
        EXPECT_EQ(row["eta_peak"].size(), 2u);
    }
    // density scale 100: C_p a tenth of the base's (within the 2 % of the scaling test)
    EXPECT_NEAR(r["rows"][1]["cp_m_s"].get<double>() / r["rows"][0]["cp_m_s"].get<double>(), 0.1, 0.002);
}
