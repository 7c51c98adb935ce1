#include "io/wave_json.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "io/genesis_json.h"
#include "io/model_json.h"
#include "io/snapshot_json.h"

namespace demcal::io {

using nlohmann::json;

namespace {

const EnumNames<WaveGeometry>& geometry_names() {
    static const EnumNames<WaveGeometry> n = {
        {"chain", WaveGeometry::chain}, {"strip", WaveGeometry::strip}, {"block", WaveGeometry::block}};
    return n;
}
const EnumNames<WaveSource>& source_names() {
    static const EnumNames<WaveSource> n = {{"velocity", WaveSource::velocity}, {"stress", WaveSource::stress}};
    return n;
}
const EnumNames<EtaMeasure>& measure_names() {
    static const EnumNames<EtaMeasure> n = {{"peak", EtaMeasure::peak}, {"energy", EtaMeasure::energy}};
    return n;
}

// The wave model's confinement may be 0 (no static traction), unlike genesis's.
ParamInfo wave_confining_stress() {
    ParamInfo i = specimen_info("confining_stress");
    i.range = Range{0.0, 1e9};
    i.description = "genesis stress, and a static traction held on the source and far ends (0 = none)";
    return i;
}

const Param<SpecimenDef>& specimen_row(const std::string& name) {
    const Param<SpecimenDef>* row = find_param(specimen_table(), name);
    if (!row) throw std::logic_error("wave_json: no specimen row " + name);
    return *row;
}

// The packing's rows: genesis's own (one definition of each), except where the wave model's
// name or bounds differ: `length` is the specimen's height (the wave runs along the engine's y),
// up to 10 km (a chain) and 1 km across, and the confinement may be 0.
Table<SpecimenDef> wave_specimen_rows() {
    using S = Rows<SpecimenDef>;
    return {
        S::number({"length", "m", Range{0.0, 1e4, true, false}, "model length along the propagation direction"},
                  [](auto& s) -> auto& { return s.height; }),
        S::number({"width", "m", Range{0.0, 1e3, true, false}, "model width across it (strip, block)"},
                  [](auto& s) -> auto& { return s.width; }),
        specimen_row("d_min"),
        specimen_row("d_max"),
        specimen_row("porosity"),
        specimen_row("density"),
        specimen_row("density_is_bulk"),
        S::number(wave_confining_stress(), [](auto& s) -> auto& { return s.confining_stress; }),
    };
}

// Bounds: models up to 10 km long (a chain), pulses up to 10 MHz (ultrasonic lab tests are
// ~1 MHz), particle velocities up to 100 m/s (elastic waves in rock are << 1 m/s), wave speeds up
// to 20 km/s (diamond's ~18 km/s), runs up to 100 s of simulated time.
Table<WaveDef> make_wave_def_table(bool with_dp_nratio) {
    using R = Rows<WaveDef>;
    Table<ContactModelDef> model = model_table();
    if (!with_dp_nratio)  // sweeps and calibrations set it per run
        model.erase(std::remove_if(model.begin(), model.end(), [](const auto& r) { return r.info.name == "dp_nratio"; }),
                    model.end());
    return concat<WaveDef>({
        {
            R::choice<Fidelity>(rows::fidelity("geometry and disk size (fast/standard: strip, paper: the 8 m x 6 m block)"),
                                [](auto& d) -> auto& { return d.fidelity; }, fidelity_names()),
            R::choice<WaveGeometry>({"geometry", "", std::nullopt, "chain (1D row), strip (periodic sides) or block (the paper's)"},
                                    [](auto& d) -> auto& { return d.geometry; }, geometry_names()),
        },
        R::embed<SpecimenDef>(wave_specimen_rows(), [](auto& d) -> auto& { return d.specimen; }),
        R::embed<ContactModelDef>(model, [](auto& d) -> auto& { return d.specimen.model; }),
        {
            R::number({"frequency", "Hz", Range{0.0, 1e7, true, false}, "pulse frequency f (pulse length 1/f)"},
                      [](auto& d) -> auto& { return d.frequency; }),
            R::number({"amplitude", "m/s", Range{0.0, 100.0, true, false}, "peak particle velocity V0 of the pulse"},
                      [](auto& d) -> auto& { return d.amplitude; }),
            R::choice<WaveSource>({"source", "", std::nullopt, "the pulse as a prescribed velocity or a stress"},
                                  [](auto& d) -> auto& { return d.source; }, source_names()),
            R::number({"boundary_xi", "-", Range{0.0, 10.0}, "normal correction of the viscous boundary (Eq. 3.2)"},
                      [](auto& d) -> auto& { return d.boundary_xi; }),
            R::number({"boundary_eta", "-", Range{0.0, 10.0}, "shear correction of the viscous boundary"},
                      [](auto& d) -> auto& { return d.boundary_eta; }),
            R::optional_number({"boundary_cp", "m/s", Range{0.0, 2e4, true, false}, "C_p of the viscous boundary (null: measured by a probe run)"},
                               [](auto& d) -> auto& { return d.boundary_cp; }),
            R::optional_number({"boundary_cs", "m/s", Range{0.0, 2e4, true, false}, "C_s of the viscous boundary (null: C_p / sqrt 3)"},
                               [](auto& d) -> auto& { return d.boundary_cs; }),
            R::number_list({"gauges", "m", Range{0.0, 1e4, true, false}, "L-gauge distances from the source (default: 1 ... 7 m scaled to the length)"},
                           [](auto& d) -> auto& { return d.gauges; }, 64),
            R::integer<int>({"transverse_gauges", "", Range{0.0, 64.0}, "S gauges across the propagation line at mid-length"},
                            [](auto& d) -> auto& { return d.transverse_gauges; }),
            R::number({"gauge_radius", "m", Range{0.0, 10.0}, "gauge circle radius (0 = 1.5 d_max)"},
                      [](auto& d) -> auto& { return d.gauge_radius; }),
            R::number({"duration", "s", Range{0.0, 100.0}, "simulated time (0 = pulse + 1.5 transits)"},
                      [](auto& d) -> auto& { return d.duration; }),
            R::number({"sample_interval", "s", Range{0.0, 1.0}, "gauge sampling interval (0 = automatic)"},
                      [](auto& d) -> auto& { return d.sample_interval; }),
            R::number(rows::timestep_safety(), [](auto& d) -> auto& { return d.timestep_safety; }),
            R::optional_number(rows::timestep(), [](auto& d) -> auto& { return d.timestep; }),
            R::number({"local_damping", "-", Range{0.0, 1.0, false, true}, "PFC's local damping alpha during the pulse (0 = the paper's; != 0 warned)"},
                      [](auto& d) -> auto& { return d.local_damping; }),
            R::number({"density_scale", "-", Range{0.0, 1e6, true, false}, "uniform mass scaling s: every disk's mass and inertia x s (1 = physical; != 1 warned)"},
                      [](auto& d) -> auto& { return d.density_scale; }),
            R::boolean({"density_scaling", "", std::nullopt, "per-body density scaling (PFC timestep scale): must be false in a wave run"},
                       [](auto& d) -> auto& { return d.density_scaling; }),
            R::boolean({"measure_cs", "", std::nullopt, "run a shear-pulse probe for C_s (strip, block)"},
                       [](auto& d) -> auto& { return d.measure_cs; }),
            R::integer<int>({"settle_steps", "steps", Range{0.0, 1e8}, "settling under the confinement before the pulse (0 = automatic)"},
                            [](auto& d) -> auto& { return d.settle_steps; }),
            R::number_list({"snapshot_times", "s", Range{0.0, 100.0}, "times after the pulse starts at which the particles are stored (ParaView export)"},
                           [](auto& d) -> auto& { return d.snapshot_times; }, 64),
            R::number({"paper_kn", "", Range{0.0, 1e13}, "bare k_n of the paper-compatible Eq. 2.13"},
                      [](auto& d) -> auto& { return d.paper.kn; }),
            R::number({"paper_ks", "", Range{0.0, 1e13}, "bare k_s of the paper-compatible Eq. 2.13"},
                      [](auto& d) -> auto& { return d.paper.ks; }),
            R::number({"paper_m", "", Range{0.0, 1e9, true, false}, "bare m of the paper-compatible Eq. 2.13"},
                      [](auto& d) -> auto& { return d.paper.m; }),
            R::number({"paper_beta_s", "-", Range{0.0, 10.0}, "beta_s of the paper-compatible Eq. 2.13"},
                      [](auto& d) -> auto& { return d.paper.beta_s; }),
            R::number({"paper_eta0", "-", Range{0.0, 1.0, false, true}, "eta_0 of Eq. 3.6 when no beta_n = 0 run is at hand"},
                      [](auto& d) -> auto& { return d.paper_eta0; }),
        },
        R::embed<SpecimenDef>({specimen_row("seed")}, [](auto& d) -> auto& { return d.specimen; }),
    });
}

const Table<WaveDef>& wave_def_table(bool with_dp_nratio) {
    static const Table<WaveDef> with = make_wave_def_table(true), without = make_wave_def_table(false);
    return with_dp_nratio ? with : without;
}

// A wave run's parameters: the definition and the output options.
struct WaveParams {
    WaveDef def;
    WaveOutput out;
};

const Table<WaveParams>& wave_table() {
    using R = Rows<WaveParams>;
    static const Table<WaveParams> t = concat<WaveParams>({
        R::embed<WaveDef>(wave_def_table(true), [](auto& p) -> auto& { return p.def; }),
        {
            R::boolean({"histories", "", std::nullopt, "include the gauge histories in the result"},
                       [](auto& p) -> auto& { return p.out.histories; }),
            R::integer<int>({"history_stride", "", Range{1.0, 1e6}, "keep every n-th history sample"},
                            [](auto& p) -> auto& { return p.out.history_stride; }),
        },
    });
    return t;
}

WaveDef wave_preset_of(const json& params, FieldErrors& errors) {
    // The paper's Table 3.1 model is the default of every scene; the wave presets only add the
    // dashpots (0.5 / 0.5, the paper's Figs. 3.4-3.5).
    return wave_preset(read_fidelity(params, Fidelity::standard, errors));
}

// dp_nratio_values: a list, or {start, stop, step} (all three: a missing step is an error, not
// a default that silently makes dozens of runs).
void read_dp_nratio_values(SweepDef& d, const json& v, const std::string& ptr, FieldErrors& e) {
    static const ParamInfo value{"dp_nratio", "-", Range{0.0, 10.0}, "a sweep point"};
    static const ParamInfo step{"step", "-", Range{0.0, 10.0, true, false}, "spacing of the points"};
    d.dp_nratio.clear();
    if (v.is_array()) {
        if (v.size() > 1000) e.push_back({ptr, "at most 1000 points"});
        for (std::size_t k = 0; k < v.size() && k < 1000; ++k)
            if (auto x = read_number(v[k], value, ptr + "/" + std::to_string(k), e)) d.dp_nratio.push_back(*x);
        return;
    }
    if (!v.is_object()) {
        e.push_back({ptr, "must be a list or {start, stop, step}"});
        return;
    }
    std::optional<double> start, stop, inc;
    for (const auto& [k, x] : v.items()) {
        if (k == "start") start = read_number(x, value, ptr + "/start", e);
        else if (k == "stop") stop = read_number(x, value, ptr + "/stop", e);
        else if (k == "step") inc = read_number(x, step, ptr + "/step", e);
        else e.push_back({ptr + "/" + k, unknown_key_message(k, {"start", "stop", "step"})});
    }
    for (const char* k : {"start", "stop", "step"})
        if (!v.contains(k)) e.push_back({ptr + "/" + k, "is required: a range is {start, stop, step}"});
    if (!start || !stop || !inc) return;
    if (*stop < *start) return e.push_back({ptr + "/stop", "must be >= start"});
    const double n = std::floor((*stop - *start) / *inc + 1e-9) + 1;
    if (n > 1000) return e.push_back({ptr, "at most 1000 points (got " + number_text(n) + ")"});
    for (long k = 0; k < static_cast<long>(n); ++k) d.dp_nratio.push_back(*start + static_cast<double>(k) * *inc);
}
std::optional<json> write_dp_nratio_values(const SweepDef& d) { return json(d.dp_nratio); }

const Table<SweepDef>& sweep_table() {
    using R = Rows<SweepDef>;
    static const Table<SweepDef> t = concat<SweepDef>({
        R::embed<WaveDef>(wave_def_table(false), [](auto& d) -> auto& { return d.wave; }),
        {
            R::custom({"dp_nratio_values", "-", std::nullopt, "the dp_nratio points: a list, or {start, stop, step} (default 0.01 ... 0.99)"},
                      {{"oneOf", {{{"type", "array"}, {"items", {{"type", "number"}, {"minimum", 0}, {"maximum", 10}}}, {"maxItems", 1000}},
                                  {{"type", "object"}, {"required", {"start", "stop", "step"}}}}}},
                      read_dp_nratio_values, write_dp_nratio_values),
            R::boolean({"include_zero", "", std::nullopt, "add dp_nratio = 0 (run first) for eta_0"},
                       [](auto& d) -> auto& { return d.include_zero; }),
        },
    });
    return t;
}

const Table<CalibrateDef>& calibrate_table() {
    using R = Rows<CalibrateDef>;
    static const Table<CalibrateDef> t = concat<CalibrateDef>({
        R::embed<WaveDef>(wave_def_table(false), [](auto& d) -> auto& { return d.wave; }),
        {
            required(R::number({"eta_target", "-", Range{0.0, 1.0, true, true}, "the measured attenuation to match (a fraction: 0.05 = 5 %)"},
                               [](auto& d) -> auto& { return d.eta_target; })),
            R::optional_number({"station_spacing", "m", Range{0.0, 1e4, true, false}, "spacing eta_target was measured over (null: the model's gauge spacing)"},
                               [](auto& d) -> auto& { return d.station_spacing; }),
            R::choice<EtaMeasure>({"measure", "", std::nullopt, "which attenuation the target is: peak (Eq. 3.5) or energy (Eq. 2.12)"},
                                  [](auto& d) -> auto& { return d.measure; }, measure_names()),
            R::number({"tolerance", "-", Range{0.0, 1.0, true, true}, "relative: converged when |eta_sim - eta_target| <= tolerance x target"},
                      [](auto& d) -> auto& { return d.tolerance; }),
            R::integer<int>({"max_runs", "", Range{2.0, 100.0}, "wave runs in all, the dp_nratio = 0 run included"},
                            [](auto& d) -> auto& { return d.max_runs; }),
            R::number({"beta_max", "-", Range{0.0, 10.0, true, false}, "largest dp_nratio tried; above it the target is unreachable"},
                      [](auto& d) -> auto& { return d.beta_max; }),
        },
    });
    return t;
}

const Table<WaveKnobsDef>& wave_knobs_table() {
    using R = Rows<WaveKnobsDef>;
    static const Table<WaveKnobsDef> t = concat<WaveKnobsDef>({
        R::embed<WaveDef>(wave_def_table(false), [](auto& d) -> auto& { return d.wave; }),
        {
            R::number_list({"dp_nratio_values", "-", Range{0.0, 10.0}, "dp_nratio of each configuration's runs (0 = eta_0)"},
                           [](auto& d) -> auto& { return d.dp_nratio; }, 100),
            R::number_list({"density_scale_values", "-", Range{0.0, 1e6, true, false}, "density_scale values (1 = the base)"},
                           [](auto& d) -> auto& { return d.density_scale; }, 20),
            R::number_list({"local_damping_values", "-", Range{0.0, 1.0, false, true}, "local_damping values (0 = the base)"},
                           [](auto& d) -> auto& { return d.local_damping; }, 20),
            R::number_list({"size_factor_values", "-", Range{0.0, 100.0, true, false}, "d_min and d_max times each (1 = the base)"},
                           [](auto& d) -> auto& { return d.size_factor; }, 20),
            R::number_list({"boundary_mismatch_values", "-", Range{0.0, 9.0}, "viscous boundary C off by each: boundary_xi = 1 + it"},
                           [](auto& d) -> auto& { return d.boundary_mismatch; }, 20),
            R::number_list({"frequency_factor_values", "-", Range{0.0, 1e4, true, false}, "pulse frequency times each (1 = the base)"},
                           [](auto& d) -> auto& { return d.frequency_factor; }, 20),
        },
    });
    return t;
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(); }

double number_at(const json& j, const char* key) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number()) return 0.0;
    return it->get<double>();
}

}  // namespace

