#include "io/scene_registry.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/engine/plausibility.h"
#include "core/error.h"
#include "core/scenes/specimen_cache.h"
#include "io/custom_json.h"
#include "io/genesis_json.h"
#include "io/static_json.h"
#include "io/ucs_json.h"
#include "io/wave_json.h"

#include <exception>
#include <mutex>
#include <thread>

namespace demcal::io {

namespace {

// One row per scene kind: how to resolve (validate + defaults), cost and run it.
struct SceneEntry {
    SceneInfo info;
    json (*resolve)(const json& params);                 // throws InputError
    json (*describe)();                                  // the inputs, from the table
    double (*cost)(const json& params);                  // particles x steps
    json (*run)(const json& params, const RunContext&);  // leaf scenes
    Plan (*plan)(const json& params, const std::vector<json>& children);  // composites
    UnusualInputs (*unusual)(const json& params);        // rock plausibility; null: not a rock test
};

// ---- plausibility: the core's checks over each scene's definition ---------------------------

UnusualInputs specimen_unusual(const SpecimenDef& s) {
    UnusualInputs u = unusual_model_inputs(s.model, "");
    check_plausible_confinement(s.confining_stress, "/confining_stress", s.model, u);
    return u;
}
UnusualInputs wave_unusual(const WaveDef& w) { return specimen_unusual(w.specimen); }
UnusualInputs unusual_genesis(const json& p) { return specimen_unusual(genesis_def_from_json(p).specimen); }
UnusualInputs unusual_ucs(const json& p) {
    const UcsDef d = ucs_def_from_json(p);
    UnusualInputs u = specimen_unusual(d.specimen);
    check_plausible_modulus(d.platen_emod, "/platen_emod", u);
    return u;
}
UnusualInputs unusual_biaxial(const json& p) {
    const BiaxialDef d = biaxial_def_from_json(p);
    UnusualInputs u = specimen_unusual(d.specimen);
    check_plausible_modulus(d.platen_emod, "/platen_emod", u);
    check_plausible_modulus(d.side_wall_emod, "/side_wall_emod", u);
    for (std::size_t k = 0; k < d.confining_pa.size(); ++k)
        check_plausible_confinement(d.confining_pa[k], "/confining_pa/" + std::to_string(k), d.specimen.model, u);
    return u;
}
UnusualInputs unusual_brazilian(const json& p) {
    const BrazilianDef d = brazilian_def_from_json(p);
    UnusualInputs u = specimen_unusual(d.specimen);
    check_plausible_modulus(d.platen_emod, "/platen_emod", u);
    return u;
}
UnusualInputs unusual_calibrate_static(const json& p) {
    const CalibrateStaticDef d = calibrate_static_def_from_json(p);
    UnusualInputs u = specimen_unusual(d.ucs.specimen);
    for (const StaticTarget& t : d.targets) {
        const std::string field = std::string("/targets/") + to_string(t.property);
        if (t.property == StaticProperty::youngs_pa) check_plausible_modulus(t.value, field, u);
        if (t.property == StaticProperty::ucs_pa || t.property == StaticProperty::tensile_strength_pa)
            check_plausible_strength(t.value, field, u);
    }
    return u;
}
UnusualInputs unusual_wave(const json& p) { return wave_unusual(wave_def_from_json(p)); }
UnusualInputs unusual_sweep(const json& p) { return wave_unusual(sweep_def_from_json(p).wave); }
UnusualInputs unusual_calibrate(const json& p) { return wave_unusual(calibrate_def_from_json(p).wave); }
UnusualInputs unusual_wave_knobs(const json& p) { return wave_unusual(wave_knobs_def_from_json(p).wave); }

json resolve_custom(const json& p) { return custom_def_to_json(custom_def_from_json(p)); }

double cost_custom(const json& p) {
    const CustomDef d = custom_def_from_json(p);
    double steps = static_cast<double>(d.steps);
    if (steps == 0.0) {
        const World w = build_world(d);
        steps = std::ceil(d.duration / w.timestep());
    }
    return steps * static_cast<double>(d.disks.size());
}

json run_custom_json(const json& p, const RunContext& ctx) {
    return custom_result_to_json(run_custom(custom_def_from_json(p), ctx));
}

json resolve_wave(const json& p) {
    WaveOutput out;
    const WaveDef d = wave_def_from_json(p, &out);
    return wave_def_to_json(d, out);
}
double cost_wave(const json& p) { return estimate_wave_cost(wave_def_from_json(p)); }
json run_wave_json(const json& p, const RunContext& ctx) {
    WaveOutput out;
    const WaveDef d = wave_def_from_json(p, &out);
    return wave_result_to_json(run_wave(d, ctx), out);
}
json resolve_sweep(const json& p) { return sweep_def_to_json(sweep_def_from_json(p)); }
double cost_sweep(const json& p) {
    const SweepDef d = sweep_def_from_json(p);
    double total = 0.0;
    for (double b : sweep_values(d)) total += estimate_wave_cost(sweep_point(d, b, std::nullopt));
    return total;
}
json resolve_calibrate(const json& p) { return calibrate_def_to_json(calibrate_def_from_json(p)); }
double cost_calibrate(const json& p) {
    const CalibrateDef d = calibrate_def_from_json(p);
    WaveDef w = d.wave;
    w.specimen.model.linear.dp_nratio = d.beta_max;  // the most expensive run it may ask for
    return d.max_runs * estimate_wave_cost(w);
}

json resolve_wave_knobs(const json& p) { return wave_knobs_def_to_json(wave_knobs_def_from_json(p)); }
double cost_wave_knobs(const json& p) {
    double total = 0.0;
    for (const WaveDef& w : knob_runs(wave_knobs_def_from_json(p))) total += estimate_wave_cost(w);
    return total;
}

const std::vector<SceneEntry>& table() {
    static const std::vector<SceneEntry> t = {
        {{"custom", "Custom DEM run",
          "Disks, walls, contact model, bonds, periodicity, duration and recording listed "
          "explicitly; the engine's verification scene.",
          false},
         resolve_custom, describe_custom, cost_custom, run_custom_json, nullptr, nullptr},
        // -- genesis and ucs rows (io/genesis_json.h, io/ucs_json.h) --
        {{"genesis", "Bonded specimen genesis",
          "P&C 2004 genesis of a bonded disk specimen (uniform diameters, target porosity, isotropic "
          "stress by radius scaling, floater elimination, bonds, vessel removal): particle count, "
          "porosity, coordination, bonds, floaters, locked-in stress. Cached by parameters and seed.",
          false},
         resolve_genesis, describe_genesis, cost_genesis, run_genesis_json, nullptr, unusual_genesis},
        {{"ucs", "Uniaxial compression test",
          "The paper's UCS test: frictionless 100 GPa platens at 0.05 1/s on a generated specimen; "
          "UCS, Young's modulus, Poisson's ratio, peak strain, cracks, the stress-strain-lateral curve "
          "and a quasi-static check.",
          false},
         resolve_ucs, describe_ucs, cost_ucs, run_ucs_json, nullptr, unusual_ucs},
        // -- biaxial, brazilian and calibrate_static rows (io/static_json.h) --
        {{"biaxial", "Biaxial compression test",
          "Servo side walls hold each confining stress (default 1, 5, 10 MPa) while the platens load at the "
          "UCS strain rate past the peak: peak deviator, E, nu and the curve per confinement; the "
          "Mohr-Coulomb cohesion and friction angle across them.",
          false},
         resolve_biaxial, describe_biaxial, cost_biaxial, run_biaxial_json, nullptr, unusual_biaxial},
        {{"brazilian", "Brazilian (indirect tension) test",
          "A disk carved from a square packing (default D 50 mm) compressed between two platens: tensile "
          "strength 2 F_peak / (pi D t), the force curve and the crack count.",
          false},
         resolve_brazilian, describe_brazilian, cost_brazilian, run_brazilian_json, nullptr,
         unusual_brazilian},
        {{"calibrate_static", "Static micro-parameter calibration",
          "Finds emod (= pb_emod), kratio (= pb_kratio), pb_ten, pb_coh, pb_fa (or the chosen free set) whose UCS, "
          "E, nu, friction angle and tensile strength match targets: scaling laws first, then damped Newton "
          "steps on log-parameters with a Jacobian from the runs made; ucs, biaxial and brazilian children.",
          true},
         resolve_calibrate_static, describe_calibrate_static, cost_calibrate_static, nullptr, plan_calibrate_static,
         unusual_calibrate_static},
        // -- wave, sweep and calibrate rows (io/wave_json.h) --
        {{"wave", "Elastic P-wave test",
          "A 1 - cos velocity pulse through a bonded model (chain, periodic strip or the paper's "
          "block) with a viscous far boundary: gauge histories, wave speed, energy attenuation "
          "(Eq. 3.5 and Eq. 2.12), the paper's and a Kelvin-Voigt theory, resolution diagnostics.",
          false},
         resolve_wave, describe_wave, cost_wave, run_wave_json, nullptr, unusual_wave},
        {{"sweep", "dp_nratio sweep",
          "Runs the wave test over a list of dp_nratio values (the paper: 0, 0.01 ... 0.99) on one "
          "specimen: eta(beta_n), the paper's theory curves and their consistency.",
          true},
         resolve_sweep, describe_sweep, cost_sweep, nullptr, plan_sweep, unusual_sweep},
        {{"calibrate", "dp_nratio calibration",
          "Finds the dp_nratio whose simulated attenuation matches a target: beta_n = 0 for eta_0, "
          "first guesses from the paper's Eq. 3.6 inverse and a Kelvin-Voigt estimator, then a "
          "bracketing root finder on simulated eta.",
          true},
         resolve_calibrate, describe_calibrate, cost_calibrate, nullptr, plan_calibrate, unusual_calibrate},
        {{"wave_knobs", "Speed-for-accuracy knobs of the wave test",
          "Varies one knob at a time from a base wave run - density_scale, local_damping, particle size, "
          "the viscous boundary's mismatch, the pulse frequency - and runs each at a few dp_nratio values: "
          "eta_0, eta(beta_n), C_p, C_s and the gauge travel time per row (issue 17).",
          true},
         resolve_wave_knobs, describe_wave_knobs, cost_wave_knobs, nullptr, plan_wave_knobs,
         unusual_wave_knobs},
    };
    return t;
}

const SceneEntry& entry(std::string_view scene) {
    for (const auto& e : table())
        if (e.info.id == scene) return e;
    throw InputError("/scene", "unknown scene \"" + std::string(scene) + "\"");
}

// params with model_from applied (custom takes its model under "contact": no model_from) and
// allow_unusual taken out (the registry's business, not the scene's table).
json prepared(std::string_view scene, const json& params) {
    if (scene == "custom" || !params.is_object()) return params;
    if (!params.contains("model_from") && !params.contains("allow_unusual")) return params;
    json p = params.contains("model_from") ? apply_model_from(params) : params;
    p.erase("allow_unusual");
    return p;
}

const char* const allow_unusual_key = "allow_unusual";

// A finding as a validation error: the pointer, the message and how to run it anyway.
FieldErrors as_errors(const UnusualInputs& unusual) {
    FieldErrors e;
    for (const UnusualInput& u : unusual)
        e.push_back({u.field, u.message + " (set \"allow_unusual\": true to run it anyway)"});
    return e;
}

}  // namespace

const std::vector<std::string>& model_from_keys() {
    static const std::vector<std::string> keys = {"emod",   "kratio", "fric",      "pb_emod", "pb_kratio", "pb_rmul",
                                                  "pb_mcf", "pb_ten", "pb_ten_sd", "pb_coh",  "pb_coh_sd", "pb_fa"};
    return keys;
}

json apply_model_from(const json& params) {
    json out = params;
    const json source = out["model_from"];
    out.erase("model_from");
    if (source.is_string())
        throw InputError("/model_from", "a job id needs the server; here give the parameter object (the "
                                        "\"parameters\" of a calibrate_static result)");
    if (!source.is_object()) throw InputError("/model_from", "must be an object of contact-model parameters");
    for (const auto& [k, v] : source.items()) {
        const auto& keys = model_from_keys();
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) continue;  // e.g. dp_nratio: the scene's own
        if (!v.is_number()) throw InputError("/model_from/" + k, "must be a number");
        if (!out.contains(k)) out[k] = v;
    }
    return out;
}

