#include "io/static_json.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "io/genesis_json.h"
#include "io/model_json.h"
#include "io/platen_loading_rows.h"
#include "io/snapshot_json.h"
#include "io/ucs_json.h"

namespace demcal::io {

using nlohmann::json;

namespace {

json counts(const BondCounts& c) { return {{"tension", c.broken_tension}, {"shear", c.broken_shear}}; }

// The specimen keys of the static tests: ucs's, through the scene's def.specimen.
template <class P>
Table<P> specimen_rows(const std::vector<std::string>& except = {}) {
    using R = Rows<P>;
    return concat<P>({
        {R::template choice<Fidelity>(rows::fidelity("the preset: the paper's specimen (paper, standard) or a small fast one"),
                                      [](P& p) -> Fidelity& { return p.def.fidelity; }, fidelity_names())},
        rows_except(R::template embed<SpecimenDef>(specimen_table(), [](P& p) -> SpecimenDef& { return p.def.specimen; }),
                    except),
    });
}

// ---- biaxial ------------------------------------------------------------------------------------

struct BiaxialParams {
    BiaxialDef def;
    UcsOutput output;
    std::optional<std::int64_t> seed_count;
};

Table<BiaxialParams> make_biaxial_table() {
    using R = Rows<BiaxialParams>;
    return concat<BiaxialParams>({
        specimen_rows<BiaxialParams>(),
        platen_loading_rows<BiaxialParams>(),
        {
            modulus_method_row<BiaxialParams>(),
            R::number_list({"confining_pa", "Pa", Range{0.0, 1e9, true, false},
                            "confining stress sigma_3 of each test (one test per value; >= 2 for a friction angle)"},
                           [](auto& p) -> auto& { return p.def.confining_pa; }, 16),
            R::number({"side_wall_emod", "Pa", Range{0.0, 1e13, true, false}, "side wall effective modulus"},
                      [](auto& p) -> auto& { return p.def.side_wall_emod; }),
            R::number({"servo_relaxation", "-", Range{0.0, 1.0, true, false},
                       "fraction of a side wall's stress error its servo corrects per step"},
                      [](auto& p) -> auto& { return p.def.servo_relaxation; }),
            R::number({"confine_tolerance", "-", Range{0.0, 0.5, true, true},
                       "relative wall stress error that ends the confinement stage"},
                      [](auto& p) -> auto& { return p.def.confine_tolerance; }),
            R::integer<int>({"confine_max_steps", "steps", Range{100.0, 1e7}, "step budget of the confinement stage"},
                            [](auto& p) -> auto& { return p.def.confine_max_steps; }),
        },
    });
}

const Table<BiaxialParams>& biaxial_table() {
    static const Table<BiaxialParams> t = make_biaxial_table();
    return t;
}

// ---- brazilian ----------------------------------------------------------------------------------

struct BrazilianParams {
    BrazilianDef def;
    UcsOutput output;
    std::optional<std::int64_t> seed_count;
};

Table<BrazilianParams> make_brazilian_table() {
    using R = Rows<BrazilianParams>;
    return concat<BrazilianParams>({
        specimen_rows<BrazilianParams>({"width", "height"}),  // the disk's diameter sets both
        platen_loading_rows<BrazilianParams>(),
        {
            R::number({"diameter", "m", Range{0.0, 100.0, true, false},
                       "nominal disk diameter D (carved from a square packing of side D)"},
                      [](auto& p) -> auto& { return p.def.diameter; }),
            R::integer<int>({"relax_steps", "steps", Range{0.0, 1e7}, "free relaxation of the carved disk before loading"},
                            [](auto& p) -> auto& { return p.def.relax_steps; }),
        },
    });
}

const Table<BrazilianParams>& brazilian_table() {
    static const Table<BrazilianParams> t = make_brazilian_table();
    return t;
}

}  // namespace

json spread_to_json(const Spread& s) { return {{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}}; }

// ---- biaxial ------------------------------------------------------------------------------------

BiaxialDef biaxial_def_from_json(const json& params, bool* curve) {
    FieldErrors errors;
    BiaxialParams p{biaxial_preset(read_fidelity(params, Fidelity::paper, errors)), {}, {}};
    read_object(biaxial_table(), params, "", p, errors, {"fidelity"});
    apply_seed_count(p.def.seeds, p.seed_count, p.def.specimen.seed, params, errors);
    core_validate(errors, [&] { validate(p.def); });
    throw_if_any(errors);
    if (curve) *curve = p.output.curve;
    return p.def;
}

json biaxial_def_to_json(const BiaxialDef& d, bool curve) {
    json o = json::object();
    write_object(biaxial_table(), BiaxialParams{d, UcsOutput{curve}, {}}, o);
    return o;
}

json describe_biaxial() {
    return describe_inputs(biaxial_table(), BiaxialParams{biaxial_preset(Fidelity::paper), {}, {}});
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
                  {"steps", t.steps},
                  {"timestep_s", t.timestep_s}};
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
    FieldErrors errors;
    BrazilianParams p{brazilian_preset(read_fidelity(params, Fidelity::paper, errors)), {}, {}};
    for (const char* k : {"width", "height"})
        if (params.is_object() && params.contains(k))
            errors.push_back({std::string("/") + k, "is the disk's diameter here: set diameter"});
    read_object(brazilian_table(), params, "", p, errors, {"fidelity", "width", "height"});
    apply_seed_count(p.def.seeds, p.seed_count, p.def.specimen.seed, params, errors);
    p.def.specimen.width = p.def.specimen.height = p.def.diameter;
    core_validate(errors, [&] { validate(p.def); });
    throw_if_any(errors);
    if (curve) *curve = p.output.curve;
    return p.def;
}