WaveDef wave_def_from_json(const json& params, WaveOutput* output) {
    FieldErrors errors;
    WaveParams p{wave_preset_of(params, errors), output ? *output : WaveOutput{}};
    read_object(wave_table(), params, "", p, errors, {"fidelity"});
    core_validate(errors, [&] { validate(p.def); });
    throw_if_any(errors);
    if (output) *output = p.out;
    return p.def;
}

json wave_def_to_json(const WaveDef& d, const WaveOutput& out) {
    json o = json::object();
    write_object(wave_table(), WaveParams{d, out}, o);
    return o;
}

json describe_wave() { return describe_inputs(wave_table(), WaveParams{wave_preset(Fidelity::standard), {}}); }

json wave_result_to_json(const WaveResult& r, const WaveOutput& out) {
    json o;
    o["scene"] = "wave";
    o["dp_nratio"] = r.dp_nratio;
    o["dp_sratio"] = r.dp_sratio;
    o["particles"] = r.particles;
    o["genesis_wall_time_s"] = r.genesis_wall_s;
    o["bulk_density_kg_m3"] = r.bulk_density;
    o["timestep_s"] = r.timestep_s;
    o["steps"] = r.steps;
    o["sample_interval_s"] = r.sample_interval_s * out.history_stride;
    o["boundary_cp_m_s"] = r.boundary_cp_m_s;
    o["impedance_c_m_s"] = opt(r.impedance_c_m_s);
    o["cp_m_s"] = opt(r.cp_m_s);
    o["cs_m_s"] = opt(r.cs_m_s);
    o["eta_peak_pairs"] = r.eta_peak_pairs;
    o["eta_energy_pairs"] = r.eta_energy_pairs;
    o["eta_peak_mean"] = r.eta_peak_mean;
    o["eta_energy_mean"] = r.eta_energy_mean;
    o["mean_spacing_m"] = r.mean_spacing_m;
    o["alpha_per_m"] = r.alpha_per_m;
    o["q"] = r.q;
    o["theory"] = {{"paper_eq_2_13", r.theory.paper_eq_2_13},
                   {"paper_eq_2_13_note", "paper-compatible: bare numbers kn = ks = 1, m = 2500 (dimensionally a rate)"},
                   {"paper_eq_3_6", r.theory.paper_eq_3_6},
                   {"kelvin_voigt", {{"tau_s", r.theory.kv_tau_s},
                                     {"alpha_per_m", r.theory.kv_alpha_per_m},
                                     {"eta_energy", r.theory.kv_eta_energy},
                                     {"q", r.theory.kv_q},
                                     {"normal_energy_share", r.theory.normal_energy_share},
                                     {"tau_n_per_dp_nratio_s", r.theory.kv_tau_n_per_unit_dp_nratio_s}}},
                   {"kv_eta_energy_pairs", r.theory.kv_eta_energy_pairs},
                   {"kv_eta_energy_at_gauges", opt(r.theory.kv_eta_energy_at_gauges)},
                   {"kv_eta_energy_at_gauges_pairs", r.theory.kv_eta_energy_at_gauges_pairs},
                   {"chain_exact_eta_energy", opt(r.theory.chain_eta_energy)},
                   {"chain_exact_eta_energy_pairs", r.theory.chain_eta_energy_pairs},
                   {"beta_chain", r.theory.beta_chain}};
    const WaveDiagnostics& g = r.diagnostics;
    o["diagnostics"] = {{"particles_per_wavelength", g.particles_per_wavelength},
                        {"wavelength_over_length", g.wavelength_over_length},
                        {"cutoff_frequency_hz", g.cutoff_frequency_hz},
                        {"overdamped_above_dp_nratio", g.overdamped_beta_n},
                        {"reflected_energy_fraction", g.reflected_energy_fraction},
                        {"impedance_mismatch_energy", g.impedance_mismatch_energy},
                        {"contacts_opened_fraction", g.contacts_opened_fraction},
                        {"energy_input_j", g.energy_input_j},
                        {"energy_dashpot_j", g.energy_dashpot_j},
                        {"energy_absorbed_j", g.energy_absorbed_j},
                        {"energy_slip_j", g.energy_slip_j},
                        {"energy_ledger_residual", g.energy_ledger_residual},
                        {"ambient_velocity_m_s", g.ambient_velocity_m_s},
                        {"numerical_energy_error", g.numerical_energy_error},
                        {"reflected_share_at_gauges", g.reflected_share_at_gauges},
                        {"superposition_bound", g.superposition_bound},
                        {"transverse_energy_spread", g.transverse_energy_spread},
                        {"cp_unscaled_m_s", opt(g.cp_unscaled_m_s)}};
    json gauges = json::array();
    for (const auto& h : r.gauges) {
        json gj = {{"name", h.name}, {"position_m", h.position}, {"offset_m", h.offset},
                   {"disks", h.disks}, {"arrival_s", opt(h.arrival_s)}, {"peak_m_s", h.peak_m_s}};
        if (out.histories) {
            std::vector<double> vl, vt;
            for (std::size_t k = 0; k < h.v_long.size(); k += static_cast<std::size_t>(out.history_stride)) {
                vl.push_back(h.v_long[k]);
                vt.push_back(h.v_trans[k]);
            }
            gj["v_long_m_s"] = vl;
            gj["v_trans_m_s"] = vt;
        }
        gauges.push_back(gj);
    }
    o["gauges"] = gauges;
    if (out.histories) {
        // The gauges' time axis [s] since the pulse started (the arrival picks use the same axis).
        const auto stride = static_cast<std::size_t>(out.history_stride);
        std::vector<double> t(r.gauges.empty() ? 0 : (r.gauges[0].v_long.size() + stride - 1) / stride);
        for (std::size_t k = 0; k < t.size(); ++k)
            t[k] = static_cast<double>(k * stride) * r.sample_interval_s;
        o["history_time_s"] = t;
    }
    o["snapshots"] = snapshots_to_json(r.snapshots);
    o["warnings"] = r.warnings;
    o["specimen_warnings"] = r.specimen_warnings;
    return o;
}

