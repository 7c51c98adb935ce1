// The wave test's analysis and diagnostics on synthetic records whose answers are known: pulses
// delayed by x / C and scaled by exp(-alpha x) at the L gauges, ledgers with a known balance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/analysis/attenuation_theory.h"
#include "core/analysis/wave_diagnostics.h"

namespace demcal {
namespace {

constexpr double f_pulse = 100.0;  // [Hz]
constexpr double v0 = 0.01;        // [m/s]
constexpr double c_true = 6000.0;  // [m/s]
constexpr double dt = 2e-6;        // [s] sample interval

std::vector<double> pulse_at(double delay, double scale, int n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = scale * pulse_velocity(i * dt - delay, f_pulse, v0);
    return v;
}

// A resolved 8 m strip: gauges at 1..7 m, amplitude decaying as exp(-alpha x), a balanced ledger.
// prefix + n by appending (GCC 12 warns falsely on operator+ with a literal here)
std::string label(const char* prefix, int n) {
    std::string s(prefix);
    s += std::to_string(n);
    return s;
}

WaveDef strip_def() {
    WaveDef d = wave_preset(Fidelity::fast);
    d.frequency = f_pulse;
    d.amplitude = v0;
    return d;
}

WaveRecord synthetic_record(double alpha, int transverse = 0) {
    WaveRecord r;
    const int n = 8000;  // 16 ms
    for (int k = 1; k <= 7; ++k) {
        GaugeHistory g;
        g.name = label("L", k);
        g.position = k;
        g.v_long = pulse_at(k / c_true, std::exp(-alpha * k), n);
        g.v_trans.assign(g.v_long.size(), 0.0);
        r.gauges.push_back(g);
    }
    r.l_gauges = 7;
    for (int k = 1; k <= transverse; ++k) {
        GaugeHistory g;
        g.name = label("S", k);
        g.position = 4.0;
        g.v_long = pulse_at(4.0 / c_true, std::exp(-alpha * 4.0), n);
        g.v_trans.assign(g.v_long.size(), 0.0);
        r.gauges.push_back(g);
    }
    r.sample_interval_s = dt;
    r.c_estimate_m_s = 6500.0;
    r.boundary_cp_m_s = c_true;
    r.bulk_density = 2100.0;
    r.width_m = 0.6;
    r.kn_mean = 1.1e11;
    r.ks_mean = 1.1e11;
    r.mass_mean = 12.0;
    r.cn_mean = 0.0;
    r.ledger_start.boundary_work = 0.0;
    r.ledger_end.boundary_work = 3.0;   // 3 J in
    r.ledger_end.absorbed = 2.9;        // 2.9 J out at the far end
    r.ledger_end.kinetic = 0.1;         // 0.1 J still in the model: balance exact
    return r;
}

WaveResult analysed(const WaveDef& d, WaveRecord& rec) {
    WaveResult res;
    analyse_arrivals(d, rec, res);
    analyse_attenuation(d, rec, res);
    res.theory = theory(d, rec, res.cp_m_s.value_or(rec.c_estimate_m_s));
    diagnose(d, rec, res);
    return res;
}

bool has_warning(const WaveResult& r, const std::string& part) {
    for (const auto& w : r.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

TEST(WaveDiagnostics, AnalyseRecoversSpeedAndAttenuation) {
    const WaveDef d = strip_def();
    const double alpha = 2e-3;  // [1/m]
    WaveRecord rec = synthetic_record(alpha);
    const WaveResult r = analysed(d, rec);
    ASSERT_TRUE(r.cp_m_s.has_value());
    // arrival picks are linear interpolations within one sample of 2 us over ~1 ms of travel
    EXPECT_NEAR(*r.cp_m_s, c_true, 0.01 * c_true);
    ASSERT_EQ(r.eta_energy_pairs.size(), 6u);
    const double expected = 1.0 - std::exp(-2.0 * alpha * 1.0);
    for (double e : r.eta_energy_pairs) EXPECT_NEAR(e, expected, 1e-3 * expected);
    for (double e : r.eta_peak_pairs) EXPECT_NEAR(e, expected, 1e-3 * expected);
    EXPECT_NEAR(r.alpha_per_m, alpha, 1e-3 * alpha);
    EXPECT_DOUBLE_EQ(r.mean_spacing_m, 1.0);
}

TEST(WaveDiagnostics, EnergyBalanceAndReflectedShareFromTheLedger) {
    const WaveDef d = strip_def();
    WaveRecord rec = synthetic_record(1e-3);
    const WaveResult r = analysed(d, rec);
    EXPECT_DOUBLE_EQ(r.diagnostics.energy_input_j, 3.0);
    EXPECT_DOUBLE_EQ(r.diagnostics.energy_absorbed_j, 2.9);
    EXPECT_NEAR(r.diagnostics.reflected_energy_fraction, 0.1 / 3.0, 1e-12);
    EXPECT_NEAR(r.diagnostics.energy_ledger_residual, 0.0, 1e-12);
}

// A specimen's settling books ~1e8 J of local damping before the pulse (measured on the fast
// strip: 1.67e8 J); the run's few nJ of integrator error must survive it, not round to 0.
TEST(WaveDiagnostics, NumericalErrorSurvivesTheSettlingsLargeLedgerTerms) {
    const WaveDef d = strip_def();
    WaveRecord rec = synthetic_record(1e-3);
    rec.ledger_start.local_damping = rec.ledger_end.local_damping = 1.6714062831237596e8;
    rec.ledger_start.strain_linear = 1.55;  // the prestressed model's own strain energy
    rec.ledger_end.strain_linear = 1.55;
    rec.ledger_end.absorbed = 2.88;         // 2.88 J out at the far end, 0.02 J to friction
    rec.ledger_end.slip = 0.02;
    rec.ledger_end.kinetic = 0.1 + 3e-9;    // 3 nJ more than the input leaves: created
    const WaveResult r = analysed(d, rec);
    EXPECT_NEAR(r.diagnostics.numerical_energy_error, 1e-9, 1e-15);
    EXPECT_NEAR(r.diagnostics.energy_ledger_residual, 1e-9, 1e-15);
    EXPECT_NEAR(r.diagnostics.energy_slip_j, 0.02, 1e-15);
    EXPECT_NEAR(r.diagnostics.reflected_energy_fraction, (0.1 + 3e-9) / 3.0, 1e-15);
}

TEST(WaveDiagnostics, WarnsOfALongWavelengthAMismatchedBoundaryAndMotionBeforeThePulse) {
    const WaveDef d = strip_def();
    WaveRecord rec = synthetic_record(1e-3);
    rec.boundary_cp_m_s = 1.5 * c_true;              // ((1.5 - 1) / 2.5)^2 = 4 % reflects
    for (auto& g : rec.gauges) g.v_long.front() = 0.05 * v0;  // already moving
    const WaveResult r = analysed(d, rec);
    EXPECT_NEAR(r.diagnostics.impedance_mismatch_energy, 0.04, 2e-3);
    EXPECT_TRUE(has_warning(r, "differs from the measured C_p"));
    EXPECT_TRUE(has_warning(r, "not at rest"));
    // 100 Hz at 6 km/s is 60 m, 7.5 model lengths
    EXPECT_NEAR(r.diagnostics.wavelength_over_length, 7.5, 0.1);
    EXPECT_TRUE(has_warning(r, "loaded almost as one body"));
}

TEST(WaveDiagnostics, AResolvedShortWaveRunCarriesNoWarning) {
    WaveDef d = strip_def();
    d.specimen.height = 200.0;  // the 60 m wavelength is 0.3 model lengths (the gauges stay at 1..7 m)
    WaveRecord rec = synthetic_record(1e-3);
    const WaveResult r = analysed(d, rec);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(WaveDiagnostics, NoArrivalIsAWarningNotANumber) {
    const WaveDef d = strip_def();
    WaveRecord rec = synthetic_record(1e-3);
    for (auto& g : rec.gauges) std::fill(g.v_long.begin(), g.v_long.end(), 0.0);
    const WaveResult r = analysed(d, rec);
    EXPECT_FALSE(r.cp_m_s.has_value());
    EXPECT_TRUE(has_warning(r, "no wave arrival"));
}

}  // namespace
}  // namespace demcal
