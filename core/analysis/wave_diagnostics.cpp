#include "core/analysis/wave_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/analysis/attenuation_theory.h"
#include "core/analysis/paper_formulas.h"
#include "core/analysis/wave_analysis.h"
#include "core/validation.h"

namespace demcal {

namespace {

constexpr double pi = std::numbers::pi;
using check::num;

double mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

std::vector<double> l_positions(const WaveRecord& rec) {
    std::vector<double> p;
    for (std::size_t g = 0; g < rec.l_gauges; ++g) p.push_back(rec.gauges[g].position);
    return p;
}

// Mean spacing of the L gauges [m] (the model length for fewer than two).
double gauge_spacing(const WaveDef& d, const std::vector<double>& p) {
    return p.size() >= 2 ? (p.back() - p.front()) / static_cast<double>(p.size() - 1) : d.specimen.height;
}

// The pulse's RMS angular frequency [rad/s] (physics.md §5.1).
double omega_rms(const WaveDef& d) { return 2.0 * pi * d.frequency / std::sqrt(3.0); }

}  // namespace

void analyse_arrivals(const WaveDef& d, WaveRecord& rec, WaveResult& res) {
    const double ds = rec.sample_interval_s;
    // Arrival: the first time |v| reaches 10 % of the source amplitude (not of the gauge's own
    // peak, which a probe run stopped early has not seen yet).
    auto arrival = [&](const std::vector<double>& v) -> std::optional<double> {
        const double peak = peak_abs(v);
        if (!(peak >= 0.1 * d.amplitude)) return std::nullopt;
        return arrival_time(v, ds, 0.1 * d.amplitude / peak);
    };
    std::vector<std::optional<double>> arrivals;
    for (std::size_t g = 0; g < rec.gauges.size(); ++g) {
        GaugeHistory& h = rec.gauges[g];
        h.arrival_s = arrival(h.v_long);
        h.peak_m_s = peak_abs(h.v_long);
        if (g < rec.l_gauges) arrivals.push_back(h.arrival_s);
    }
    res.cp_m_s = wave_speed_from_arrivals(l_positions(rec), arrivals);
    if (rec.source_vv > 0.0 && rec.source_fv > 0.0)
        res.impedance_c_m_s = rec.source_fv / rec.source_vv / (rec.width_m * rec.bulk_density);
}

void analyse_attenuation(const WaveDef& d, const WaveRecord& rec, WaveResult& res) {
    std::vector<std::vector<double>> l_histories;
    for (std::size_t g = 0; g < rec.l_gauges; ++g) l_histories.push_back(rec.gauges[g].v_long);
    for (const auto& p : station_pair_attenuation(l_histories, rec.sample_interval_s)) {
        res.eta_peak_pairs.push_back(p.eta_peak);
        res.eta_energy_pairs.push_back(p.eta_energy);
    }
    res.eta_peak_mean = mean(res.eta_peak_pairs);
    res.eta_energy_mean = mean(res.eta_energy_pairs);
    const double spacing = gauge_spacing(d, l_positions(rec));
    res.mean_spacing_m = spacing;
    const double c = res.cp_m_s.value_or(rec.c_estimate_m_s);
    res.alpha_per_m = alpha_from_eta(res.eta_energy_mean, spacing);
    const double q = q_from_eta(res.eta_energy_mean, omega_rms(d), c, spacing);
    res.q = std::isfinite(q) ? q : 0.0;
}

WaveTheory theory(const WaveDef& d, const WaveRecord& rec, double c) {
    WaveTheory t;
    const double beta_n = d.specimen.model.linear.dp_nratio;
    const std::vector<double> positions = l_positions(rec);
    const double spacing = gauge_spacing(d, positions);
    const double om = omega_rms(d);
    t.paper_eq_2_13 = paper_eq_2_13(beta_n, d.paper);
    t.paper_eq_3_6 = paper_eq_3_6(beta_n, d.paper_eta0, d.paper);
    const double tau_n = beta_n * rec.tau_n_per_unit_beta;
    const double tau_s = rec.ks_mean > 0.0 ? rec.cs_mean / rec.ks_mean : 0.0;
    const double share = rec.normal_energy_share;
    t.kv_tau_s = share * tau_n + rec.shear_energy_share * tau_s;
    t.kv_alpha_per_m = kv_alpha(om, t.kv_tau_s, c);
    t.kv_q = t.kv_tau_s > 0.0 ? 1.0 / kv_q_inverse(om, t.kv_tau_s) : 0.0;
    const double tau = t.kv_tau_s;
    auto kv = [tau, c](double w) { return kv_alpha(w, tau, c); };
    t.kv_eta_energy = predicted_eta_pulse(kv, d.frequency, spacing);
    t.beta_chain = rec.mass_mean > 0.0 && rec.kn_mean > 0.0
                       ? rec.cn_mean / (2.0 * std::sqrt(rec.mass_mean * rec.kn_mean))
                       : 0.0;
    t.normal_energy_share = share;
    t.kv_tau_n_per_unit_dp_nratio_s = rec.tau_n_per_unit_beta;
    // Per pair, from the source spectrum carried to each gauge's distance from the source disks.
    auto pair_predictions = [&](const std::function<double(double)>& alpha) {
        std::vector<double> out;
        for (std::size_t k = 0; k + 1 < positions.size(); ++k) {
            const double p0 = predicted_eta_pulse(alpha, d.frequency, positions[k] - rec.source_offset_m);
            const double p1 = predicted_eta_pulse(alpha, d.frequency, positions[k + 1] - rec.source_offset_m);
            out.push_back(1.0 - (1.0 - p1) / (1.0 - p0));
        }
        return out;
    };
    t.kv_eta_energy_pairs = pair_predictions(kv);
    // The same estimator on the spectrum each pair's first gauge recorded. A loss ~ omega^2 is
    // weighted by the high frequencies, and where the pulse is short against the packing's
    // heterogeneity (high f, or density scaling: C ~ 1/sqrt(s) shortens the wavelength) it loses
    // them on the way, to scattering and to the dashpots themselves: the source spectrum then
    // over-predicts the loss between the gauges (issue 17: density scale 16 on the fast strip at
    // 400 Hz, <omega^2> at L7 is 20 % (dp_nratio 0) to 35 % (0.5) below the source's). The
    // 1 - cos pulse keeps < 1e-6 of its energy above 8 f, the grid's top.
    const double omega_top = 2.0 * pi * 8.0 * d.frequency;
    std::vector<double> at_gauges;
    for (std::size_t k = 0; k + 1 < positions.size() && k + 1 < rec.l_gauges; ++k)
        at_gauges.push_back(predicted_eta_recorded(kv, rec.gauges[k].v_long, rec.sample_interval_s,
                                                   positions[k + 1] - positions[k], omega_top));
    if (!at_gauges.empty() && std::all_of(at_gauges.begin(), at_gauges.end(), [](double x) { return std::isfinite(x); })) {
        t.kv_eta_energy_at_gauges = mean(at_gauges);
        t.kv_eta_energy_at_gauges_pairs = std::move(at_gauges);
    }
    if (d.geometry == WaveGeometry::chain) {
        const double omega0 = std::sqrt(rec.kn_mean / rec.mass_mean), bc = t.beta_chain, dd = d.specimen.d_max;
        auto alpha = [=](double w) { return chain_alpha(w, omega0, bc, dd); };
        t.chain_eta_energy = predicted_eta_pulse(alpha, d.frequency, spacing);
        t.chain_eta_energy_pairs = pair_predictions(alpha);
    }
    return t;
}

std::optional<double> shear_speed_from_arrivals(const WaveDef& d, const WaveRecord& rec) {
    std::vector<double> positions;
    std::vector<std::optional<double>> arrivals;
    for (std::size_t g = 0; g < rec.l_gauges; ++g) {
        const std::vector<double>& v = rec.gauges[g].v_trans;
        const double peak = peak_abs(v);
        positions.push_back(rec.gauges[g].position);
        arrivals.push_back(peak >= 0.1 * d.amplitude ? arrival_time(v, rec.sample_interval_s, 0.1 * d.amplitude / peak)
                                                     : std::nullopt);
    }
    return wave_speed_from_arrivals(positions, arrivals);
}

double backward_energy_share(const std::vector<double>& va, const std::vector<double>& vb, double dt, double tau) {
    const std::size_t n = std::min(va.size(), vb.size());
    if (!(dt > 0.0) || !(tau > 0.0) || n < 2) return 0.0;
    // value of a history at time t (linear interpolation, 0 before the record starts)
    auto at = [dt](const std::vector<double>& v, std::size_t len, double t) {
        if (t < 0.0) return 0.0;
        const double x = t / dt;
        const auto i = static_cast<std::size_t>(x);
        if (i + 1 >= len) return i < len ? v[i] : 0.0;
        const double w = x - static_cast<double>(i);
        return (1.0 - w) * v[i] + w * v[i + 1];
    };
    // g(t) = v_b(t - tau) - f(t - 2 tau) = v_b(t - tau) - v_a(t - 2 tau) + g(t - 2 tau), from rest
    std::vector<double> g(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) * dt;
        g[i] = at(vb, n, t - tau) - at(va, n, t - 2.0 * tau) + at(g, i, t - 2.0 * tau);
    }
    double ef = 0.0, eg = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double f = va[i] - g[i];
        ef += f * f;
        eg += g[i] * g[i];
    }
    return ef + eg > 0.0 ? eg / (ef + eg) : 0.0;
}