WavePoint wave_point_from_json(const json& r) {
    if (!r.is_object() || !r.contains("eta_peak_mean"))
        throw RunError("a child result is not a wave result");
    WavePoint p;
    p.dp_nratio = number_at(r, "dp_nratio");
    p.eta_peak = number_at(r, "eta_peak_mean");
    p.eta_energy = number_at(r, "eta_energy_mean");
    p.cp_m_s = number_at(r, "cp_m_s");
    p.boundary_cp_m_s = number_at(r, "boundary_cp_m_s");
    p.mean_spacing_m = number_at(r, "mean_spacing_m");
    if (r.contains("theory") && r["theory"].contains("kelvin_voigt")) {
        const json& kv = r["theory"]["kelvin_voigt"];
        p.kv_eta_energy = number_at(kv, "eta_energy");
        p.normal_energy_share = number_at(kv, "normal_energy_share");
        p.kv_tau_n_per_unit_dp_nratio_s = number_at(kv, "tau_n_per_dp_nratio_s");
    }
    p.cs_m_s = number_at(r, "cs_m_s");
    if (r.contains("diagnostics")) p.numerical_energy_error = number_at(r["diagnostics"], "numerical_energy_error");
    if (r.contains("warnings") && r["warnings"].is_array()) p.warnings = r["warnings"].size();
    return p;
}