const std::vector<SceneInfo>& scene_kinds() {
    static const std::vector<SceneInfo> kinds = [] {
        std::vector<SceneInfo> k;
        for (const auto& e : table()) k.push_back(e.info);
        return k;
    }();
    return kinds;
}

const SceneInfo* find_scene(std::string_view id) {
    for (const auto& e : table())
        if (e.info.id == id) return &e.info;
    return nullptr;
}

std::vector<FieldError> validate(std::string_view scene, const json& params) {
    try {
        const SceneEntry& e = entry(scene);
        if (e.unusual && params.is_object() && params.contains(allow_unusual_key) &&
            !params[allow_unusual_key].is_boolean())
            return {{"/allow_unusual", "must be true or false (got " + params[allow_unusual_key].dump() + ")"}};
        e.resolve(prepared(scene, params));
        if (!allows_unusual(scene, params)) return as_errors(unusual_inputs(scene, params));
    } catch (const InvalidInputs& e) {
        return e.errors();
    } catch (const InputError& e) {
        return {{e.field(), e.message()}};
    }
    return {};
}

bool allows_unusual(std::string_view scene, const json& params) {
    if (!entry(scene).unusual) return false;
    return params.is_object() && params.contains(allow_unusual_key) && params[allow_unusual_key].is_boolean() &&
           params[allow_unusual_key].get<bool>();
}