namespace {

// The energy balance of the run (what the ledger's terms did between before and after the pulse).
void energy_diagnostics(const WaveRecord& rec, WaveDiagnostics& dg) {
    const EnergyLedger run = rec.ledger_end.change_since(rec.ledger_start);
    dg.energy_input_j = run.boundary_work;
    dg.energy_dashpot_j = run.dashpot;
    dg.energy_slip_j = run.slip;
    dg.energy_absorbed_j = run.absorbed;
    const double input = dg.energy_input_j;
    // what the pulse left behind (the prestressed model's own strain energy subtracted)
    dg.reflected_energy_fraction = input > 0.0 ? run.stored() / input : 0.0;
    dg.numerical_energy_error = input > 0.0 ? run.balance() / input : 0.0;
    dg.energy_ledger_residual = std::abs(dg.numerical_energy_error);
}

// The measured contributions that can change int v^2 between gauges besides attenuation:
// reflection (superposition of the forward and backward waves) and lateral heterogeneity.
void interference_diagnostics(const WaveRecord& rec, double c, WaveDiagnostics& dg) {
    if (rec.l_gauges >= 2 && c > 0.0) {
        const GaugeHistory &a = rec.gauges.front(), &b = rec.gauges[rec.l_gauges - 1];
        const double r = backward_energy_share(a.v_long, b.v_long, rec.sample_interval_s, (b.position - a.position) / c);
        dg.reflected_share_at_gauges = r;
        dg.superposition_bound = 4.0 * std::sqrt(r * (1.0 - r));
    }
    std::vector<double> e;
    for (std::size_t g = rec.l_gauges; g < rec.gauges.size(); ++g)
        e.push_back(energy_integral(rec.gauges[g].v_long, rec.sample_interval_s));
    if (e.size() >= 2) {
        const double m = mean(e);
        double var = 0.0;
        for (double x : e) var += (x - m) * (x - m);
        dg.transverse_energy_spread = m > 0.0 ? std::sqrt(var / static_cast<double>(e.size() - 1)) / m : 0.0;
    }
}

// A negative mean eta is an apparent gain: name the measured causes that reach its size.
void negative_eta_warnings(const WaveResult& res, std::vector<std::string>& w) {
    const WaveDiagnostics& dg = res.diagnostics;
    for (auto [name, eta] : {std::pair{"eta_peak_mean", res.eta_peak_mean}, std::pair{"eta_energy_mean", res.eta_energy_mean}}) {
        if (!(eta < 0.0)) continue;
        const double mag = -eta;
        std::string causes;
        auto add = [&](const std::string& s) { causes += (causes.empty() ? "" : "; ") + s; };
        if (dg.superposition_bound >= mag)
            add("superposition/reflection (the backward wave holds " + num(100.0 * dg.reflected_share_at_gauges) +
                " % of the energy at the gauges; its interference can change int v^2 between gauges by up to " +
                num(100.0 * dg.superposition_bound) + " %)");
        if (dg.transverse_energy_spread >= mag)
            add("heterogeneity (int v^2 spreads by " + num(100.0 * dg.transverse_energy_spread) +
                " % over the S gauges at one distance from the source)");
        if (dg.numerical_energy_error > 0.1 * mag)
            add("numerical heating (the integrator created " + num(100.0 * dg.numerical_energy_error) +
                " % of the input energy)");
        w.push_back(std::string(name) + " = " + num(100.0 * eta) + " % < 0 is an apparent gain, not attenuation; " +
                    (causes.empty() ? "none of the measured causes (reflection, heterogeneity, numerical heating) "
                                      "reaches its size: unexplained"
                                    : "measured cause: " + causes));
    }
}

// The resolution and boundary warnings (physics.md §5.2-§5.4).
void resolution_warnings(const WaveDef& d, const WaveResult& res, double c, double cp_boundary,
                         std::vector<std::string>& w) {
    const WaveDiagnostics& dg = res.diagnostics;
    const double beta_n = d.specimen.model.linear.dp_nratio;
    if (dg.ambient_velocity_m_s > 0.02 * d.amplitude)
        w.push_back("the model was not at rest when the pulse started (gauge velocity " + num(dg.ambient_velocity_m_s) +
                    " m/s against a pulse of " + num(d.amplitude) +
                    " m/s): the attenuation figures are not meaningful; relax the specimen longer");
    if (dg.particles_per_wavelength < 10.0)
        w.push_back("only " + num(dg.particles_per_wavelength) +
                    " disks per shortest wavelength (< 10): the lattice disperses the pulse");
    if (dg.wavelength_over_length > 0.5)
        w.push_back("the dominant wavelength is " + num(dg.wavelength_over_length) +
                    " model lengths: the model is loaded almost as one body; raise the frequency or lengthen the model");
    if (d.frequency > dg.cutoff_frequency_hz)
        w.push_back("pulse frequency " + num(d.frequency) + " Hz is above the lattice cut-off " +
                    num(dg.cutoff_frequency_hz) + " Hz: it cannot propagate");
    else if (1.4 * d.frequency > 0.5 * dg.cutoff_frequency_hz)
        w.push_back("the pulse spectrum reaches half the lattice cut-off (" + num(dg.cutoff_frequency_hz) +
                    " Hz): strong dispersion");
    if (dg.overdamped_beta_n > 0.0 && beta_n > dg.overdamped_beta_n)
        w.push_back("dp_nratio " + num(beta_n) + " > " + num(dg.overdamped_beta_n) +
                    ": the shortest lattice waves are overdamped and the waveform distorts");
    if (!res.cp_m_s) w.push_back("no wave arrival at the gauges: wave speed and attenuation are undefined");
    if (dg.impedance_mismatch_energy > 0.01)
        w.push_back("the viscous boundary's C (" + num(cp_boundary) + " m/s) differs from the measured C_p (" +
                    num(c) + " m/s): about " + num(100.0 * dg.impedance_mismatch_energy) + " % of the energy reflects");
    if (dg.contacts_opened_fraction > 0.01)
        w.push_back(num(100.0 * dg.contacts_opened_fraction) +
                    " % of the touching contacts opened during the wave: the bilinear contact makes the medium "
                    "stiffer in compression than in tension");
}

}  // namespace

