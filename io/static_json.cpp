#include "io/static_json.h"

#include <cmath>

#include "core/error.h"
#include "io/genesis_json.h"
#include "io/model_json.h"
#include "io/snapshot_json.h"
#include "io/ucs_json.h"

namespace demcal::io {

using nlohmann::json;

namespace {

std::vector<double> number_list(ObjectReader& r, const std::string& key, std::vector<double> fallback) {
    const json* v = r.get(key);
    if (!v) return fallback;
    if (!v->is_array()) throw InputError(r.pointer(key), "must be a list of numbers");
    std::vector<double> out;
    for (std::size_t k = 0; k < v->size(); ++k) out.push_back(as_number((*v)[k], r.pointer(key) + "/" + std::to_string(k)));
    return out;
}

// The keys a static test shares with `ucs` (fidelity, specimen, model, loading, packing,
// include_curve) are read by the ucs descriptor table; `own` lists the scene's other keys.
UcsDef common_from(const json& params, const std::vector<std::string>& own, json& rest_own, bool* curve) {
    if (!params.is_object()) throw InputError("", "params must be a JSON object");
    json common = params;
    rest_own = json::object();
    for (const auto& k : own)
        if (common.contains(k)) {
            rest_own[k] = common[k];
            common.erase(k);
        }
    UcsOutput out;
    const UcsDef u = ucs_def_from_json(common, &out);
    if (curve) *curve = out.curve;
    return u;
}

template <class Def>
void take_loading(const UcsDef& u, const json& params, Def& d) {
    d.fidelity = u.fidelity;
    d.specimen = u.specimen;
    d.local_damping = u.local_damping;
    d.platen_emod = u.platen_emod;
    d.strain_rate = u.strain_rate;
    d.ramp_fraction = u.ramp_fraction;
    if (params.contains("stop_fraction")) d.stop_fraction = u.stop_fraction;  // else the scene's default
    if (params.contains("max_strain")) d.max_strain = u.max_strain;
    d.history_interval = u.history_interval;
    d.density_scale = u.density_scale;
    d.timestep_safety = u.timestep_safety;
    d.packing = u.packing;
}

template <class Def>
json common_to_json(const Def& d, bool curve) {
    UcsDef u = ucs_preset(d.fidelity);
    u.specimen = d.specimen;
    u.local_damping = d.local_damping;
    u.platen_emod = d.platen_emod;
    u.strain_rate = d.strain_rate;
    u.ramp_fraction = d.ramp_fraction;
    u.stop_fraction = d.stop_fraction;
    u.max_strain = d.max_strain;
    u.history_interval = d.history_interval;
    u.density_scale = d.density_scale;
    u.timestep_safety = d.timestep_safety;
    u.packing = d.packing;
    json o = ucs_def_to_json(u, UcsOutput{curve});
    o.erase("lateral_method");
    o["seeds"] = d.seeds;
    return o;
}

json counts(const BondCounts& c) { return {{"tension", c.broken_tension}, {"shear", c.broken_shear}}; }


}  // namespace

// ---- shared keys --------------------------------------------------------------------------------

std::vector<std::uint64_t> read_seeds(ObjectReader& r, std::uint64_t base) {
    std::vector<std::uint64_t> seeds;
    const json* list = r.get("seeds");
    const json* count = r.get("seed_count");
    if (list && count) throw InputError("/seed_count", "give either seeds or seed_count, not both");
    if (list) {
        if (!list->is_array() || list->size() > 64) throw InputError("/seeds", "must be a list of at most 64 seeds");
        for (std::size_t k = 0; k < list->size(); ++k) {
            const json& v = (*list)[k];
            if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
                throw InputError("/seeds/" + std::to_string(k), "must be an integer >= 0");
            seeds.push_back(v.get<std::uint64_t>());
        }
    }
    if (count) {
        const std::int64_t n = r.integer("seed_count", 1, 1, 64);
        for (std::int64_t k = 0; k < n; ++k) seeds.push_back(base + static_cast<std::uint64_t>(k));
    }
    return seeds;
}

json spread_to_json(const Spread& s) { return {{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}}; }

// ---- biaxial ------------------------------------------------------------------------------------

BiaxialDef biaxial_def_from_json(const json& params, bool* curve) {
    json own;
    const UcsDef u = common_from(params, {"confining_pa", "side_wall_emod", "servo_relaxation", "confine_tolerance",
                                          "confine_max_steps", "seeds", "seed_count"}, own, curve);
    BiaxialDef d = biaxial_preset(u.fidelity);
    take_loading(u, params, d);
    d.modulus = u.modulus;
    ObjectReader r(own, "");
    d.confining_pa = number_list(r, "confining_pa", d.confining_pa);
    d.side_wall_emod = r.number("side_wall_emod", d.side_wall_emod);
    d.servo_relaxation = r.number("servo_relaxation", d.servo_relaxation);
    d.confine_tolerance = r.number("confine_tolerance", d.confine_tolerance);
    d.confine_max_steps = static_cast<int>(r.integer("confine_max_steps", d.confine_max_steps, 100, 10'000'000));
    d.seeds = read_seeds(r, d.specimen.seed);
    r.finish();
    validate(d);
    return d;
}

json biaxial_def_to_json(const BiaxialDef& d, bool curve) {
    json o = common_to_json(d, curve);
    o["modulus_method"] = to_string(d.modulus);
    o["confining_pa"] = d.confining_pa;
    o["side_wall_emod"] = d.side_wall_emod;
    o["servo_relaxation"] = d.servo_relaxation;
    o["confine_tolerance"] = d.confine_tolerance;
    o["confine_max_steps"] = d.confine_max_steps;
    return o;
}

json biaxial_result_to_json(const BiaxialResult& r, bool curve) {
    json tests = json::array();
    for (const auto& t : r.tests) {
        json j = {{"confining_pa", t.confining_pa},
                  {"peak_deviator_pa", t.peak_deviator_pa},
                  {"sigma1_at_peak_pa", t.sigma1_at_peak_pa},
                  {"sigma3_at_peak_pa", t.sigma3_at_peak_pa},
                  {"sigma3_max_error", t.sigma3_max_error},
                  {"youngs_pa", t.youngs_pa},
                  {"poisson", t.poisson},
                  {"peak_strain", t.peak_strain},
                  {"quasi_static_ratio", t.quasi_static_ratio},
                  {"cracks", counts(t.cracks)},
                  {"cracks_at_peak", counts(t.cracks_at_peak)},
                  {"stop_reason", t.stop_reason},
                  {"confine_steps", t.confine_steps},
                  {"steps", t.steps}};
        if (curve)
            j["curve"] = {{"axial_strain", t.curve.axial_strain}, {"deviator_pa", t.curve.deviator_pa},
                          {"sigma3_pa", t.curve.sigma3_pa}, {"lateral_strain", t.curve.lateral_strain},
                          {"cracks", t.curve.cracks}};
        tests.push_back(std::move(j));
    }
    json o = {{"scene", "biaxial"}, {"tests", tests}};
    o["cohesion_pa"] = r.fit ? json(r.fit->cohesion_pa) : json();
    o["friction_angle_deg"] = r.fit ? json(r.fit->friction_angle_deg) : json();
    o["fit_residual_pa"] = r.fit ? json(r.fit->residual_pa) : json();
    o["envelope_ucs_pa"] = r.fit ? json(r.fit->ucs_pa) : json();
    o["specimen"] = specimen_stats_to_json(r.specimen);
    o["genesis_wall_time_s"] = r.genesis_wall_s;
    if (r.spread)
        o["spread"] = {{"seeds", r.spread->seeds},
                       {"cohesion_pa", spread_to_json(r.spread->cohesion_pa)},
                       {"friction_angle_deg", spread_to_json(r.spread->friction_angle_deg)}};
    if (curve) o["snapshots"] = snapshots_to_json(r.snapshots);  // with the curves: what a page draws
    o["warnings"] = r.warnings;
    return o;
}

json resolve_biaxial(const json& p) {
    bool curve = true;
    const BiaxialDef d = biaxial_def_from_json(p, &curve);
    return biaxial_def_to_json(d, curve);
}

double cost_biaxial(const json& p) {
    const BiaxialDef d = biaxial_def_from_json(p);
    return static_cast<double>(estimate_particle_count(d.specimen)) *
           static_cast<double>(estimate_genesis_steps(d.specimen) + estimate_biaxial_steps(d));
}

json run_biaxial_json(const json& p, const RunContext& ctx) {
    bool curve = true;
    const BiaxialDef d = biaxial_def_from_json(p, &curve);
    return biaxial_result_to_json(run_biaxial(d, ctx), curve);
}

// ---- brazilian ----------------------------------------------------------------------------------

BrazilianDef brazilian_def_from_json(const json& params, bool* curve) {
    if (params.is_object() && (params.contains("width") || params.contains("height")))
        throw InputError(params.contains("width") ? "/width" : "/height", "is the disk's diameter here: set diameter");
    json own;
    const UcsDef u = common_from(params, {"diameter", "relax_steps", "seeds", "seed_count"}, own, curve);
    BrazilianDef d = brazilian_preset(u.fidelity);
    const double diameter = d.diameter;
    take_loading(u, params, d);
    ObjectReader r(own, "");
    d.diameter = r.number("diameter", diameter);
    d.specimen.width = d.specimen.height = d.diameter;
    d.relax_steps = static_cast<int>(r.integer("relax_steps", d.relax_steps, 0, 10'000'000));
    d.seeds = read_seeds(r, d.specimen.seed);
    r.finish();
    validate(d);
    return d;
}

json brazilian_def_to_json(const BrazilianDef& d, bool curve) {
    json o = common_to_json(d, curve);
    o.erase("width");
    o.erase("height");
    o.erase("modulus_method");
    o["diameter"] = d.diameter;
    o["relax_steps"] = d.relax_steps;
    return o;
}

json brazilian_result_to_json(const BrazilianResult& r, bool curve) {
    json o = {{"scene", "brazilian"},
              {"tensile_strength_pa", r.tensile_strength_pa},
              {"peak_force_n_per_m", r.peak_force_n},
              {"diameter_m", r.diameter_m},
              {"peak_strain", r.peak_strain},
              {"particles", r.particles},
              {"quasi_static_ratio", r.quasi_static_ratio},
              {"cracks", counts(r.cracks)},
              {"cracks_at_peak", counts(r.cracks_at_peak)},
              {"stop_reason", r.stop_reason},
              {"steps", r.steps},
              {"timestep_s", r.timestep_s},
              {"specimen", specimen_stats_to_json(r.specimen)},
              {"genesis_wall_time_s", r.genesis_wall_s}};
    if (curve)
        o["curve"] = {{"axial_strain", r.curve.axial_strain}, {"force_n_per_m", r.curve.force_n},
                      {"cracks", r.curve.cracks}};
    if (r.spread) o["spread"] = {{"seeds", r.seeds}, {"tensile_strength_pa", spread_to_json(*r.spread)}};
    if (curve) o["snapshots"] = snapshots_to_json(r.snapshots);
    o["warnings"] = r.warnings;
    return o;
}

json resolve_brazilian(const json& p) {
    bool curve = true;
    const BrazilianDef d = brazilian_def_from_json(p, &curve);
    return brazilian_def_to_json(d, curve);
}

double cost_brazilian(const json& p) {
    const BrazilianDef d = brazilian_def_from_json(p);
    return static_cast<double>(estimate_particle_count(d.specimen)) *
           static_cast<double>(estimate_genesis_steps(d.specimen) + estimate_brazilian_steps(d));
}

json run_brazilian_json(const json& p, const RunContext& ctx) {
    bool curve = true;
    const BrazilianDef d = brazilian_def_from_json(p, &curve);
    return brazilian_result_to_json(run_brazilian(d, ctx), curve);
}

// ---- calibrate_static ---------------------------------------------------------------------------

namespace {

constexpr StaticProperty all_properties[] = {StaticProperty::ucs_pa, StaticProperty::youngs_pa, StaticProperty::poisson,
                                             StaticProperty::friction_angle_deg, StaticProperty::tensile_strength_pa};
constexpr MicroParameter all_parameters[] = {MicroParameter::emod,   MicroParameter::kratio, MicroParameter::pb_ten,
                                             MicroParameter::pb_coh, MicroParameter::pb_fa,  MicroParameter::fric};

std::optional<StaticProperty> property_named(const std::string& s) {
    for (auto p : all_properties)
        if (s == to_string(p)) return p;
    return std::nullopt;
}
std::optional<MicroParameter> parameter_named(const std::string& s) {
    for (auto p : all_parameters)
        if (s == to_string(p)) return p;
    return std::nullopt;
}

std::vector<StaticTarget> read_targets(ObjectReader& r) {
    const json* t = r.get("targets");
    if (!t) throw InputError("/targets", "is required: an object of target values, e.g. {\"ucs_pa\": 68.6e6}");
    if (!t->is_object() || t->empty()) throw InputError("/targets", "must be a non-empty object");
    const json* tol = r.get("tolerances");
    if (tol && !tol->is_object()) throw InputError("/tolerances", "must be an object {property: tolerance}");
    std::vector<StaticTarget> out;
    for (auto p : all_properties) {  // fixed order, whatever the JSON's
        const std::string name = to_string(p);
        if (!t->contains(name)) continue;
        StaticTarget g{p, as_number(t->at(name), "/targets/" + name), default_tolerance(p)};
        if (tol && tol->contains(name)) g.tolerance = as_number(tol->at(name), "/tolerances/" + name);
        out.push_back(g);
    }
    for (const auto& [k, v] : t->items())
        if (!property_named(k))
            throw InputError("/targets/" + k, "is not a calibration target (ucs_pa, youngs_pa, poisson, "
                                              "friction_angle_deg, tensile_strength_pa)");
    if (tol)
        for (const auto& [k, v] : tol->items())
            if (!t->contains(k)) throw InputError("/tolerances/" + k, "has no target");
    return out;
}

std::vector<FreeParameter> read_free(ObjectReader& r) {
    const json* f = r.get("free");
    if (!f) return default_free_parameters();
    const std::vector<FreeParameter> defaults = default_free_parameters();
    auto default_of = [&](MicroParameter p) {
        for (const auto& d : defaults)
            if (d.parameter == p) return d;
        return FreeParameter{p, 0.01, 10.0};  // fric
    };
    std::vector<FreeParameter> out;
    auto add = [&](const std::string& name, const json* bounds) {
        const auto p = parameter_named(name);
        if (!p) throw InputError("/free/" + name, "is not a free parameter (emod, kratio, pb_ten, pb_coh, pb_fa, fric)");
        FreeParameter fp = default_of(*p);
        if (bounds) {
            ObjectReader b(*bounds, "/free/" + name);
            fp.min = b.number("min", fp.min);
            fp.max = b.number("max", fp.max);
            b.finish();
        }
        out.push_back(fp);
    };
    if (f->is_array()) {
        for (std::size_t k = 0; k < f->size(); ++k) {
            if (!(*f)[k].is_string()) throw InputError("/free/" + std::to_string(k), "must be a parameter name");
            add((*f)[k].get<std::string>(), nullptr);
        }
    } else if (f->is_object()) {
        for (const auto& [k, v] : f->items()) add(k, &v);
    } else {
        throw InputError("/free", "must be a list of names or an object {name: {min, max}}");
    }
    return out;
}

json measurement_to_json(const StaticMeasurement& m, bool sd) {
    json o = json::object();
    for (auto p : all_properties) {
        const auto k = static_cast<std::size_t>(p);
        const auto& v = sd ? m.sd[k] : m.value[k];
        if (v) o[to_string(p)] = *v;
    }
    return o;
}

json free_to_json(const CalibrateStaticDef& d, const std::vector<double>& x) {
    json o = json::object();
    for (std::size_t k = 0; k < d.free.size() && k < x.size(); ++k) o[to_string(d.free[k].parameter)] = x[k];
    return o;
}

StaticOutcome outcome_from_json(const json& r) {
    StaticOutcome o;
    const std::string scene = r.value("scene", "");
    auto number = [&](const char* key) {
        auto it = r.find(key);
        return it != r.end() && it->is_number() ? it->get<double>() : 0.0;
    };
    if (scene == "ucs") {
        o.test = StaticTest::ucs;
        o.ucs_pa = number("ucs_pa");
        o.youngs_pa = number("youngs_pa");
        o.poisson = number("poisson");
    } else if (scene == "biaxial") {
        o.test = StaticTest::biaxial;
        auto it = r.find("friction_angle_deg");
        if (it != r.end() && it->is_number()) o.friction_angle_deg = it->get<double>();
    } else if (scene == "brazilian") {
        o.test = StaticTest::brazilian;
        o.tensile_strength_pa = number("tensile_strength_pa");
    } else {
        throw RunError("calibrate_static: a child result of scene \"" + scene + "\"");
    }
    return o;
}

json child_to_json(const StaticChild& c) {
    switch (c.test) {
        case StaticTest::ucs: return {{"scene", "ucs"}, {"params", ucs_def_to_json(c.ucs, UcsOutput{false})}};
        case StaticTest::biaxial: return {{"scene", "biaxial"}, {"params", biaxial_def_to_json(c.biaxial, false)}};
        case StaticTest::brazilian:
            return {{"scene", "brazilian"}, {"params", brazilian_def_to_json(c.brazilian, false)}};
    }
    return {};
}

}  // namespace

CalibrateStaticDef calibrate_static_def_from_json(const json& params) {
    if (!params.is_object()) throw InputError("", "params must be a JSON object");
    // The calibration's own keys; the rest is the UCS test's (its model = the starting point).
    json ucs = params;
    json own = json::object();
    for (const char* k : {"targets", "tolerances", "free", "max_runs", "seeds", "seed_count", "confining_pa", "diameter"})
        if (ucs.contains(k)) {
            own[k] = ucs[k];
            ucs.erase(k);
        }
    CalibrateStaticDef d;
    d.ucs = ucs_def_from_json(ucs);
    ObjectReader r(own, "");
    d.targets = read_targets(r);
    d.free = read_free(r);
    d.max_runs = static_cast<int>(r.integer("max_runs", d.max_runs, 1, 100));
    d.seeds = read_seeds(r, d.ucs.specimen.seed);
    d.biaxial = biaxial_preset(d.ucs.fidelity);
    d.brazilian = brazilian_preset(d.ucs.fidelity);
    d.biaxial.confining_pa = number_list(r, "confining_pa", d.biaxial.confining_pa);
    d.brazilian.diameter = r.number("diameter", d.brazilian.diameter);
    r.finish();
    // The loading of the UCS test carries over to the biaxial and Brazilian tests.
    for (auto* l : {&d.biaxial.strain_rate, &d.brazilian.strain_rate}) *l = d.ucs.strain_rate;
    for (auto* l : {&d.biaxial.local_damping, &d.brazilian.local_damping}) *l = d.ucs.local_damping;
    for (auto* l : {&d.biaxial.density_scale, &d.brazilian.density_scale}) *l = d.ucs.density_scale;
    for (auto* l : {&d.biaxial.timestep_safety, &d.brazilian.timestep_safety}) *l = d.ucs.timestep_safety;
    for (auto* l : {&d.biaxial.platen_emod, &d.brazilian.platen_emod}) *l = d.ucs.platen_emod;
    d.biaxial.history_interval = d.brazilian.history_interval = d.ucs.history_interval;
    validate(d);
    return d;
}

json calibrate_static_def_to_json(const CalibrateStaticDef& d) {
    json o = ucs_def_to_json(d.ucs, UcsOutput{false});
    o.erase("seeds");
    json targets = json::object(), tol = json::object(), free = json::object();
    for (const auto& t : d.targets) {
        targets[to_string(t.property)] = t.value;
        tol[to_string(t.property)] = t.tolerance;
    }
    for (const auto& f : d.free) free[to_string(f.parameter)] = {{"min", f.min}, {"max", f.max}};
    o["targets"] = targets;
    o["tolerances"] = tol;
    o["free"] = free;
    o["max_runs"] = d.max_runs;
    o["seeds"] = d.seeds;
    o["confining_pa"] = d.biaxial.confining_pa;
    o["diameter"] = d.brazilian.diameter;
    return o;
}

json calibrate_static_result_to_json(const CalibrateStaticDef& d, const CalibrateStaticResult& r) {
    json model = json::object();
    write_object(model_table(), r.model, model);
    json targets = json::object();
    for (const auto& t : d.targets) targets[to_string(t.property)] = {{"value", t.value}, {"tolerance", t.tolerance}};
    json history = json::array();
    for (const auto& h : r.history)
        history.push_back({{"parameters", free_to_json(d, h.parameters)}, {"measured", measurement_to_json(h.measured, false)}});
    return {{"scene", "calibrate_static"},
            {"status", to_string(r.status)},
            {"reason", r.reason},
            {"parameters", model},
            {"free_parameters", free_to_json(d, r.parameters)},
            {"targets", targets},
            {"achieved", measurement_to_json(r.achieved, false)},
            {"achieved_sd", measurement_to_json(r.achieved, true)},
            {"iterations", r.iterations},
            {"children", r.children},
            {"history", history},
            {"notes", "achieved = the best trial's macro-properties (mean over the seeds), measured on the "
                      "reference packing (platen_rig.h); parameters = its full contact model, ready for model_from"}};
}

json resolve_calibrate_static(const json& p) { return calibrate_static_def_to_json(calibrate_static_def_from_json(p)); }

double cost_calibrate_static(const json& p) {
    const CalibrateStaticDef d = calibrate_static_def_from_json(p);
    double per_trial = 0.0;
    for (const auto& c : calibrate_static_plan(d, {}).next) {
        switch (c.test) {
            case StaticTest::ucs: per_trial += static_cast<double>(estimate_particle_count(c.ucs.specimen)) *
                                               static_cast<double>(estimate_ucs_steps(c.ucs)); break;
            case StaticTest::biaxial: per_trial += static_cast<double>(estimate_particle_count(c.biaxial.specimen)) *
                                                   static_cast<double>(estimate_biaxial_steps(c.biaxial)); break;
            case StaticTest::brazilian: per_trial += static_cast<double>(estimate_particle_count(c.brazilian.specimen)) *
                                                     static_cast<double>(estimate_brazilian_steps(c.brazilian)); break;
        }
    }
    return per_trial * d.max_runs;
}

Plan plan_calibrate_static(const json& params, const std::vector<json>& children) {
    const CalibrateStaticDef d = calibrate_static_def_from_json(params);
    std::vector<StaticOutcome> done;
    for (const auto& c : children) done.push_back(outcome_from_json(c));
    const CalibrateStaticPlan step = calibrate_static_plan(d, done);
    Plan plan;
    plan.partial = calibrate_static_result_to_json(d, step.result);
    if (step.result.status != CalibrationStatus::running) {
        plan.result = plan.partial;
        return plan;
    }
    for (const auto& c : step.next) plan.next.push_back(child_to_json(c));
    return plan;
}

}  // namespace demcal::io