UnusualInputs unusual_inputs(std::string_view scene, const json& params) {
    const SceneEntry& e = entry(scene);
    return e.unusual ? e.unusual(prepared(scene, params)) : UnusualInputs{};
}

void add_unusual_warnings(std::string_view scene, const json& params, json& result) {
    if (!allows_unusual(scene, params) || !result.is_object()) return;
    const UnusualInputs unusual = unusual_inputs(scene, params);
    if (unusual.empty()) return;
    json list = json::array(), warnings = json::array();
    for (const UnusualInput& u : unusual) {
        list.push_back({{"pointer", u.field}, {"message", u.message}});
        warnings.push_back("UNUSUAL INPUT (run with allow_unusual): " + u.message);
    }
    if (result.contains("warnings") && result["warnings"].is_array())
        for (const auto& w : result["warnings"]) warnings.push_back(w);
    result["warnings"] = std::move(warnings);
    result["unusual_inputs"] = std::move(list);
}

json describe_inputs(std::string_view scene) {
    const SceneEntry& e = entry(scene);
    json d = e.describe();
    if (e.unusual)
        d[allow_unusual_key] = {
            {"title", allow_unusual_key},
            {"description", "run although a modulus, strength or confining stress is implausible for rock (a likely "
                            "unit mistake); the result then carries a warning per finding"},
            {"schema", {{"type", "boolean"}, {"default", false}}},
            {"minOccurs", 0},
            {"maxOccurs", 1}};
    return d;
}

