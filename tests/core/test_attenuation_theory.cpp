// Kelvin–Voigt estimator, exact chain dispersion, pulse spectrum and damped timestep factor
// against closed forms and the numeric checks of physics.md §5.1, §5.3, §5.4 and §7.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/analysis/attenuation_theory.h"

namespace demcal {
namespace {

constexpr double pi = std::numbers::pi;

// ---- Kelvin–Voigt -------------------------------------------------------------------------------

TEST(KelvinVoigt, RetardationTimeAndInverse) {
    // tau = 2 beta sqrt(m_c/k): m_c = 4 kg, k = 1e4 N/m, beta = 0.5 -> tau = sqrt(4e-4) = 0.02 s.
    EXPECT_NEAR(kv_retardation_time(0.5, 4.0, 1e4), 0.02, 1e-15);
    EXPECT_NEAR(beta_from_tau(0.02, 4.0, 1e4), 0.5, 1e-14);
    EXPECT_NEAR(kv_q_inverse(100.0, 0.02), 2.0, 1e-15);
}

TEST(KelvinVoigt, ForwardAndInverseEstimatorRoundTrip) {
    // alpha = omega^2 tau / (2C); eta = 1 - exp(-2 alpha dx); tau_from_eta inverts both.
    const double omega = 2.0 * pi * 100.0;  // [rad/s]
    const double c = 5400.0;                // [m/s]
    const double dx = 1.0;                  // [m]
    const double tau = 3e-7;                // [s]
    const double alpha = kv_alpha(omega, tau, c);
    EXPECT_NEAR(alpha, omega * omega * tau / (2.0 * c), 1e-18);
    const double eta = eta_from_alpha(alpha, dx);
    EXPECT_NEAR(eta, 1.0 - std::exp(-2.0 * alpha * dx), 1e-16);
    // Relative 1e-12: expm1/log1p keep full precision even though eta ~ 1e-3.
    EXPECT_NEAR(tau_from_eta(eta, c, omega, dx), tau, 1e-12 * tau);
    EXPECT_TRUE(std::isnan(tau_from_eta(1.0, c, omega, dx)));
    EXPECT_TRUE(std::isnan(tau_from_eta(-0.1, c, omega, dx)));
}

TEST(KelvinVoigt, PaperWorkedCheckFromPhysicsMd) {
    // physics.md §5.4: E* = 55 GPa, rho_b = 2976, C = 5400 m/s, f = 100 Hz, dx = 1 m, beta_n =
    // 0.99, equal disks (k = E* t, m_c = rho_b pi R^2 t / 2): 0.042 % energy loss per metre at R =
    // 1 cm and 0.42 % at R = 10 cm. Quoted to 2 significant figures -> 2.5 % relative tolerance.
    const double omega = 2.0 * pi * 100.0;
    for (const auto& [radius, eta_expected] :
         {std::pair{0.01, 0.042e-2}, std::pair{0.1, 0.42e-2}}) {
        const double m_c = 0.5 * 2976.0 * pi * radius * radius;
        const double tau = kv_retardation_time(0.99, m_c, 55e9);
        const double eta = eta_from_alpha(kv_alpha(omega, tau, 5400.0), 1.0);
        EXPECT_NEAR(eta, eta_expected, 0.025 * eta_expected) << "R = " << radius;
    }
}

// ---- Chain --------------------------------------------------------------------------------------

TEST(Chain, NumericCheckOfPhysicsMd) {
    // physics.md §5.4: beta = 1, Omega = 0.1 gives alpha d = 0.00977 (the long-wave limit gives
    // 0.0100). 3 significant figures quoted -> +-5e-6.
    const double d = 0.02;
    const double omega0 = 1000.0;
    EXPECT_NEAR(chain_alpha(0.1 * omega0, omega0, 1.0, d) * d, 0.00977, 5e-6);
}

TEST(Chain, LongWaveLimitWithNextOrderTerm) {
    // Expanding q d = 2 asin(s), s = Omega / (2 sqrt(1 + 2i beta Omega)), with
    // asin s = s + s^3/6 + ... and (1 + i e)^(-1/2) = 1 - i e/2 - 3e^2/8 + 5i e^3/16 + ...:
    //   alpha d = beta Omega^2 [1 + Omega^2 (1/8 - 5 beta^2 / 2)] + O(Omega^6),
    //   Re q d  = Omega [1 + Omega^2 (1/24 - 3 beta^2 / 2)] + O(Omega^5).
    // At Omega = 0.01 the neglected relative term of alpha is O(Omega^4) = 1e-8 times a
    // coefficient of order 1-10 (tolerance 1e-7 relative); that of Re q d is ~4.1 beta^4 Omega^5
    // (the (1 + ie)^(-1/2) term e^4 * 35/128 dominates): tolerance 5 Omega^5 for beta <= 1.
    const double d = 0.5;
    const double omega0 = 200.0;
    const double big = 0.01;
    for (double beta : {0.05, 0.3, 1.0}) {
        const double alpha_d = chain_alpha(big * omega0, omega0, beta, d) * d;
        const double expected = beta * big * big * (1.0 + big * big * (0.125 - 2.5 * beta * beta));
        EXPECT_NEAR(alpha_d, expected, 1e-7 * expected) << "beta " << beta;
        // KV form: alpha = omega^2 tau / (2 C0) with tau = 2 beta / omega0, C0 = omega0 d; the
        // two differ by the O(Omega^2) bracket above, at most 2.5e-4 relative here.
        const double kv = kv_alpha(big * omega0, 2.0 * beta / omega0, omega0 * d) * d;
        EXPECT_NEAR(alpha_d, kv, 3e-4 * kv) << "KV limit, beta " << beta;
        const double re_qd = chain_wavenumber(big * omega0, omega0, beta, d).real() * d;
        EXPECT_NEAR(re_qd, big * (1.0 + big * big * (1.0 / 24.0 - 1.5 * beta * beta)),
                    5.0 * std::pow(big, 5))
            << "beta " << beta;
    }
    EXPECT_NEAR(chain_phase_speed(0.0, omega0, 0.3, d), omega0 * d, 1e-12);
    EXPECT_NEAR(chain_phase_speed(1e-4 * omega0, omega0, 0.3, d), omega0 * d, 1e-6 * omega0 * d);
}

TEST(Chain, UndampedDispersionAndCutOff) {
    // beta = 0: omega = 2 omega0 sin(q d / 2) exactly, no attenuation below the cut-off, and
    // c / C0 = sin(qd/2) / (qd/2) with qd = 2 pi d / lambda, checked to rounding. physics.md §5.3
    // quotes 0.936 (5d), 0.975 (8d), 0.984 (10d), 0.996 (20d); the exact values are 0.93549,
    // 0.97450, 0.98363, 0.99589, so its 5d and 8d entries are rounded up: +-1e-3 for those.
    const double d = 1.0;
    const double omega0 = 1.0;
    const struct {
        double wavelengths, ratio;
    } cases[] = {{5.0, 0.936}, {8.0, 0.975}, {10.0, 0.984}, {20.0, 0.996}};
    for (const auto& c : cases) {
        const double qd = 2.0 * pi / c.wavelengths;
        const double omega = 2.0 * omega0 * std::sin(qd / 2.0);
        EXPECT_EQ(chain_alpha(omega, omega0, 0.0, d), 0.0);
        EXPECT_NEAR(chain_wavenumber(omega, omega0, 0.0, d).real() * d, qd, 1e-13);
        const double ratio = chain_phase_speed(omega, omega0, 0.0, d) / (omega0 * d);
        EXPECT_NEAR(ratio, std::sin(qd / 2.0) / (qd / 2.0), 1e-13);
        EXPECT_NEAR(ratio, c.ratio, 1e-3) << "lambda = " << c.wavelengths << " d";
    }
    // Above the cut-off Omega = 2 the wave is evanescent and decays along +x:
    // q d = pi + 2i acosh(Omega/2) with Im < 0 (the sign convention of the header).
    const auto q = chain_wavenumber(3.0 * omega0, omega0, 0.0, d);
    EXPECT_NEAR(q.real() * d, pi, 1e-12);
    EXPECT_NEAR(chain_alpha(3.0 * omega0, omega0, 0.0, d) * d, 2.0 * std::acosh(1.5), 1e-12);
}

TEST(Chain, DampedWavesDecayAlongPlusXAtEveryFrequency) {
    for (double beta : {0.01, 0.5, 2.0}) {
        for (double big : {0.01, 0.5, 1.0, 1.99, 2.0, 2.5, 10.0}) {
            const auto q = chain_wavenumber(big, 1.0, beta, 1.0);
            EXPECT_GT(-q.imag(), 0.0) << beta << " " << big;
            EXPECT_GT(q.real(), 0.0) << beta << " " << big;
            // q satisfies the dispersion relation sin^2(qd/2) (1 + 2i beta Omega) = Omega^2 / 4.
            const auto sn = std::sin(0.5 * q);
            const auto lhs = sn * sn * std::complex<double>(1.0, 2.0 * beta * big);
            EXPECT_NEAR(lhs.real(), big * big / 4.0, 1e-12 * (1.0 + big * big));
            EXPECT_NEAR(lhs.imag(), 0.0, 1e-12 * (1.0 + big * big));
        }
    }
    EXPECT_TRUE(std::isnan(chain_alpha(1.0, 0.0, 0.1, 1.0)));
    EXPECT_TRUE(std::isnan(chain_alpha(1.0, 1.0, -0.1, 1.0)));
}

// ---- Pulse --------------------------------------------------------------------------------------

TEST(Pulse, VelocityShape) {
    const double f = 100.0;
    EXPECT_EQ(pulse_velocity(-1e-6, f, 0.01), 0.0);
    EXPECT_NEAR(pulse_velocity(0.0, f, 0.01), 0.0, 1e-18);
    EXPECT_NEAR(pulse_velocity(0.005, f, 0.01), 0.01, 1e-17);    // peak V0 at t0/2
    EXPECT_NEAR(pulse_velocity(0.0025, f, 0.01), 0.005, 1e-17);  // V0/2 at t0/4
    EXPECT_EQ(pulse_velocity(0.0101, f, 0.01), 0.0);
}

TEST(Pulse, SpectrumClosedFormValues) {
    const double f = 100.0;
    // |V(omega)| / |V(0)| = pi^2 sin x / (x (pi^2 - x^2)), x = omega/(2f): 1 at 0, 1/2 at
    // omega = 2 pi f (x = pi, the removable singularity), 0 at x = 2 pi, 3 pi, ...
    EXPECT_NEAR(pulse_spectrum_shape(0.0, f), 1.0, 1e-15);
    EXPECT_NEAR(pulse_spectrum_shape(2.0 * pi * f, f), 0.25, 1e-9);
    EXPECT_NEAR(pulse_spectrum_shape(2.0 * pi * f * (1.0 + 1e-7), f), 0.25, 1e-6);
    EXPECT_NEAR(pulse_spectrum_shape(4.0 * pi * f, f), 0.0, 1e-30);
    // Both evaluation branches agree where they meet (x = 0.5 and x = pi +- 0.5).
    for (double x : {0.5, pi - 0.5, pi + 0.5}) {
        const double lo = pulse_spectrum_shape(2.0 * f * (x - 1e-12), f);
        const double hi = pulse_spectrum_shape(2.0 * f * (x + 1e-12), f);
        EXPECT_NEAR(lo, hi, 1e-10);
    }
}

TEST(Pulse, EnergyFractionBelowCutOff) {
    const double f = 100.0;
    // Reference values computed independently (composite Simpson on the sinc-sum spectrum,
    // 20000 intervals, in Python): 0.498611 at 40 Hz, 0.879383 at 90 Hz, 0.900030 at 95 Hz,
    // 0.989397 at 140 Hz. Tolerance 1e-5 covers that reference's own quadrature error.
    EXPECT_NEAR(pulse_energy_fraction_below(40.0, f), 0.498611, 1e-5);
    EXPECT_NEAR(pulse_energy_fraction_below(90.0, f), 0.879383, 1e-5);
    EXPECT_NEAR(pulse_energy_fraction_below(95.0, f), 0.900030, 1e-5);
    EXPECT_NEAR(pulse_energy_fraction_below(140.0, f), 0.989397, 1e-5);
    // physics.md §5.1 at its own precision: "50 % below ~40 Hz" (to 0.5 %), "90 % below ~90 Hz"
    // (true 90 % point 95 Hz; 88 % at 90 Hz, so +-2.5 %), "99 % below ~140 Hz" (to 0.5 %).
    EXPECT_NEAR(pulse_energy_fraction_below(40.0, f), 0.50, 0.005);
    EXPECT_NEAR(pulse_energy_fraction_below(90.0, f), 0.90, 0.025);
    EXPECT_NEAR(pulse_energy_fraction_below(140.0, f), 0.99, 0.005);
    // Parseval: the whole spectrum holds all the energy (int_0^inf shape dx = 3 pi / 4).
    EXPECT_NEAR(pulse_energy_fraction_below(1e6, f), 1.0, 1e-10);
    EXPECT_EQ(pulse_energy_fraction_below(0.0, f), 0.0);
    // Scale invariance: only f_cut / f matters.
    EXPECT_NEAR(pulse_energy_fraction_below(400.0, 1000.0), pulse_energy_fraction_below(40.0, f),
                1e-14);
}

TEST(Pulse, PredictedEtaForConstantAlphaIsThePlaneWaveValue) {
    // A frequency-independent alpha scales every component alike: eta = 1 - exp(-2 alpha dx),
    // to rounding (numerator and denominator share one quadrature grid).
    const auto alpha = [](double) { return 0.05; };
    EXPECT_NEAR(predicted_eta_pulse(alpha, 100.0, 2.0), 1.0 - std::exp(-0.2), 1e-14);
    EXPECT_NEAR(predicted_eta_pulse([](double) { return 0.0; }, 100.0, 2.0), 0.0, 1e-15);
}

TEST(Pulse, PredictedEtaForKelvinVoigtMatchesSpectralMoments) {
    // alpha = omega^2 tau/(2C) gives 2 alpha dx = b omega^2, b = tau dx / C, and
    //   eta = b <omega^2> - b^2 <omega^4> / 2 + R,
    // with the spectral moments from Parseval: <omega^2> = int v'^2 / int v^2 = (4/3) pi^2 f^2,
    // <omega^4> = int v''^2 / int v^2 = (16/3) pi^4 f^4. <omega^6> diverges (|V|^2 ~ omega^-6), so
    // the remainder is R ~ 9.8 (b (2f)^2)^(5/2): 3.1e-7 for b (2f)^2 = 1e-3. Tolerance 1e-6.
    const double f = 100.0;
    const double c = 5400.0;
    const double dx = 1.0;
    const double b = 1e-3 / (4.0 * f * f);
    const double tau = b * c / dx;
    const double eta = predicted_eta_pulse([&](double w) { return kv_alpha(w, tau, c); }, f, dx);
    const double m2 = 4.0 / 3.0 * pi * pi * f * f;
    const double m4 = 16.0 / 3.0 * std::pow(pi * f, 4);
    EXPECT_NEAR(eta, b * m2 - 0.5 * b * b * m4, 1e-6);
    EXPECT_GT(eta, b * m2 - 0.5 * b * b * m4);  // R > 0
}

TEST(Pulse, PredictedEtaOfTheChainApproachesKelvinVoigtForResolvedPulses) {
    // A chain with f_max = omega0/pi far above the pulse band: the exact chain alpha and its KV
    // limit must give the same eta; they differ by O(Omega^2) ~ (2 pi 100 / 1e5)^2 ~ 4e-5
    // relative over the band holding the energy, so 1e-3 relative is safe.
    const double omega0 = 1e5;
    const double d = 0.05;
    const double beta = 0.5;
    const double eta_chain =
        predicted_eta_pulse([&](double w) { return chain_alpha(w, omega0, beta, d); }, 100.0, 10.0);
    const double eta_kv = predicted_eta_pulse(
        [&](double w) { return kv_alpha(w, 2.0 * beta / omega0, omega0 * d); }, 100.0, 10.0);
    EXPECT_GT(eta_chain, 0.0);
    EXPECT_NEAR(eta_chain, eta_kv, 1e-3 * eta_kv);
    EXPECT_TRUE(std::isnan(predicted_eta_pulse([](double) { return std::nan(""); }, 100.0, 1.0)));
}

// A sampled 1 - cos pulse of frequency f_rec [Hz] (v0 = 1), 2000 samples per pulse length, padded
// with as many zeros (the quiet tail a gauge records after the pulse has passed).
std::vector<double> sampled_pulse(double f_rec, double dt) {
    std::vector<double> v;
    for (double t = 0.0; t < 2.0 / f_rec; t += dt) v.push_back(pulse_velocity(t, f_rec, 1.0));
    return v;
}

TEST(Pulse, PredictedEtaOnARecordedPulseReadsItsSpectrum) {
    // The recorded pulse's DTFT is the continuous spectrum to O((f dt)^2) ~ 1e-7; the midpoint
    // grid (300 points up to 8 f, ~37 per f across lobes 2 f wide) and the truncation at 8 f
    // (< 1e-6 of the energy) keep the ratio within 1e-3 relative of the quadrature of
    // predicted_eta_pulse, which is exact to 1e-6 (test above).
    const double f = 100.0, c = 5400.0, dx = 1.0, tau = 2e-4;
    const auto kv = [&](double w) { return kv_alpha(w, tau, c); };
    const double top = 2.0 * pi * 8.0 * f;
    const double dt = 1.0 / (2000.0 * f);
    const double at_source = predicted_eta_pulse(kv, f, dx);
    EXPECT_NEAR(predicted_eta_recorded(kv, sampled_pulse(f, dt), dt, dx, top), at_source, 1e-3 * at_source);
    // A pulse that has lost its high frequencies on the way (here: one twice as long) loses a
    // quarter as much to a loss ~ omega^2, and the recorded spectrum says so.
    const double longer = predicted_eta_recorded(kv, sampled_pulse(0.5 * f, dt), dt, dx, top);
    EXPECT_NEAR(longer, predicted_eta_pulse(kv, 0.5 * f, dx), 1e-3 * longer);
    EXPECT_NEAR(longer / at_source, 0.25, 0.01);
    // a frequency-independent loss scales every component alike
    EXPECT_NEAR(predicted_eta_recorded([](double) { return 0.05; }, sampled_pulse(f, dt), dt, 2.0, top),
                1.0 - std::exp(-0.2), 1e-14);
    EXPECT_TRUE(std::isnan(predicted_eta_recorded(kv, std::vector<double>(100, 0.0), dt, dx, top)));
    EXPECT_TRUE(std::isnan(predicted_eta_recorded(kv, {}, dt, dx, top)));
}

// ---- Timestep -----------------------------------------------------------------------------------


}  // namespace
}  // namespace demcal