// ---- sweep ----------------------------------------------------------------------------------

SweepDef sweep_def_from_json(const json& params) {
    FieldErrors errors;
    SweepDef d;
    d.wave = wave_preset_of(params, errors);
    read_object(sweep_table(), params, "", d, errors, {"fidelity"});
    core_validate(errors, [&] { validate(d); });
    throw_if_any(errors);
    return d;
}

json sweep_def_to_json(const SweepDef& d) {
    json o = json::object();
    write_object(sweep_table(), d, o);
    return o;
}

json describe_sweep() {
    SweepDef d;
    d.wave = wave_preset(Fidelity::standard);
    return describe_inputs(sweep_table(), d);
}

json sweep_result_to_json(const SweepResult& r) {
    json rows = json::array();
    for (const auto& x : r.rows)
        rows.push_back({{"dp_nratio", x.dp_nratio}, {"eta_peak", x.eta_peak}, {"eta_energy", x.eta_energy},
                        {"paper_eq_2_13", x.paper_eq_2_13}, {"paper_eq_3_6", x.paper_eq_3_6},
                        {"consistency_2_13", x.consistency_2_13}, {"consistency_3_6", x.consistency_3_6},
                        {"kv_eta_energy", x.kv_eta_energy}, {"kv_consistency", x.kv_consistency}});
    return {{"scene", "sweep"}, {"eta0_peak", opt(r.eta0_peak)}, {"eta0_energy", opt(r.eta0_energy)},
            {"cp_m_s", opt(r.cp_m_s)}, {"points_done", r.done}, {"points_total", r.total}, {"rows", rows},
            {"notes", "consistency = theory / simulated (peak, Eq. 3.5); paper_eq_* are paper-compatible "
                      "(bare numbers); kv_* is the Kelvin-Voigt estimator on the model's contacts"}};
}