void diagnose(const WaveDef& d, const WaveRecord& rec, WaveResult& res) {
    WaveDiagnostics& dg = res.diagnostics;
    const bool chain = d.geometry == WaveGeometry::chain;
    const double c = res.cp_m_s.value_or(rec.c_estimate_m_s);
    const double d_mean = chain ? d.specimen.d_max : 0.5 * (d.specimen.d_min + d.specimen.d_max);
    const double omega0 = rec.mass_mean > 0.0 ? std::sqrt(rec.kn_mean / rec.mass_mean) : 0.0;
    dg.particles_per_wavelength = c / (1.4 * d.frequency) / d_mean;  // 99 % of the energy below 1.4 f
    dg.wavelength_over_length = c / d.frequency / d.specimen.height;
    dg.cutoff_frequency_hz = omega0 / pi;
    const double beta_n = d.specimen.model.linear.dp_nratio, beta_chain = res.theory.beta_chain;
    dg.overdamped_beta_n = beta_n > 0.0 && beta_chain > 0.0 ? 0.5 * beta_n / beta_chain : 0.0;
    energy_diagnostics(rec, dg);
    const double z = (rec.boundary_cp_m_s - c) / (rec.boundary_cp_m_s + c);
    dg.impedance_mismatch_energy = z * z;
    dg.contacts_opened_fraction = rec.contacts_opened_fraction;
    // The pulse must enter a model at rest: motion already present at the gauges (an unrelaxed
    // specimen, a settling phase too short) would be measured as "wave".
    double ambient = 0.0;
    for (const auto& h : rec.gauges)
        if (!h.v_long.empty()) ambient = std::max({ambient, std::abs(h.v_long.front()), std::abs(h.v_trans.front())});
    dg.ambient_velocity_m_s = ambient;
    interference_diagnostics(rec, c, dg);
    resolution_warnings(d, res, c, rec.boundary_cp_m_s, res.warnings);
    const double eta = std::abs(res.eta_energy_mean);
    if (eta > 0.0 && std::abs(dg.numerical_energy_error) > 0.1 * eta)
        res.warnings.push_back("the integrator's energy error (" + num(100.0 * dg.numerical_energy_error) +
                               " % of the input) exceeds 10 % of the attenuation measured (eta_energy " +
                               num(100.0 * res.eta_energy_mean) + " %): eta is not trustworthy at this timestep");
    negative_eta_warnings(res, res.warnings);
}

