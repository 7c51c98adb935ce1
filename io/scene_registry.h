#pragma once
// The scene registry: the one table of scene kinds, shared by demcal-run and the job server.
//
// A job is {"scene": <kind>, "params": {...}}. Leaf scenes (custom, genesis, ucs, wave) run in one
// process from start to end. Composite scenes (sweep, calibrate) are driven by plan(): given the
// results of the children that have finished, it says which children to run next or returns the
// final result. demcal-run drives plan() in-process with a thread pool; the server drives it by
// queueing the children as ordinary jobs on its worker pool. Both therefore compute the same thing.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/engine/plausibility.h"
#include "core/run_context.h"
#include "io/param_table.h"

namespace demcal::io {

using nlohmann::json;

struct SceneInfo {
    std::string id;           // "custom", "genesis", "ucs", "biaxial", "brazilian", "calibrate_static", "wave", ...
    std::string title;        // one line
    std::string description;  // a paragraph
    bool composite = false;   // sweep/calibrate: run through plan()
};

// `model_from`: every scene but custom accepts "model_from": {<contact-model keys>} (e.g. the
// "parameters" object of a calibrate_static result; the server also takes a job id there and puts
// that job's parameters in its place). Its static micro-parameters (emod, kratio, fric, pb_emod,
// pb_kratio, pb_rmul, pb_mcf, pb_ten, pb_ten_sd, pb_coh, pb_coh_sd, pb_fa) become the scene's,
// except where params name a key themselves; the dashpot keys are the scene's own business.
// Returns params with model_from replaced by those keys. Throws InputError("/model_from").
json apply_model_from(const json& params);
// The keys model_from carries.
const std::vector<std::string>& model_from_keys();

// `allow_unusual`: every rock scene (all but custom) accepts "allow_unusual": true. Without it a
// modulus, strength or confining stress implausible for rock (core/engine/plausibility.h: a
// likely unit mistake) is a validation error naming the field; with it the job runs and its
// result carries "unusual_inputs" [{pointer, message}] and a warning per finding. Composite
// scenes pass it on to their children.
bool allows_unusual(std::string_view scene, const json& params);
// The findings for valid params (empty for custom). Throws InputError for invalid params.
UnusualInputs unusual_inputs(std::string_view scene, const json& params);
// With allow_unusual: puts the findings first in result["warnings"] and in result["unusual_inputs"].
void add_unusual_warnings(std::string_view scene, const json& params, json& result);

// All scene kinds, in a fixed order.
const std::vector<SceneInfo>& scene_kinds();
const SceneInfo* find_scene(std::string_view id);

// Validates params for a scene (unknown keys, types, ranges: every error, not just the first;
// then, unless allow_unusual, the plausibility findings). Empty result = valid.
std::vector<FieldError> validate(std::string_view scene, const json& params);

// OGC input descriptions of the scene's parameters (type, unit, default, range or enum, a
// one-line description), from the same descriptor table that validates them.
json describe_inputs(std::string_view scene);

// Parameters after defaults (the object stored in a result's provenance). Throws InputError.
json resolved_params(std::string_view scene, const json& params);

// The cache key of the specimen the scene packs (genesis, ucs, and the strip/block wave models
// of wave, sweep and calibrate); nullopt for scenes without one (custom, a chain).
std::optional<std::string> specimen_cache_key(std::string_view scene, const json& params);

// Rough job size: particles x steps (for the server's job-size cap). Composites: sweep and
// calibrate count all their children (the worst case); calibrate_static counts its largest child
// run, since its trial count is open (io/static_json.cpp). Throws InputError.
double estimate_cost(std::string_view scene, const json& params);

// The genesis warnings about the specimen a result used (porosity off target, floaters), under
// result["specimen_warnings"], once: not mixed into the scene's own "warnings", and a composite's
// result holds its children's once (plan()). The static tests get them here from the stats they
// report; the wave scene reports its own.
void add_specimen_warnings(std::string_view scene, const json& params, json& result);

// Runs a leaf scene to its result JSON (with its specimen warnings). Throws InputError (bad
// params) or RunError (run failed).
json run_leaf(std::string_view scene, const json& params, const RunContext& ctx);

// One step of a composite scene.
struct Plan {
    std::vector<json> next;      // child jobs to run now: each {"scene": ..., "params": ...}
    std::optional<json> result;  // set when the composite is finished
    json partial;                // the result so far (visible while it runs)
};
// children: the finished children's results, in the order plan() asked for them.
Plan plan(std::string_view scene, const json& params, const std::vector<json>& children);

// Runs any scene in-process (composites drive plan() with ctx.threads workers). Used by demcal-run.
json run_scene(std::string_view scene, const json& params, const RunContext& ctx);

}  // namespace demcal::io