Plan plan_sweep(const json& params, const std::vector<json>& children) {
    const SweepDef d = sweep_def_from_json(params);
    const std::vector<double> values = sweep_values(d);
    std::vector<WavePoint> points;
    for (std::size_t k = 0; k < children.size(); ++k) {
        WavePoint p = wave_point_from_json(children[k]);
        p.dp_nratio = values[k];
        points.push_back(p);
    }
    Plan plan;
    plan.partial = sweep_result_to_json(summarize_sweep(d, points));
    if (children.size() == values.size()) {
        plan.result = plan.partial;
        return plan;
    }
    const WaveOutput out{false, 1};  // children keep their summaries, not the histories
    for (const WaveDef& w : sweep_runs_to_start(d, points))
        plan.next.push_back({{"scene", "wave"}, {"params", wave_def_to_json(w, out)}});
    return plan;
}

// ---- calibrate ------------------------------------------------------------------------------

CalibrateDef calibrate_def_from_json(const json& params) {
    FieldErrors errors;
    CalibrateDef d;
    d.wave = wave_preset_of(params, errors);
    read_object(calibrate_table(), params, "", d, errors, {"fidelity"});
    core_validate(errors, [&] { validate(d); });
    throw_if_any(errors);
    return d;
}

json calibrate_def_to_json(const CalibrateDef& d) {
    json o = json::object();
    write_object(calibrate_table(), d, o);
    return o;
}