json brazilian_def_to_json(const BrazilianDef& d, bool curve) {
    json o = json::object();
    write_object(brazilian_table(), BrazilianParams{d, UcsOutput{curve}, {}}, o);
    return o;
}

json describe_brazilian() {
    return describe_inputs(brazilian_table(), BrazilianParams{brazilian_preset(Fidelity::paper), {}, {}});
}

json brazilian_result_to_json(const BrazilianResult& r, bool curve) {
    json o = {{"scene", "brazilian"},
              {"tensile_strength_pa", r.tensile_strength_pa},
              {"peak_force_n_per_m", r.peak_force_n},
              {"diameter_m", r.diameter_m},
              {"peak_strain", r.peak_strain},
              {"particles", r.particles},
              {"trimmed_disks", r.trimmed},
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

const char* property_unit(StaticProperty p) {
    switch (p) {
        case StaticProperty::poisson: return "-";
        case StaticProperty::friction_angle_deg: return "deg";
        default: return "Pa";
    }
}

// What the calibrate_static table reads: the calibration, the UCS test it starts from (read
// with the ucs rows: its model holds the starting micro-parameters), and the keys resolved after
// the read (tolerances need the targets, seed_count the seed).
struct CalibrateStaticParams {
    CalibrateStaticDef def;
    UcsParams ucs;
    std::map<StaticProperty, double> tolerances;
    std::optional<std::int64_t> seed_count;
};

std::string property_list() {
    std::string s;
    for (auto p : all_properties) s += std::string(s.empty() ? "" : ", ") + to_string(p);
    return s;
}
std::string parameter_list() {
    std::string s;
    for (auto p : all_parameters) s += std::string(s.empty() ? "" : ", ") + to_string(p);
    return s;
}

// {property: number} with every key a calibration target.
json property_object_schema(const char* what) {
    json s = {{"type", "object"}, {"properties", json::object()}, {"additionalProperties", false}};
    for (auto p : all_properties)
        s["properties"][to_string(p)] = {{"type", "number"},
                                         {"description", std::string(what) + " [" + property_unit(p) + "]"}};
    return s;
}

std::map<StaticProperty, double> read_property_object(const json& v, const std::string& ptr, FieldErrors& e) {
    std::map<StaticProperty, double> out;
    if (!v.is_object()) {
        e.push_back({ptr, "must be an object {property: value} of " + property_list()});
        return out;
    }
    for (const auto& [k, x] : v.items()) {
        const auto p = property_named(k);
        if (!p) {
            e.push_back({ptr + "/" + k, "is not a calibration target (" + property_list() + ")"});
        } else if (!x.is_number() || !std::isfinite(x.get<double>())) {
            e.push_back({ptr + "/" + k, "must be a finite number (got " + x.dump() + ")"});
        } else {
            out[*p] = x.get<double>();
        }
    }
    return out;
}

const ParamInfo& targets_info() {
    static const ParamInfo i{"targets", "", std::nullopt,
                             "target macro-properties {property: value}, any of ucs_pa [Pa], youngs_pa [Pa], poisson [-], "
                             "friction_angle_deg [deg], tensile_strength_pa [Pa]"};
    return i;
}
void read_targets(CalibrateStaticParams& p, const json& v, const std::string& ptr, FieldErrors& e) {
    if (v.is_object() && v.empty()) return e.push_back({ptr, "must be a non-empty object"});
    const auto values = read_property_object(v, ptr, e);
    p.def.targets.clear();
    for (const auto& [prop, value] : values) p.def.targets.push_back({prop, value, default_tolerance(prop)});  // enum order
}
std::optional<json> write_targets(const CalibrateStaticParams& p) {
    json o = json::object();
    for (const auto& t : p.def.targets) o[to_string(t.property)] = t.value;
    return o;
}

const ParamInfo& tolerances_info() {
    static const ParamInfo i{"tolerances", "", std::nullopt,
                             "tolerance per target {property: tol}: relative for ucs_pa, youngs_pa, tensile_strength_pa "
                             "(default 0.02), absolute for poisson (0.01) and friction_angle_deg (1 deg)"};
    return i;
}
void read_tolerances(CalibrateStaticParams& p, const json& v, const std::string& ptr, FieldErrors& e) {
    p.tolerances = read_property_object(v, ptr, e);
}
std::optional<json> write_tolerances(const CalibrateStaticParams& p) {
    json o = json::object();
    for (const auto& t : p.def.targets) o[to_string(t.property)] = t.tolerance;
    return o;
}

// The bounds of a free parameter.
Table<FreeParameter> make_bounds_table() {
    using R = Rows<FreeParameter>;
    return {
        R::number({"min", "", Range{0.0, 1e13, true, false}, "lower bound, in the parameter's unit"},
                  [](auto& f) -> auto& { return f.min; }),
        R::number({"max", "", Range{0.0, 1e13, true, false}, "upper bound, in the parameter's unit"},
                  [](auto& f) -> auto& { return f.max; }),
    };
}
const Table<FreeParameter>& bounds_table() {
    static const Table<FreeParameter> t = make_bounds_table();
    return t;
}

const ParamInfo& free_info() {
    static const ParamInfo i{"free", "", std::nullopt,
                             "the micro-parameters to move: a list of names (default bounds) or {name: {min, max}}; "
                             "names emod (with pb_emod), kratio (with pb_kratio), pb_ten, pb_coh, pb_fa, fric"};
    return i;
}
json free_schema() {
    json names = json::array();
    for (auto p : all_parameters) names.push_back(to_string(p));
    return {{"oneOf",
             {{{"type", "array"}, {"items", {{"type", "string"}, {"enum", names}}}},
              {{"type", "object"}, {"additionalProperties", object_schema(bounds_table())}}}}};
}
void read_free(CalibrateStaticParams& p, const json& v, const std::string& ptr, FieldErrors& e) {
    const std::vector<FreeParameter> defaults = default_free_parameters();
    auto default_of = [&](MicroParameter m) {
        for (const auto& d : defaults)
            if (d.parameter == m) return d;
        return FreeParameter{m, 0.01, 10.0};  // fric
    };
    std::vector<FreeParameter> out;
    auto add = [&](const std::string& name, const json* bounds) {
        const auto m = parameter_named(name);
        if (!m) return e.push_back({ptr + "/" + name, "is not a free parameter (" + parameter_list() + ")"});
        FreeParameter f = default_of(*m);
        if (bounds) read_object(bounds_table(), *bounds, ptr + "/" + name, f, e);
        out.push_back(f);
    };
    if (v.is_array()) {
        for (std::size_t k = 0; k < v.size(); ++k) {
            if (!v[k].is_string()) e.push_back({ptr + "/" + std::to_string(k), "must be a parameter name"});
            else add(v[k].get<std::string>(), nullptr);
        }
    } else if (v.is_object()) {
        for (const auto& [k, b] : v.items()) add(k, &b);
    } else {
        return e.push_back({ptr, "must be a list of names or an object {name: {min, max}}"});
    }
    p.def.free = std::move(out);
}
std::optional<json> write_free(const CalibrateStaticParams& p) {
    json o = json::object();
    for (const auto& f : p.def.free) o[to_string(f.parameter)] = {{"min", f.min}, {"max", f.max}};
    return o;
}

Table<CalibrateStaticParams> make_calibrate_static_table() {
    using R = Rows<CalibrateStaticParams>;
    using C = CalibrateStaticParams;
    // The UCS test's rows (their seeds are the calibration's, and no curve is kept).
    const Table<UcsParams> ucs_rows = rows_except(ucs_table(), {"seeds", "seed_count", "include_curve"});
    return concat<C>({
        R::embed<UcsParams>(ucs_rows, [](auto& p) -> auto& { return p.ucs; }),
        {
            required(R::custom(targets_info(), property_object_schema("target"), read_targets, write_targets)),
            R::custom(tolerances_info(), property_object_schema("tolerance"), read_tolerances, write_tolerances),
            R::custom(free_info(), free_schema(), read_free, write_free),
            R::integer<int>({"max_runs", "", Range{1.0, 100.0}, "trials (parameter sets run), the starting one included"},
                            [](auto& p) -> auto& { return p.def.max_runs; }),
            R::custom(seeds_info(), seeds_schema(), loading_detail::read_seeds<C>, loading_detail::write_seeds<C>),
            R::custom(seed_count_info(), number_schema(seed_count_info(), "integer"), loading_detail::read_seed_count<C>,
                      loading_detail::write_seed_count<C>),
            R::number_list({"confining_pa", "Pa", Range{0.0, 1e9, true, false},
                            "the biaxial tests' confining stresses (for friction_angle_deg; >= 2)"},
                           [](auto& p) -> auto& { return p.def.biaxial.confining_pa; }, 16),
            R::number({"diameter", "m", Range{0.0, 100.0, true, false},
                       "the Brazilian test's disk diameter (for tensile_strength_pa)"},
                      [](auto& p) -> auto& { return p.def.brazilian.diameter; }),
        },
    });
}

const Table<CalibrateStaticParams>& calibrate_static_table() {
    static const Table<CalibrateStaticParams> t = make_calibrate_static_table();
    return t;
}

// The preset of a fidelity: the UCS test's, and the biaxial and Brazilian tests' own.
CalibrateStaticParams calibrate_static_preset(Fidelity f) {
    CalibrateStaticParams p;
    p.ucs.def = ucs_preset(f);
    p.ucs.output.curve = false;
    p.def.ucs = p.ucs.def;
    p.def.biaxial = biaxial_preset(f);
    p.def.brazilian = brazilian_preset(f);
    return p;
}

// After the read: tolerances onto their targets, the seeds, and the UCS test's loading carried
// over to the biaxial and Brazilian tests.
void finish_calibrate_static(CalibrateStaticParams& p, const json& params, FieldErrors& errors) {
    CalibrateStaticDef& d = p.def;
    p.ucs.def.specimen.local_damping = p.ucs.def.local_damping;
    d.ucs = p.ucs.def;
    for (const auto& [prop, tol] : p.tolerances) {
        auto t = std::find_if(d.targets.begin(), d.targets.end(), [&](const StaticTarget& g) { return g.property == prop; });
        if (t == d.targets.end()) errors.push_back({std::string("/tolerances/") + to_string(prop), "has no target"});
        else t->tolerance = tol;
    }
    apply_seed_count(d.seeds, p.seed_count, d.ucs.specimen.seed, params, errors);
    for (auto* l : {&d.biaxial.strain_rate, &d.brazilian.strain_rate}) *l = d.ucs.strain_rate;
    for (auto* l : {&d.biaxial.local_damping, &d.brazilian.local_damping}) *l = d.ucs.local_damping;
    for (auto* l : {&d.biaxial.density_scale, &d.brazilian.density_scale}) *l = d.ucs.density_scale;
    for (auto* l : {&d.biaxial.timestep_safety, &d.brazilian.timestep_safety}) *l = d.ucs.timestep_safety;
    for (auto* l : {&d.biaxial.platen_emod, &d.brazilian.platen_emod}) *l = d.ucs.platen_emod;
    d.biaxial.history_interval = d.brazilian.history_interval = d.ucs.history_interval;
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
    FieldErrors errors;
    CalibrateStaticParams p = calibrate_static_preset(read_fidelity(params, Fidelity::paper, errors));
    read_object(calibrate_static_table(), params, "", p, errors, {"fidelity"});
    finish_calibrate_static(p, params, errors);
    core_validate(errors, [&] { validate(p.def); });
    throw_if_any(errors);
    return p.def;
}

json calibrate_static_def_to_json(const CalibrateStaticDef& d) {
    CalibrateStaticParams p;
    p.def = d;
    p.ucs = UcsParams{d.ucs, UcsOutput{false}, {}};
    json o = json::object();
    write_object(calibrate_static_table(), p, o);
    return o;
}

json describe_calibrate_static() {
    return describe_inputs(calibrate_static_table(), calibrate_static_preset(Fidelity::paper));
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

// The largest child run of a trial, not trials x children: a calibration's children are ordinary
// runs on the worker pool (one trial's in parallel), and the cap bounds what one worker runs. The
// trial count is not known in advance (it stops on convergence; max_runs bounds it), and the
// worst case over max_runs refused e.g. a fast Table 3.2 calibration whose single runs are small.
double cost_calibrate_static(const json& p) {
    const CalibrateStaticDef d = calibrate_static_def_from_json(p);
    double largest = 0.0;
    for (const auto& c : calibrate_static_plan(d, {}).next) {
        double steps = 0.0;
        const SpecimenDef* s = nullptr;
        switch (c.test) {
            case StaticTest::ucs: s = &c.ucs.specimen; steps = static_cast<double>(estimate_ucs_steps(c.ucs)); break;
            case StaticTest::biaxial:
                s = &c.biaxial.specimen;
                steps = static_cast<double>(estimate_biaxial_steps(c.biaxial));
                break;
            case StaticTest::brazilian:
                s = &c.brazilian.specimen;
                steps = static_cast<double>(estimate_brazilian_steps(c.brazilian));
                break;
        }
        // + the reference packing's genesis, which the first child of a trial may have to run
        const double particles = static_cast<double>(estimate_particle_count(*s));
        largest = std::max(largest, particles * (steps + static_cast<double>(estimate_genesis_steps(*s))));
    }
    return largest;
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
