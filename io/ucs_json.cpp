#include "io/ucs_json.h"

#include "core/error.h"
#include "io/genesis_json.h"
#include "io/model_json.h"
#include "io/json_reader.h"
#include "io/platen_loading_rows.h"
#include "io/snapshot_json.h"

namespace demcal::io {

using nlohmann::json;

namespace {

const EnumNames<LateralMethod>& lateral_names() {
    static const EnumNames<LateralMethod> n = {{"measurement_circle", LateralMethod::measurement_circle},
                                               {"gauge_particles", LateralMethod::gauge_particles}};
    return n;
}

Table<UcsParams> make_ucs_table() {
    using R = Rows<UcsParams>;
    return concat<UcsParams>({
        {R::choice<Fidelity>(rows::fidelity("the specimen's box (paper/standard 50 x 125 mm, fast 20 x 50 mm)"),
                             [](auto& p) -> auto& { return p.def.fidelity; }, fidelity_names())},
        R::embed<SpecimenDef>(specimen_table(), [](auto& p) -> auto& { return p.def.specimen; }),
        platen_loading_rows<UcsParams>(),
        {
            modulus_method_row<UcsParams>(),
            R::choice<LateralMethod>({"lateral_method", "", std::nullopt, "lateral strain feeding poisson"},
                                     [](auto& p) -> auto& { return p.def.lateral; }, lateral_names()),
        },
    });
}

}  // namespace

const Table<UcsParams>& ucs_table() {
    static const Table<UcsParams> t = make_ucs_table();
    return t;
}

UcsDef ucs_def_from_json(const json& params, UcsOutput* output) {
    FieldErrors errors;
    UcsParams p{ucs_preset(read_fidelity(params, Fidelity::paper, errors)), {}, {}};
    read_object(ucs_table(), params, "", p, errors, {"fidelity"});
    apply_seed_count(p.def.seeds, p.seed_count, p.def.specimen.seed, params, errors);
    p.def.specimen.local_damping = p.def.local_damping;  // one value for genesis and loading
    core_validate(errors, [&] { validate(p.def); });
    throw_if_any(errors);
    if (output) *output = p.output;
    return p.def;
}

json ucs_def_to_json(const UcsDef& d, const UcsOutput& output) {
    json o = json::object();
    write_object(ucs_table(), UcsParams{d, output, {}}, o);
    return o;
}

json ucs_result_to_json(const UcsResult& r, const UcsOutput& output) {
    json o;
    o["scene"] = "ucs";
    o["ucs_pa"] = r.ucs_pa;
    o["youngs_pa"] = r.youngs_pa;
    o["poisson"] = r.poisson;
    o["poisson_method"] = to_string(r.poisson_method);
    o["poisson_gauges"] = r.poisson_gauges;
    o["poisson_circle"] = r.poisson_circle;
    o["modulus_method"] = to_string(r.modulus_method);
    o["peak_strain"] = r.peak_strain;
    o["cracks"] = {{"tension", r.cracks.broken_tension}, {"shear", r.cracks.broken_shear}};
    o["cracks_at_peak"] = {{"tension", r.cracks_at_peak.broken_tension}, {"shear", r.cracks_at_peak.broken_shear}};
    o["quasi_static_ratio"] = r.quasi_static_ratio;
    o["stop_reason"] = r.stop_reason;
    o["steps"] = r.steps;
    o["timestep_s"] = r.timestep_s;
    o["time_s"] = r.time_s;
    o["width_m"] = r.width_m;
    o["height_m"] = r.height_m;
    o["specimen"] = specimen_stats_to_json(r.specimen);
    o["genesis_wall_time_s"] = r.genesis_wall_s;
    if (output.curve) {
        const UcsCurve& c = r.curve;
        o["curve"] = {{"axial_strain", c.axial_strain},
                      {"axial_stress_pa", c.axial_stress_pa},
                      {"lateral_strain", c.lateral_strain},
                      {"lateral_strain_gauges", c.lateral_strain_gauges},
                      {"lateral_strain_circle", c.lateral_strain_circle},
                      {"axial_strain_circle", c.axial_strain_circle},
                      {"cracks", c.cracks}};
    }
    o["snapshots"] = snapshots_to_json(r.snapshots);
    if (r.spread) {
        auto sp = [](const Spread& x) { return json{{"mean", x.mean}, {"sd", x.sd}, {"n", x.n}}; };
        o["spread"] = {{"seeds", r.spread->seeds}, {"ucs_pa", sp(r.spread->ucs_pa)},
                       {"youngs_pa", sp(r.spread->youngs_pa)}, {"poisson", sp(r.spread->poisson)}};
    }
    o["warnings"] = r.warnings;
    return o;
}

json describe_ucs() { return describe_inputs(ucs_table(), UcsParams{ucs_preset(Fidelity::paper), {}, {}}); }

json resolve_ucs(const json& params) {
    UcsOutput out;
    const UcsDef d = ucs_def_from_json(params, &out);
    return ucs_def_to_json(d, out);
}

double cost_ucs(const json& params) {
    const UcsDef d = ucs_def_from_json(params);
    return static_cast<double>(estimate_particle_count(d.specimen)) *
           static_cast<double>(estimate_genesis_steps(d.specimen) + estimate_ucs_steps(d));
}

json run_ucs_json(const json& params, const RunContext& ctx) {
    UcsOutput out;
    const UcsDef d = ucs_def_from_json(params, &out);
    return ucs_result_to_json(run_ucs(d, ctx), out);
}

}  // namespace demcal::io
