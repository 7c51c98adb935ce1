#include "io/platen_loading_rows.h"

namespace demcal::io {

const EnumNames<Packing>& packing_names() {
    static const EnumNames<Packing> n = {{"own", Packing::own}, {"reference", Packing::reference}};
    return n;
}

const EnumNames<ModulusMethod>& modulus_names() {
    static const EnumNames<ModulusMethod> n = {{"secant", ModulusMethod::secant}, {"tangent", ModulusMethod::tangent}};
    return n;
}

const ParamInfo& loading_damping_info() {
    static const ParamInfo i{"local_damping", "-", Range{0.0, 1.0, true, true},
                             "local damping alpha during genesis and loading (quasi-static)"};
    return i;
}

const ParamInfo& seeds_info() {
    static const ParamInfo i{"seeds", "", std::nullopt, "seeds to run (mean +- sd in the result's spread); empty = seed"};
    return i;
}

const ParamInfo& seed_count_info() {
    static const ParamInfo i{"seed_count", "", Range{1.0, 64.0},
                             "run seeds seed, seed + 1, ... (this many; instead of seeds)"};
    return i;
}

const json& seeds_schema() {
    static const json s = {{"type", "array"}, {"items", {{"type", "integer"}, {"minimum", 0}}}, {"maxItems", 64}};
    return s;
}

void apply_seed_count(std::vector<std::uint64_t>& seeds, const std::optional<std::int64_t>& seed_count,
                      std::uint64_t base, const json& params, FieldErrors& errors) {
    if (!seed_count) return;
    if (params.contains("seeds")) {
        errors.push_back({"/seed_count", "give either seeds or seed_count, not both"});
        return;
    }
    seeds.clear();
    for (std::int64_t k = 0; k < *seed_count; ++k) seeds.push_back(base + static_cast<std::uint64_t>(k));
}

}  // namespace demcal::io
