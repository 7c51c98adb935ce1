#pragma once
// Physically consistent attenuation theory for contact dashpots (physics.md §5.4, §6, §7).
//
// What:
//   - the Kelvin–Voigt (KV) estimator: a contact dashpot c = 2 beta sqrt(m_c k) in parallel with
//     its spring is a KV element with retardation time tau = c/k; for small omega*tau a plane wave
//     of speed C then decays as alpha = omega^2 tau / (2C) and Q^-1 = omega*tau. Forward and
//     inverse (eta over a distance -> tau -> beta_n), physics.md §6 "recommended estimator";
//   - the exact dispersion relation of the 1D spring–dashpot chain (no small-omega*tau limit);
//   - the spectrum-weighted energy loss of the paper's 1 - cos source pulse;
//   - the timestep reduction factor of a lagged-velocity dashpot (physics.md §7).
//
// Why this way: pure functions of numbers, so the wave scene, the calibrate scene and the tests all
// use one implementation, and each is checked against a closed form. The chain result is what the
// `chain` wave geometry must reproduce; the KV forms are what generalises to 2D assemblies.
//
// Conventions: SI units; angular frequency omega [rad/s]; all eta values are fractions.
// Arguments outside a function's domain (stated per function) give NaN rather than a number that
// looks valid; callers validate their Defs before getting here.

#include <complex>
#include <functional>
#include <vector>

