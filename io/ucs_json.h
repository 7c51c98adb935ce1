#pragma once
// JSON <-> the ucs scene (SPEC §4.2). Flat parameters, one descriptor-table row each: the
// specimen keys of io/genesis_json.h, the contact model under its PFC names, and platen_emod,
// strain_rate, ramp_fraction, local_damping (genesis and loading), stop_fraction, max_strain,
// modulus_method ("secant" | "tangent"), lateral_method ("measurement_circle" |
// "gauge_particles"), history_interval, density_scale, timestep_safety, packing, seeds or
// seed_count, include_curve (the loading rows: io/platen_loading_rows.h).
// `fidelity` picks a preset first.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>

#include "core/run_context.h"
#include "core/scenes/scene_ucs.h"
#include "io/param_table.h"

namespace demcal::io {

struct UcsOutput {
    bool curve = true;  // include the stress-strain curve arrays
};

// What the ucs table reads: the definition and the output options.
struct UcsParams {
    UcsDef def;
    UcsOutput output;
    std::optional<std::int64_t> seed_count;  // expanded into def.seeds after the read
};

const Table<UcsParams>& ucs_table();
UcsDef ucs_def_from_json(const nlohmann::json& params, UcsOutput* output = nullptr);
nlohmann::json ucs_def_to_json(const UcsDef& def, const UcsOutput& output = {});
nlohmann::json ucs_result_to_json(const UcsResult& r, const UcsOutput& output = {});

// The registry row's functions (io/scene_registry.cpp).
nlohmann::json resolve_ucs(const nlohmann::json& params);
nlohmann::json describe_ucs();
double cost_ucs(const nlohmann::json& params);  // particles x estimated cycles
nlohmann::json run_ucs_json(const nlohmann::json& params, const RunContext& ctx);

}  // namespace demcal::io