namespace {

// The cache file's name without its extension ("specimen-<16 hex digits>"): short, and what a
// user finds in the cache directory.
std::string cache_name(const SpecimenDef& d) {
    return std::filesystem::path(specimen_cache_path(".", demcal::specimen_cache_key(d))).stem().string();
}

}  // namespace

std::optional<std::string> specimen_cache_key(std::string_view scene, const json& params) {
    auto wave_key = [](const WaveDef& w) -> std::optional<std::string> {
        if (w.geometry == WaveGeometry::chain) return std::nullopt;
        return cache_name(wave_specimen(w));
    };
    if (scene == "genesis") return cache_name(genesis_def_from_json(params).specimen);
    if (scene == "ucs") return cache_name(ucs_def_from_json(params).specimen);
    if (scene == "wave") return wave_key(wave_def_from_json(params));
    if (scene == "sweep") return wave_key(sweep_def_from_json(params).wave);
    if (scene == "calibrate") return wave_key(calibrate_def_from_json(params).wave);
    return std::nullopt;
}

json resolved_params(std::string_view scene, const json& params) {
    json r = entry(scene).resolve(prepared(scene, params));
    if (allows_unusual(scene, params)) r[allow_unusual_key] = true;  // so the provenance reruns the job
    return r;
}

double estimate_cost(std::string_view scene, const json& params) { return entry(scene).cost(prepared(scene, params)); }

namespace {

// The specimen a static test packs (its genesis warnings are computed from the stats its result
// reports); the wave scene reports its own from the core.
std::optional<SpecimenDef> static_specimen(std::string_view scene, const json& params) {
    if (scene == "ucs") return ucs_def_from_json(params).specimen;
    if (scene == "biaxial") return biaxial_def_from_json(params).specimen;
    if (scene == "brazilian") return brazilian_def_from_json(params).specimen;
    return std::nullopt;
}

SpecimenStats stats_from_json(const json& s) {
    SpecimenStats st;
    st.particles = s.value("particles", std::size_t{0});
    st.porosity = s.value("porosity", 0.0);
    st.floaters = s.value("floaters", std::size_t{0});
    return st;
}

// Each warning once, in order of first appearance.
void append_unique(json& list, const json& more) {
    if (!more.is_array()) return;
    for (const auto& w : more)
        if (std::find(list.begin(), list.end(), w) == list.end()) list.push_back(w);
}

}  // namespace

