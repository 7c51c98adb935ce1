#pragma once
// JSON <-> the static tests beside `ucs`: `biaxial`, `brazilian` and the composite
// `calibrate_static` (SPEC §4.6). One descriptor table per scene (io/param_table.h), built from
// the rows the static tests share -- the specimen and contact model (io/genesis_json.h), the
// platen loading with packing, seeds / seed_count and include_curve (io/platen_loading_rows.h)
// -- and the scene's own rows. `fidelity` picks the scene's preset first.
//
// biaxial:   the shared rows, modulus_method, confining_pa [Pa, list], side_wall_emod,
//            servo_relaxation, confine_tolerance, confine_max_steps.
// brazilian: the shared rows less width/height (the disk's diameter sets both), diameter,
//            relax_steps.
// calibrate_static: the ucs rows (the starting model and the UCS test) less seeds/include_curve,
//            targets {property: value} (required), tolerances {property: tol}, free
//            {parameter: {min, max}} or [names] (default bounds), max_runs, seeds / seed_count,
//            confining_pa (for phi), diameter (for sigma_t).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "core/run_context.h"
#include "core/scenes/scene_biaxial.h"
#include "core/scenes/scene_brazilian.h"
#include "core/scenes/scene_calibrate_static.h"
#include "io/scene_registry.h"

namespace demcal::io {

nlohmann::json spread_to_json(const Spread& s);

BiaxialDef biaxial_def_from_json(const nlohmann::json& params, bool* curve = nullptr);
nlohmann::json biaxial_def_to_json(const BiaxialDef& def, bool curve = true);
nlohmann::json biaxial_result_to_json(const BiaxialResult& r, bool curve = true);

BrazilianDef brazilian_def_from_json(const nlohmann::json& params, bool* curve = nullptr);
nlohmann::json brazilian_def_to_json(const BrazilianDef& def, bool curve = true);
nlohmann::json brazilian_result_to_json(const BrazilianResult& r, bool curve = true);

CalibrateStaticDef calibrate_static_def_from_json(const nlohmann::json& params);
nlohmann::json calibrate_static_def_to_json(const CalibrateStaticDef& def);
nlohmann::json calibrate_static_result_to_json(const CalibrateStaticDef& def, const CalibrateStaticResult& r);

// The registry rows' functions (io/scene_registry.cpp).
nlohmann::json resolve_biaxial(const nlohmann::json& params);
nlohmann::json describe_biaxial();
double cost_biaxial(const nlohmann::json& params);
nlohmann::json run_biaxial_json(const nlohmann::json& params, const RunContext& ctx);
nlohmann::json resolve_brazilian(const nlohmann::json& params);
nlohmann::json describe_brazilian();
double cost_brazilian(const nlohmann::json& params);
nlohmann::json run_brazilian_json(const nlohmann::json& params, const RunContext& ctx);
nlohmann::json resolve_calibrate_static(const nlohmann::json& params);
nlohmann::json describe_calibrate_static();
double cost_calibrate_static(const nlohmann::json& params);
Plan plan_calibrate_static(const nlohmann::json& params, const std::vector<nlohmann::json>& children);

}  // namespace demcal::io