json describe_calibrate() {
    CalibrateDef d;
    d.wave = wave_preset(Fidelity::standard);
    return describe_inputs(calibrate_table(), d);
}

json calibrate_result_to_json(const CalibrateResult& r) {
    json h = json::array();
    for (const auto& s : r.history) h.push_back({{"dp_nratio", s.dp_nratio}, {"eta", s.eta}});
    return {{"scene", "calibrate"}, {"status", to_string(r.status)}, {"reason", r.reason},
            {"beta_n", opt(r.beta_n)}, {"eta_target", r.eta_target}, {"eta_target_model", r.eta_target_model},
            {"eta_achieved", opt(r.eta_achieved)}, {"best_beta_n", opt(r.best_beta_n)}, {"best_eta", opt(r.best_eta)},
            {"eta0", opt(r.eta0)},
            {"first_guess_paper_eq_3_6", opt(r.first_guess_paper)}, {"first_guess_kelvin_voigt", opt(r.first_guess_kv)},
            {"iterations", r.iterations}, {"history", h}};
}

Plan plan_calibrate(const json& params, const std::vector<json>& children) {
    const CalibrateDef d = calibrate_def_from_json(params);
    std::vector<WavePoint> done;
    for (const auto& c : children) done.push_back(wave_point_from_json(c));
    const CalibratePlan step = calibrate_step(d, done);
    Plan plan;
    plan.partial = calibrate_result_to_json(step.result);
    if (step.next) {
        plan.next.push_back({{"scene", "wave"}, {"params", wave_def_to_json(*step.next, WaveOutput{false, 1})}});
    } else {
        plan.result = plan.partial;
    }
    return plan;
}