void add_specimen_warnings(std::string_view scene, const json& params, json& result) {
    if (!result.is_object() || result.contains("specimen_warnings")) return;
    if (!result.contains("specimen") || !result["specimen"].is_object()) return;
    const auto def = static_specimen(scene, prepared(scene, params));
    if (!def) return;
    result["specimen_warnings"] = specimen_warnings(*def, stats_from_json(result["specimen"]));
}

json run_leaf(std::string_view scene, const json& params, const RunContext& ctx) {
    const SceneEntry& e = entry(scene);
    if (!e.run) throw InputError("/scene", std::string(scene) + " is a composite scene: use plan()");
    json r = e.run(prepared(scene, params), ctx);
    add_specimen_warnings(scene, params, r);
    return r;
}

Plan plan(std::string_view scene, const json& params, const std::vector<json>& children) {
    const SceneEntry& e = entry(scene);
    if (!e.plan) throw InputError("/scene", std::string(scene) + " is a leaf scene: use run_leaf()");
    Plan p = e.plan(prepared(scene, params), children);
    // The children run the same unusual model: they inherit the permission.
    if (allows_unusual(scene, params))
        for (json& child : p.next) child["params"][allow_unusual_key] = true;
    // The children's specimen warnings once (a sweep's hundred runs share one specimen).
    json specimen = json::array();
    for (const json& c : children)
        if (c.is_object() && c.contains("specimen_warnings")) append_unique(specimen, c["specimen_warnings"]);
    if (!specimen.empty()) {
        if (p.partial.is_object()) p.partial["specimen_warnings"] = specimen;
        if (p.result && p.result->is_object()) (*p.result)["specimen_warnings"] = specimen;
    }
    return p;
}

json run_scene(std::string_view scene, const json& params, const RunContext& ctx) {
    const SceneEntry& e = entry(scene);
    if (e.run) return run_leaf(scene, params, ctx);
    // Composite: drive plan() in-process. The children of one plan step are independent: they
    // run on ctx.threads worker threads of one OpenMP thread each (the io layer, not the core,
    // owns these threads), results kept in plan order.
    std::vector<json> done;
    for (;;) {
        Plan p = plan(scene, params, done);
        if (p.result) return *p.result;
        if (p.next.empty()) throw RunError(std::string(scene) + ": plan returned neither work nor a result");
        const std::size_t n = p.next.size();
        std::vector<json> results(n);
        std::vector<std::exception_ptr> errors(n);
        std::size_t next_index = 0, finished = 0;
        std::mutex mutex;
        RunContext child_ctx = ctx;
        child_ctx.threads = 1;
        child_ctx.progress = nullptr;
        auto worker = [&] {
            for (;;) {
                std::size_t k;
                {
                    std::lock_guard lock(mutex);
                    if (next_index == n) return;
                    k = next_index++;
                }
                try {
                    if (ctx.cancelled()) throw Cancelled();
                    results[k] = run_leaf(p.next[k].at("scene").get<std::string>(), p.next[k].at("params"), child_ctx);
                } catch (...) {
                    errors[k] = std::current_exception();
                }
                std::lock_guard lock(mutex);
                ++finished;
                ctx.report(static_cast<double>(done.size() + finished) /
                               static_cast<double>(done.size() + n),
                           std::string(scene) + ": " + std::to_string(done.size() + finished) + " runs done");
            }
        };
        const std::size_t workers = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, ctx.threads)));
        if (workers <= 1) {
            worker();
        } else {
            std::vector<std::thread> pool;
            for (std::size_t t = 0; t < workers; ++t) pool.emplace_back(worker);
            for (auto& t : pool) t.join();
        }
        for (std::size_t k = 0; k < n; ++k) {
            if (errors[k]) std::rethrow_exception(errors[k]);
            done.push_back(std::move(results[k]));
        }
    }
}

}  // namespace demcal::io
