#pragma once
// The descriptor rows of the platen loading that the static tests share (`ucs`, `biaxial`,
// `brazilian`; core/scenes/platen_rig.h): local damping, the platens, the strain rate and its
// ramp, the stop rule, the curve sampling, mass scaling, the timestep safety, the packing, the
// seed spread and include_curve -- written once, used by the three tables.
//
// They are templates over the table's params struct P, which must hold `def` (a UcsDef,
// BiaxialDef or BrazilianDef: the loading members have the same names in the three),
// `output.curve` and `seed_count`. Why templates rather than a loading struct embedded in the
// three defs: the defs are the scenes' public API, read member by member by the scenes, tests
// and benches; the rows only need the names to agree, which the compiler checks.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/fits.h"
#include "core/scenes/platen_rig.h"
#include "io/model_json.h"
#include "io/param_table.h"

namespace demcal::io {

const EnumNames<Packing>& packing_names();          // "own", "reference"
const EnumNames<ModulusMethod>& modulus_names();    // "secant", "tangent"
const ParamInfo& loading_damping_info();            // local_damping (genesis and loading)
const ParamInfo& seeds_info();
const ParamInfo& seed_count_info();
const json& seeds_schema();

// `seed_count` = N stands for seeds [base, base + N): applied after the table has read every key
// (base is the specimen's seed, which may come later in the object). Both given is an error.
void apply_seed_count(std::vector<std::uint64_t>& seeds, const std::optional<std::int64_t>& seed_count,
                      std::uint64_t base, const json& params, FieldErrors& errors);

namespace loading_detail {

// One value for both phases: the specimen's genesis and the loading.
template <class P>
void read_damping(P& p, const json& v, const std::string& ptr, FieldErrors& e) {
    if (auto x = read_number(v, loading_damping_info(), ptr, e)) p.def.local_damping = p.def.specimen.local_damping = *x;
}
template <class P>
std::optional<json> write_damping(const P& p) {
    return json(p.def.local_damping);
}

template <class P>
void read_seeds(P& p, const json& v, const std::string& ptr, FieldErrors& e) {
    if (!v.is_array() || v.size() > 64) return e.push_back({ptr, "must be a list of at most 64 seeds"});
    std::vector<std::uint64_t> seeds;
    for (std::size_t k = 0; k < v.size(); ++k) {
        if (!v[k].is_number_integer() || v[k].template get<std::int64_t>() < 0)
            return e.push_back({ptr + "/" + std::to_string(k), "must be an integer >= 0"});
        seeds.push_back(v[k].template get<std::uint64_t>());
    }
    p.def.seeds = std::move(seeds);
}
template <class P>
std::optional<json> write_seeds(const P& p) {
    return json(p.def.seeds);
}

template <class P>
void read_seed_count(P& p, const json& v, const std::string& ptr, FieldErrors& e) {
    if (auto n = read_integer(v, seed_count_info(), ptr, e)) p.seed_count = *n;
}
// Written as the seeds it stands for.
template <class P>
std::optional<json> write_seed_count(const P&) {
    return std::nullopt;
}

}  // namespace loading_detail

// The rows every static test has (modulus_method is separate: brazilian has no moduli).
template <class P>
Table<P> platen_loading_rows() {
    using R = Rows<P>;
    namespace ld = loading_detail;
    return {
        R::custom(loading_damping_info(), number_schema(loading_damping_info(), "number"), ld::read_damping<P>,
                  ld::write_damping<P>),
        R::number({"platen_emod", "Pa", Range{0.0, 1e13, true, false}, "platen effective modulus E_w (ball-wall k_n = 2 E_w t)"},
                  [](P& p) -> double& { return p.def.platen_emod; }),
        R::number({"strain_rate", "1/s", Range{0.0, 100.0, true, false},
                   "axial strain rate: relative platen speed / specimen height (the paper: 0.05)"},
                  [](P& p) -> double& { return p.def.strain_rate; }),
        R::number({"ramp_fraction", "-", Range{0.0, 0.5}, "platen speed ramp time / (max_strain / strain_rate)"},
                  [](P& p) -> double& { return p.def.ramp_fraction; }),
        R::number({"stop_fraction", "-", Range{0.0, 1.0, true, true}, "stop when the stress falls below this x peak after the peak"},
                  [](P& p) -> double& { return p.def.stop_fraction; }),
        R::number({"max_strain", "-", Range{0.0, 0.2, true, false}, "stop at this axial strain whatever happens"},
                  [](P& p) -> double& { return p.def.max_strain; }),
        R::template integer<int>({"history_interval", "steps", Range{1.0, 1e5}, "steps between curve samples"},
                                 [](P& p) -> int& { return p.def.history_interval; }),
        R::number({"density_scale", "-", Range{1.0, 1e8}, "mass scaling >= 1 (quasi-static looks only; voids strain_rate's meaning)"},
                  [](P& p) -> double& { return p.def.density_scale; }),
        R::number(rows::timestep_safety(), [](P& p) -> double& { return p.def.timestep_safety; }),
        R::template choice<Packing>({"packing", "", std::nullopt, "own packing, or the reference packing calibrations share"},
                                    [](P& p) -> Packing& { return p.def.packing; }, packing_names()),
        R::custom(seeds_info(), seeds_schema(), ld::read_seeds<P>, ld::write_seeds<P>),
        R::custom(seed_count_info(), number_schema(seed_count_info(), "integer"), ld::read_seed_count<P>,
                  ld::write_seed_count<P>),
        R::boolean({"include_curve", "", std::nullopt, "include the curve arrays in the result"},
                   [](P& p) -> bool& { return p.output.curve; }),
    };
}

template <class P>
Param<P> modulus_method_row() {
    return Rows<P>::template choice<ModulusMethod>(
        {"modulus_method", "", std::nullopt, "Young's modulus: secant 0-50 % of peak, or tangent 40-60 %"},
        [](P& p) -> ModulusMethod& { return p.def.modulus; }, modulus_names());
}

// The rows of t except those named (e.g. the ucs keys that mean nothing to another scene).
template <class P>
Table<P> rows_except(const Table<P>& t, const std::vector<std::string>& names) {
    Table<P> out;
    for (const auto& r : t)
        if (std::find(names.begin(), names.end(), r.info.name) == names.end()) out.push_back(r);
    return out;
}

}  // namespace demcal::io