// ---- wave_knobs -----------------------------------------------------------------------------

WaveKnobsDef wave_knobs_def_from_json(const json& params) {
    FieldErrors errors;
    WaveKnobsDef d;
    d.wave = wave_preset_of(params, errors);
    read_object(wave_knobs_table(), params, "", d, errors, {"fidelity"});
    core_validate(errors, [&] { validate(d); });
    throw_if_any(errors);
    return d;
}

json wave_knobs_def_to_json(const WaveKnobsDef& d) {
    json o = json::object();
    write_object(wave_knobs_table(), d, o);
    return o;
}

json describe_wave_knobs() {
    WaveKnobsDef d;
    d.wave = wave_preset(Fidelity::standard);
    return describe_inputs(wave_knobs_table(), d);
}

json wave_knobs_result_to_json(const WaveKnobsResult& r) {
    json rows = json::array();
    for (const KnobRow& x : r.rows)
        rows.push_back({{"knob", x.knob}, {"value", x.value}, {"cp_m_s", x.cp_m_s}, {"cs_m_s", x.cs_m_s},
                        {"travel_l1_ln_ms", x.travel_ms}, {"eta_peak", x.eta_peak}, {"eta_energy", x.eta_energy},
                        {"max_numerical_energy_error", x.max_numerical_error}, {"warnings", x.warnings}});
    return {{"scene", "wave_knobs"}, {"dp_nratio_values", r.dp_nratio}, {"rows", rows},
            {"runs_done", r.done}, {"runs_total", r.total},
            {"notes", "one knob varied from the base per row; eta_peak / eta_energy per dp_nratio_values "
                      "(Eq. 3.5 / Eq. 2.12, mean over adjacent L pairs); C_p and C_s from the row's first run"}};
}

Plan plan_wave_knobs(const json& params, const std::vector<json>& children) {
    const WaveKnobsDef d = wave_knobs_def_from_json(params);
    const std::vector<WaveDef> runs = knob_runs(d);
    std::vector<WavePoint> points;
    for (const json& c : children) points.push_back(wave_point_from_json(c));
    Plan plan;
    plan.partial = wave_knobs_result_to_json(summarize_knobs(d, points));
    if (children.size() == runs.size()) {
        plan.result = plan.partial;
        return plan;
    }
    // Every run is independent (each probes its own model): all start at once.
    if (children.empty())
        for (const WaveDef& w : runs)
            plan.next.push_back({{"scene", "wave"}, {"params", wave_def_to_json(w, WaveOutput{false, 1})}});
    return plan;
}

}  // namespace demcal::io
