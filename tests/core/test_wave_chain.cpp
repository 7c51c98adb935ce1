// The wave scene on a 1D bonded chain against closed forms (physics.md §5.3-§5.4): long-wave
// speed, attenuation from the exact dispersion relation, a lossless chain, the viscous boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/scenes/genesis_scene.h"
#include "core/scenes/scene_wave.h"
#include "core/analysis/wave_analysis.h"

using namespace demcal;

namespace {

// 200 bonded disks of 20 mm (E* = Ebar* = 55 GPa: k = 2 E* t = 1.1e11 N/m, m = 0.785 kg).
WaveDef chain(double beta_n, double frequency) {
    WaveDef d;
    d.geometry = WaveGeometry::chain;
    d.specimen.height = 4.0;
    d.specimen.d_min = d.specimen.d_max = 0.02;
    d.frequency = frequency;
    d.specimen.model.linear.dp_nratio = beta_n;
    d.specimen.model.linear.dp_sratio = 0.0;
    d.gauges = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5};
    return d;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

TEST(WaveChain, SpeedIsTheLongWaveSpeed) {
    const WaveResult r = run_wave(chain(0.0, 2000.0), RunContext{});
    const double k = 2.0 * 55e9, m = 2500.0 * 3.14159265358979 * 1e-4;
    const double c0 = 0.02 * std::sqrt(k / m);  // d sqrt(k/m) = 7485 m/s
    ASSERT_TRUE(r.cp_m_s.has_value());
    EXPECT_NEAR(*r.cp_m_s, c0, 0.01 * c0);
}

TEST(WaveChain, LosslessChainDeliversTheEnergyAndTheBoundaryAbsorbsIt) {
    const WaveResult r = run_wave(chain(0.0, 2000.0), RunContext{});
    const double dt = r.sample_interval_s;
    const double first = energy_integral(r.gauges.front().v_long, dt);
    const double last = energy_integral(r.gauges[6].v_long, dt);
    EXPECT_GE(last / first, 0.99);  // >= 99 % of what passed L1 arrives at L7
    EXPECT_LT(r.diagnostics.reflected_energy_fraction, 0.05);
    EXPECT_NEAR(r.diagnostics.energy_absorbed_j, r.diagnostics.energy_input_j, 0.02 * r.diagnostics.energy_input_j);
    EXPECT_LT(r.diagnostics.energy_ledger_residual, 1e-3);
}

class WaveChainDamped : public ::testing::TestWithParam<double> {};

TEST_P(WaveChainDamped, AttenuationFollowsTheExactDispersionRelation) {
    // beta_n = 0.5 at two frequencies (Omega = omega/omega_0 about 0.03 and 0.08 at f): the
    // spectrum-weighted prediction from alpha = -Im q (physics.md §5.4), per gauge pair.
    const WaveResult r = run_wave(chain(0.5, GetParam()), RunContext{});
    ASSERT_EQ(r.eta_energy_pairs.size(), r.theory.chain_eta_energy_pairs.size());
    const double simulated = sum(r.eta_energy_pairs), exact = sum(r.theory.chain_eta_energy_pairs);
    EXPECT_GT(simulated, 0.0);
    EXPECT_NEAR(simulated, exact, 0.05 * exact) << "f = " << GetParam();
    // the energy ledger: the dashpots took what the boundary did not
    const WaveDiagnostics& g = r.diagnostics;
    EXPECT_GT(g.energy_dashpot_j, 0.0);
    EXPECT_LT(g.energy_ledger_residual, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Frequencies, WaveChainDamped, ::testing::Values(2000.0, 5000.0));

TEST(WaveChain, MoreDampingAttenuatesMore) {
    double previous = -1.0;
    for (double b : {0.0, 0.25, 0.5, 1.0}) {
        const WaveResult r = run_wave(chain(b, 5000.0), RunContext{});
        EXPECT_GT(r.eta_energy_mean, previous) << "beta " << b;
        previous = r.eta_energy_mean;
    }
}

TEST(WaveChain, PulseAboveTheCutOffWarns) {
    WaveDef d = chain(0.0, 150000.0);  // f_cut = omega_0 / pi = 119 kHz
    d.specimen.height = 1.0;
    d.gauges = {0.2, 0.4, 0.6, 0.8};
    const WaveResult r = run_wave(d, RunContext{});
    bool warned = false;
    for (const auto& w : r.warnings) warned = warned || w.find("cut-off") != std::string::npos;
    EXPECT_TRUE(warned);
    for (double e : r.eta_energy_pairs) EXPECT_TRUE(std::isfinite(e));
}

TEST(WaveChain, OverdampedRegimeIsFlagged) {
    const WaveResult r = run_wave(chain(1.5, 2000.0), RunContext{});
    bool warned = false;
    for (const auto& w : r.warnings) warned = warned || w.find("overdamped") != std::string::npos;
    EXPECT_TRUE(warned);
    EXPECT_TRUE(std::isfinite(r.eta_energy_mean));
}

TEST(WaveInput, RejectsLocalDampingBadFrequencyAndGaugesOutside) {
    auto field_of = [](WaveDef d) {
        try {
            validate(d);
        } catch (const InputError& e) {
            return e.field();
        }
        return std::string("<accepted>");
    };
    WaveDef d = chain(0.1, 100.0);
    EXPECT_EQ(field_of(d), "<accepted>");
    WaveDef a = d;
    a.local_damping = 0.7;  // allowed since issue 17 (warned); out of [0, 1) is not
    EXPECT_EQ(field_of(a), "<accepted>");
    a.local_damping = 1.0;
    EXPECT_EQ(field_of(a), "/local_damping");
    WaveDef s = d;
    s.density_scale = 0.0;
    EXPECT_EQ(field_of(s), "/density_scale");
    WaveDef b = d;
    b.frequency = 0.0;
    EXPECT_EQ(field_of(b), "/frequency");
    WaveDef c = d;
    c.gauges = {1.0, 9.0};
    EXPECT_EQ(field_of(c), "/gauges/1");
    WaveDef e = d;
    e.density_scaling = true;
    EXPECT_EQ(field_of(e), "/density_scaling");
}

TEST(WavePresets, PaperIsTheBlockAtAParticleSizeThisMachineRuns) {
    // The paper's set-up literally (8 m x 6 m block, free sides, 100 Hz, 0.01 m/s, L1..L7 by
    // default) at D 60-100 mm: a few thousand disks, not the 31 000 of D 30-50 mm.
    const WaveDef p = wave_preset(Fidelity::paper);
    EXPECT_EQ(p.geometry, WaveGeometry::block);
    EXPECT_DOUBLE_EQ(p.specimen.height, 8.0);
    EXPECT_DOUBLE_EQ(p.specimen.width, 6.0);
    EXPECT_DOUBLE_EQ(p.frequency, 100.0);
    EXPECT_DOUBLE_EQ(p.amplitude, 0.01);
    EXPECT_TRUE(p.gauges.empty());
    EXPECT_EQ(p.transverse_gauges, 6);
    EXPECT_NO_THROW(validate(p));
    const SpecimenDef sd = wave_specimen(p);
    EXPECT_FALSE(sd.periodic_x);
    EXPECT_TRUE(wave_specimen(wave_preset(Fidelity::standard)).periodic_x);
    const std::size_t n = estimate_particle_count(sd);
    EXPECT_GT(n, 5000u);
    EXPECT_LT(n, 12000u);
    // 100 Hz must stay far above the 20-disks-per-wavelength rule (physics.md 5.3) at C ~ 6 km/s.
    EXPECT_GT(6000.0 / p.frequency / p.specimen.d_max, 20.0 * 20.0);

    const WaveDef s = wave_preset(Fidelity::standard);
    EXPECT_EQ(s.geometry, WaveGeometry::strip);
    EXPECT_LT(s.specimen.d_max, p.specimen.d_max);
    EXPECT_EQ(wave_preset(Fidelity::fast).geometry, WaveGeometry::strip);
}
