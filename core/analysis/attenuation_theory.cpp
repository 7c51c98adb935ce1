// Kelvin–Voigt estimator, exact chain dispersion, pulse spectrum; see attenuation_theory.h.
#include "core/analysis/attenuation_theory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace demcal {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double pi = std::numbers::pi;

// 8-point Gauss–Legendre rule on [-1, 1] (nodes come in +/- pairs).
constexpr std::array<double, 4> gl_nodes = {0.1834346424956498, 0.5255324099163290,
                                            0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> gl_weights = {0.3626837833783620, 0.3137066458778873,
                                              0.2223810344533745, 0.1012285362903763};

// Panel width and upper limit of the frequency quadrature, in x = omega / (2f) (see the header).
constexpr double panel_width = pi / 4.0;
constexpr int panel_count = 256;  // 256 * pi/4 = 64 pi

// sin(y)/y, with its Taylor series near 0 where the quotient loses digits.
double sinc(double y) {
    if (std::abs(y) < 1e-4) return 1.0 - y * y / 6.0;
    return std::sin(y) / y;
}

// |V(x)| / |V(0)| with x = omega / (2f). The sinc sum is used near x = 0 and x = pi (removable
// singularities of the closed form); elsewhere the closed form avoids the sum's cancellation
// between terms of order 1/x that leaves a result of order 1/x^3.
double spectrum_amplitude(double x) {
    x = std::abs(x);
    if (x < 0.5 || std::abs(x - pi) < 0.5) {
        return sinc(x) + 0.5 * sinc(x - pi) + 0.5 * sinc(x + pi);
    }
    return pi * pi * std::sin(x) / (x * (pi * pi - x * x));
}

double spectrum_shape_x(double x) {
    const double a = spectrum_amplitude(x);
    return a * a;
}

// Integral of g over [a, b] by one 8-point Gauss–Legendre panel.
template <typename G>
double gauss_panel(const G& g, double a, double b) {
    const double half = 0.5 * (b - a);
    const double mid = 0.5 * (a + b);
    double sum = 0.0;
    for (std::size_t i = 0; i < gl_nodes.size(); ++i) {
        sum += gl_weights[i] * (g(mid - half * gl_nodes[i]) + g(mid + half * gl_nodes[i]));
    }
    return half * sum;
}

}  // namespace

// ---- Kelvin–Voigt -------------------------------------------------------------------------------

double kv_retardation_time(double beta, double contact_mass, double k) {
    return 2.0 * beta * std::sqrt(contact_mass / k);
}

double kv_alpha(double omega, double tau, double c) { return omega * omega * tau / (2.0 * c); }

double kv_q_inverse(double omega, double tau) { return omega * tau; }

double eta_from_alpha(double alpha, double dx) {
    return -std::expm1(-2.0 * alpha * dx);  // = 1 - exp(-2 alpha dx), accurate for small loss
}

double tau_from_eta(double eta, double c, double omega, double dx) {
    if (!(eta >= 0.0 && eta < 1.0) || !(c > 0.0) || !(omega > 0.0) || !(dx > 0.0)) {
        return nan_value;
    }
    return -c * std::log1p(-eta) / (omega * omega * dx);
}

double beta_from_tau(double tau, double contact_mass, double k) {
    return tau / (2.0 * std::sqrt(contact_mass / k));
}

// ---- Chain --------------------------------------------------------------------------------------

std::complex<double> chain_wavenumber(double omega, double omega0, double beta_chain, double d) {
    if (!(omega0 > 0.0) || !(beta_chain >= 0.0) || !(d > 0.0) || !std::isfinite(omega)) {
        return {nan_value, nan_value};
    }
    const double big_omega = std::abs(omega) / omega0;
    const std::complex<double> one_plus(1.0, 2.0 * beta_chain * big_omega);
    std::complex<double> s = big_omega / (2.0 * std::sqrt(one_plus));
    // beta = 0: the division leaves an imaginary part of +-0; force -0, the beta -> 0+ side of
    // asin's branch cut (see the header), so the evanescent wave above cut-off decays along +x.
    if (s.imag() == 0.0) s = {s.real(), -0.0};
    return 2.0 * std::asin(s) / d;
}

