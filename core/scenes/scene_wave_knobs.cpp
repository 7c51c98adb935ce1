#include "core/scenes/scene_wave_knobs.h"

#include <cmath>

#include "core/error.h"

namespace demcal {

namespace {

// The base's own value of each knob, and how a value is applied to a wave run.
struct Knob {
    const char* name;
    const std::vector<double> WaveKnobsDef::*values;
    double base;
    void (*apply)(WaveDef&, double);
};

std::vector<Knob> knobs(const WaveDef& b) {
    return {
        {"density_scale", &WaveKnobsDef::density_scale, b.density_scale, [](WaveDef& w, double v) { w.density_scale = v; }},
        {"local_damping", &WaveKnobsDef::local_damping, b.local_damping, [](WaveDef& w, double v) { w.local_damping = v; }},
        {"size_factor", &WaveKnobsDef::size_factor, 1.0,
         [](WaveDef& w, double v) {
             w.specimen.d_min *= v;
             w.specimen.d_max *= v;
         }},
        {"boundary_mismatch", &WaveKnobsDef::boundary_mismatch, b.boundary_xi - 1.0,
         [](WaveDef& w, double v) { w.boundary_xi = 1.0 + v; }},
        {"frequency_factor", &WaveKnobsDef::frequency_factor, 1.0, [](WaveDef& w, double v) { w.frequency *= v; }},
    };
}

}  // namespace

std::vector<KnobConfig> knob_configs(const WaveKnobsDef& d) {
    std::vector<KnobConfig> out{{"base", 0.0, d.wave}};
    for (const Knob& k : knobs(d.wave)) {
        for (double v : d.*(k.values)) {
            if (v == k.base) continue;  // the base row has it
            KnobConfig c{k.name, v, d.wave};
            k.apply(c.wave, v);
            out.push_back(c);
        }
    }
    return out;
}

std::vector<WaveDef> knob_runs(const WaveKnobsDef& d) {
    std::vector<WaveDef> runs;
    for (const KnobConfig& c : knob_configs(d)) {
        for (std::size_t k = 0; k < d.dp_nratio.size(); ++k) {
            WaveDef w = c.wave;
            w.specimen.model.linear.dp_nratio = d.dp_nratio[k];
            w.measure_cs = k == 0;
            runs.push_back(w);
        }
    }
    return runs;
}

void validate(const WaveKnobsDef& d) {
    validate(d.wave);
    if (d.dp_nratio.empty()) throw InputError("/dp_nratio_values", "needs at least one value");
    for (std::size_t k = 0; k < d.dp_nratio.size(); ++k)
        if (!std::isfinite(d.dp_nratio[k]) || d.dp_nratio[k] < 0.0)
            throw InputError("/dp_nratio_values/" + std::to_string(k), "must be a number >= 0");
    const std::vector<WaveDef> runs = knob_runs(d);
    if (runs.size() > 400) throw InputError("/dp_nratio_values", "at most 400 wave runs in all");
    // every run must be a valid wave run (e.g. a size factor that leaves fewer than 3 disks across)
    const std::vector<KnobConfig> configs = knob_configs(d);
    for (const KnobConfig& c : configs) {
        try {
            validate(c.wave);
        } catch (const InputError& e) {
            throw InputError("/" + c.knob + "_values", "value " + std::to_string(c.value) + " makes an invalid wave run: " +
                                               e.field() + " " + e.message());
        }
    }
}

WaveKnobsResult summarize_knobs(const WaveKnobsDef& d, const std::vector<WavePoint>& points) {
    WaveKnobsResult r;
    r.dp_nratio = d.dp_nratio;
    const std::vector<KnobConfig> configs = knob_configs(d);
    const std::size_t n = d.dp_nratio.size();
    r.total = configs.size() * n;
    r.done = points.size();
    for (std::size_t c = 0; c < configs.size() && (c + 1) * n <= points.size(); ++c) {
        KnobRow row;
        row.knob = configs[c].knob;
        row.value = configs[c].value;
        const WavePoint& first = points[c * n];
        row.cp_m_s = first.cp_m_s;
        row.cs_m_s = first.cs_m_s;
        const std::size_t gauges = configs[c].wave.gauges.empty() ? 7 : configs[c].wave.gauges.size();
        if (first.cp_m_s > 0.0)
            row.travel_ms = 1e3 * first.mean_spacing_m * static_cast<double>(gauges - 1) / first.cp_m_s;
        for (std::size_t k = 0; k < n; ++k) {
            const WavePoint& p = points[c * n + k];
            row.eta_peak.push_back(p.eta_peak);
            row.eta_energy.push_back(p.eta_energy);
            row.max_numerical_error = std::max(row.max_numerical_error, std::abs(p.numerical_energy_error));
            row.warnings += p.warnings;
        }
        r.rows.push_back(row);
    }
    return r;
}

}  // namespace demcal