namespace demcal {

// ---- Kelvin–Voigt contact (small omega*tau) -----------------------------------------------------

// tau = c/k = 2 beta sqrt(m_c/k) [s]. beta [-] critical damping ratio, contact_mass m_c [kg]
// (m1 m2/(m1+m2) for ball–ball, m1 for ball–wall), k [N/m] the linear contact stiffness.
double kv_retardation_time(double beta, double contact_mass, double k);

// alpha ~= omega^2 tau / (2C) [1/m]: amplitude decay per metre of a plane wave of angular
// frequency omega [rad/s] in a KV medium with retardation time tau [s] and wave speed c [m/s].
// Valid for omega*tau << 1.
double kv_alpha(double omega, double tau, double c);

// Q^-1 = omega*tau [-] of a KV element at angular frequency omega [rad/s]; tau [s].
double kv_q_inverse(double omega, double tau);

// Energy attenuation over a distance dx [m] for amplitude decay alpha [1/m]:
// eta = 1 - exp(-2 alpha dx) [-] (energy ~ amplitude^2).
double eta_from_alpha(double alpha, double dx);

// Inverse estimator: tau = -C ln(1 - eta) / (omega^2 dx) [s] from an energy attenuation eta [-]
// measured over dx [m] at angular frequency omega [rad/s] in a medium of wave speed c [m/s].
// Domain 0 <= eta < 1, omega, c, dx > 0; NaN outside.
double tau_from_eta(double eta, double c, double omega, double dx);

// beta = tau / (2 sqrt(m_c/k)) [-], the inverse of kv_retardation_time; tau [s],
// contact_mass [kg], k [N/m].
double beta_from_tau(double tau, double contact_mass, double k);

// ---- Exact 1D spring–dashpot chain (physics.md §5.4) --------------------------------------------
// Chain: particle mass m, contact stiffness k, dashpot c = 2 beta_chain sqrt(m k) between
// neighbours, spacing d. omega0 = sqrt(k/m) [rad/s]; beta_chain is relative to the particle mass
// m (with PFC's m_c = m/2 for equal disks, beta_chain = beta_PFC / sqrt(2)).
//
// Sign convention: displacements u_j(t) = exp[i(omega t - q x_j)], x_j = j d, omega >= 0. A wave
// travelling to +x has Re q > 0, and |u_j| = exp(Im q * x_j), so a wave decaying along +x has
// Im q <= 0 and the amplitude attenuation is alpha = -Im q >= 0.
//
// Branch: q d = 2 asin(Omega / (2 sqrt(1 + 2i beta Omega))), Omega = omega/omega0, with principal
// sqrt and asin. For beta > 0 the asin argument has a negative imaginary part and the principal
// asin keeps it, so Im q < 0 automatically. For beta = 0 the argument is real; it is given the
// imaginary part -0 (the beta -> 0+ limit), so that above the cut-off Omega > 2 the evanescent
// wave decays along +x (alpha > 0, Re q d = pi) instead of growing.

// Complex wavenumber q [1/m] at angular frequency omega [rad/s] (|omega| is used).
// Domain: omega0 > 0, beta_chain >= 0, d > 0; NaN outside.
std::complex<double> chain_wavenumber(double omega, double omega0, double beta_chain, double d);

// alpha = -Im q [1/m] (>= 0, see the sign convention above).
double chain_alpha(double omega, double omega0, double beta_chain, double d);

// Phase speed omega / Re q [m/s]; the long-wave speed C0 = omega0 d at omega = 0.
double chain_phase_speed(double omega, double omega0, double beta_chain, double d);

// ---- The paper's source pulse (physics.md §5.1, paper Eqs. 3.3–3.4) -----------------------------
// v(t) = V0 * 1/2 [1 - cos(2 pi f t)] for 0 <= t <= 1/f, 0 otherwise.
//
// Its Fourier transform is analytic. With x = omega / (2f) [-],
//   |V(omega)| = (V0 / (2f)) |sinc x + sinc(x - pi)/2 + sinc(x + pi)/2|
//              = (V0 / (2f)) |pi^2 sin x / (x (pi^2 - x^2))|,
// which decays as omega^-3. The one-sided energy integral is int_0^inf |V|^2 d omega
// = pi int v^2 dt = (3 pi / 8) V0^2 / f (Parseval). Frequency integrals over it are done by
// composite 8-point Gauss–Legendre quadrature on panels of pi/4 in x (a quarter of the period of
// sin^2 x) up to x = 64 pi (f_max = 64 f), where the neglected tail is < 2e-11 of the total.

// v(t) [m/s] at time t [s] for pulse frequency f [Hz] and peak velocity v0 [m/s].
double pulse_velocity(double t, double f, double v0);

// |V(omega)|^2 / |V(0)|^2 [-]: the pulse's energy spectrum normalised to 1 at omega = 0.
// omega [rad/s], f [Hz] > 0.
double pulse_spectrum_shape(double omega, double f);

// Fraction [-] of the pulse's energy int v^2 dt carried by frequencies below f_cut [Hz], for
// pulse frequency f [Hz] > 0. For f = 100 Hz: 0.50 at 40 Hz, 0.90 at 95 Hz.
double pulse_energy_fraction_below(double f_cut, double f);

// Spectrum-weighted energy attenuation [-] of the pulse over a distance dx [m]:
//   eta = 1 - int |V|^2 exp(-2 alpha(omega) dx) d omega / int |V|^2 d omega,
// where alpha_of_omega(omega [rad/s]) returns the amplitude decay [1/m], >= 0 (e.g. chain_alpha
// or kv_alpha bound to their other arguments). f_pulse [Hz] > 0. NaN if alpha_of_omega returns
// NaN anywhere on the quadrature grid.
double predicted_eta_pulse(const std::function<double(double omega)>& alpha_of_omega,
                           double f_pulse, double dx);

// The same energy attenuation over dx [m] for a pulse whose spectrum is that of a recorded
// velocity history v (samples every dt [s]) instead of the source's:
//   eta = 1 - sum_j |V(omega_j)|^2 exp(-2 alpha(omega_j) dx) / sum_j |V(omega_j)|^2,
// V the discrete-time Fourier transform of v on a uniform grid of `points` frequencies in
// (0, omega_max] [rad/s] (omega_max is capped at the Nyquist frequency pi/dt). Why: a loss
// alpha ~ omega^2 weights the high frequencies, and a pulse that has lost them on its way (to
// scattering, or to the dashpots themselves) loses less between two gauges than the source
// spectrum predicts. NaN for an empty or all-zero history, dt <= 0 or a NaN alpha.
double predicted_eta_recorded(const std::function<double(double omega)>& alpha_of_omega,
                              const std::vector<double>& v, double dt, double dx, double omega_max,
                              int points = 300);

// The damped timestep factor sqrt(1+b^2) - b lives with the contact model:
// dashpot_timestep_factor() in core/contact_model.h.

}  // namespace demcal