double chain_alpha(double omega, double omega0, double beta_chain, double d) {
    return -chain_wavenumber(omega, omega0, beta_chain, d).imag();
}

double chain_phase_speed(double omega, double omega0, double beta_chain, double d) {
    const std::complex<double> q = chain_wavenumber(omega, omega0, beta_chain, d);
    if (std::isnan(q.real())) return nan_value;
    if (omega == 0.0) return omega0 * d;
    return std::abs(omega) / q.real();
}

// ---- Pulse --------------------------------------------------------------------------------------

double pulse_velocity(double t, double f, double v0) {
    if (t < 0.0 || t > 1.0 / f) return 0.0;
    return v0 * 0.5 * (1.0 - std::cos(2.0 * pi * f * t));
}

double pulse_spectrum_shape(double omega, double f) {
    if (!(f > 0.0)) return nan_value;
    return spectrum_shape_x(omega / (2.0 * f));
}

double pulse_energy_fraction_below(double f_cut, double f) {
    if (!(f > 0.0) || std::isnan(f_cut)) return nan_value;
    if (f_cut <= 0.0) return 0.0;
    // x_cut = omega_cut / (2f) = pi f_cut / f. Beyond 1024 pi the remaining energy is < 1e-17.
    const double x_cut = std::min(pi * f_cut / f, 1024.0 * pi);
    const int panels = static_cast<int>(std::ceil(x_cut / panel_width));
    const double h = x_cut / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        sum += gauss_panel(spectrum_shape_x, p * h, (p + 1) * h);
    }
    // Parseval: int_0^inf shape(x) dx = 3 pi / 4 exactly (header).
    return std::min(1.0, sum / (0.75 * pi));
}

double predicted_eta_pulse(const std::function<double(double omega)>& alpha_of_omega,
                           double f_pulse, double dx) {
    if (!(f_pulse > 0.0) || !std::isfinite(dx)) return nan_value;
    // The denominator is integrated on the same grid as the numerator (rather than taken as the
    // exact 3 pi / 4) so that quadrature and truncation errors largely cancel in the ratio: a
    // constant alpha then reproduces 1 - exp(-2 alpha dx) to rounding.
    double weighted = 0.0;
    double total = 0.0;
    const auto numerator = [&](double x) {
        const double omega = 2.0 * f_pulse * x;
        return spectrum_shape_x(x) * std::exp(-2.0 * alpha_of_omega(omega) * dx);
    };
    for (int p = 0; p < panel_count; ++p) {
        const double a = p * panel_width;
        const double b = (p + 1) * panel_width;
        weighted += gauss_panel(numerator, a, b);
        total += gauss_panel(spectrum_shape_x, a, b);
    }
    if (std::isnan(weighted)) return nan_value;
    return 1.0 - weighted / total;
}

double predicted_eta_recorded(const std::function<double(double omega)>& alpha_of_omega,
                              const std::vector<double>& v, double dt, double dx, double omega_max, int points) {
    if (v.empty() || !(dt > 0.0) || !(omega_max > 0.0) || points < 1 || !std::isfinite(dx)) return nan_value;
    const double top = std::min(omega_max, pi / dt);
    double weighted = 0.0, total = 0.0;
    for (int j = 0; j < points; ++j) {
        const double omega = top * (j + 0.5) / points;  // midpoints: omega = 0 (the mean) carries no loss
        // V(omega) = sum_k v_k exp(-i omega k dt), by the rotation recurrence (one complex product
        // per sample; the rounding drift over 10^5 samples is ~1e-11, far below what is compared)
        const std::complex<double> step = std::polar(1.0, -omega * dt);
        std::complex<double> z{1.0, 0.0}, sum{0.0, 0.0};
        for (double x : v) {
            sum += x * z;
            z *= step;
        }
        const double power = std::norm(sum);
        weighted += power * std::exp(-2.0 * alpha_of_omega(omega) * dx);
        total += power;
    }
    if (std::isnan(weighted) || !(total > 0.0)) return nan_value;
    return 1.0 - weighted / total;
}

}  // namespace demcal