void knob_warnings(const WaveDef& d, WaveResult& res) {
    if (d.density_scale != 1.0) {
        const double s = d.density_scale;
        std::string measured;
        if (res.cp_m_s && res.diagnostics.cp_unscaled_m_s)
            measured = " (measured C_p " + num(*res.cp_m_s) + " m/s against " + num(*res.diagnostics.cp_unscaled_m_s) +
                       " m/s of the unscaled model: ratio " + num(*res.cp_m_s / *res.diagnostics.cp_unscaled_m_s) +
                       ", 1/sqrt(s) = " + num(1.0 / std::sqrt(s)) + ")";
        res.warnings.push_back(
            "density_scale " + num(s) + " multiplies every disk's mass and inertia: C_p falls by sqrt(s)" + measured +
            ", arrival times grow by sqrt(s), and the dashpots c = 2 beta sqrt(m_c k) grow by sqrt(s), so at a "
            "given dp_nratio the dashpot attenuation per metre grows about s-fold (Kelvin-Voigt alpha = "
            "omega^2 tau / (2 C), tau ~ sqrt(s), C ~ 1/sqrt(s)): this eta is not the physical model's");
    }
    if (d.local_damping != 0.0) {
        const double a = d.local_damping;
        // A free oscillator's amplitude falls by (1 - a)/(1 + a) per cycle (physics.md §2); a
        // wave travels one wavelength per cycle, so its energy over dx keeps ((1-a)/(1+a))^(2 dx/lambda).
        const double c = res.cp_m_s.value_or(0.0), dx = res.mean_spacing_m;
        std::string per_spacing;
        if (c > 0.0 && dx > 0.0)
            per_spacing = " (" + num(100.0 * (1.0 - std::pow((1.0 - a) / (1.0 + a), 2.0 * dx * d.frequency / c))) +
                          " % over the gauge spacing at " + num(d.frequency) + " Hz)";
        res.warnings.push_back(
            "local_damping " + num(a) + " during the pulse: each disk loses energy in proportion to its unbalanced "
            "force, a free oscillator's amplitude falling by (1 - alpha)/(1 + alpha) per cycle, so the wave loses "
            "about 1 - ((1 - alpha)/(1 + alpha))^(2 dx / lambda) of its energy over dx" + per_spacing +
            " for an oscillating disk; on a travelling pulse it damps the motion behind the front, lowers C_p and "
            "can make eta negative (wave_knobs, fast strip, alpha 0.7: C_p 6540 -> 3640 m/s, eta_peak -12.7 %): "
            "this eta is not the dashpots'");
    }
}

}  // namespace demcal
