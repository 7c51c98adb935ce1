#include "core/scenes/scene_sweep.h"

#include <cmath>

#include "core/analysis/attenuation_theory.h"
#include "core/error.h"
#include "core/analysis/paper_formulas.h"
#include "core/analysis/root_finding.h"

namespace demcal {

WavePoint wave_point(const WaveDef& def, const WaveResult& r) {
    WavePoint p;
    p.dp_nratio = def.specimen.model.linear.dp_nratio;
    p.eta_peak = r.eta_peak_mean;
    p.eta_energy = r.eta_energy_mean;
    p.cp_m_s = r.cp_m_s.value_or(0.0);
    p.boundary_cp_m_s = r.boundary_cp_m_s;
    p.kv_eta_energy = r.theory.kv_eta_energy;
    p.mean_spacing_m = r.mean_spacing_m;
    p.normal_energy_share = r.theory.normal_energy_share;
    p.kv_tau_n_per_unit_dp_nratio_s = r.theory.kv_tau_n_per_unit_dp_nratio_s;
    p.cs_m_s = r.cs_m_s.value_or(0.0);
    p.numerical_energy_error = r.diagnostics.numerical_energy_error;
    p.warnings = r.warnings.size();
    return p;
}

// ---- sweep ----------------------------------------------------------------------------------

void validate(const SweepDef& d) {
    validate(d.wave);
    if (d.dp_nratio.empty() && !d.include_zero) throw InputError("/dp_nratio", "needs at least one value");
    if (d.dp_nratio.size() > 1000) throw InputError("/dp_nratio", "at most 1000 points");
    for (std::size_t k = 0; k < d.dp_nratio.size(); ++k)
        if (!std::isfinite(d.dp_nratio[k]) || d.dp_nratio[k] < 0.0)
            throw InputError("/dp_nratio/" + std::to_string(k), "must be a number >= 0");
}

std::vector<double> paper_dp_nratio_values() {
    std::vector<double> v;
    for (int k = 1; k <= 99; ++k) v.push_back(0.01 * k);
    return v;
}

std::vector<double> dp_nratio_range(double start, double stop, double step) {
    if (!(step > 0.0) || !(stop >= start)) throw InputError("/dp_nratio_values", "needs step > 0 and stop >= start");
    const auto n = static_cast<long>(std::floor((stop - start) / step + 1e-9)) + 1;
    if (n > 1000) throw InputError("/dp_nratio_values", "at most 1000 points");
    std::vector<double> v;
    for (long k = 0; k < n; ++k) v.push_back(start + static_cast<double>(k) * step);
    return v;
}

std::vector<double> sweep_values(const SweepDef& d) {
    std::vector<double> v;
    if (d.include_zero) v.push_back(0.0);
    for (double b : d.dp_nratio)
        if (!(d.include_zero && b == 0.0)) v.push_back(b);
    return v;
}

WaveDef sweep_point(const SweepDef& d, double dp_nratio, std::optional<double> boundary_cp) {
    WaveDef w = d.wave;
    w.specimen.model.linear.dp_nratio = dp_nratio;
    if (!w.boundary_cp && boundary_cp && *boundary_cp > 0.0) w.boundary_cp = boundary_cp;
    return w;
}

std::vector<WaveDef> sweep_runs_to_start(const SweepDef& d, const std::vector<WavePoint>& done) {
    const std::vector<double> values = sweep_values(d);
    std::vector<WaveDef> next;
    if (done.empty()) {
        next.push_back(sweep_point(d, values[0], std::nullopt));
    } else if (done.size() == 1) {
        const double c = done[0].boundary_cp_m_s;
        const std::optional<double> cp = c > 0.0 ? std::optional<double>(c) : std::nullopt;
        for (std::size_t k = 1; k < values.size(); ++k) {
            next.push_back(sweep_point(d, values[k], cp));
            next.back().measure_cs = false;  // the first run measured C_s of this model
        }
    }
    return next;
}

SweepResult summarize_sweep(const SweepDef& d, const std::vector<WavePoint>& points) {
    SweepResult r;
    const std::vector<double> values = sweep_values(d);
    r.total = values.size();
    r.done = points.size();
    if (!points.empty() && points.front().cp_m_s > 0.0) r.cp_m_s = points.front().cp_m_s;
    if (d.include_zero && !points.empty()) {
        r.eta0_peak = points.front().eta_peak;
        r.eta0_energy = points.front().eta_energy;
    }
    const double eta0 = r.eta0_peak.value_or(d.wave.paper_eta0);
    for (const WavePoint& p : points) {
        SweepRow row;
        row.dp_nratio = p.dp_nratio;
        row.eta_peak = p.eta_peak;
        row.eta_energy = p.eta_energy;
        row.paper_eq_2_13 = paper_eq_2_13(p.dp_nratio, d.wave.paper);
        row.paper_eq_3_6 = paper_eq_3_6(p.dp_nratio, eta0, d.wave.paper);
        row.consistency_2_13 = p.eta_peak != 0.0 ? row.paper_eq_2_13 / p.eta_peak : 0.0;
        row.consistency_3_6 = p.eta_peak != 0.0 ? row.paper_eq_3_6 / p.eta_peak : 0.0;
        row.kv_eta_energy = p.kv_eta_energy;
        row.kv_consistency = p.eta_energy != 0.0 ? p.kv_eta_energy / p.eta_energy : 0.0;
        r.rows.push_back(row);
    }
    return r;
}

}  // namespace demcal
