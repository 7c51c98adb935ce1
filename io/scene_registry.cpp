#include "io/scene_registry.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/custom_json.h"

namespace demcal::io {

namespace {

// One row per scene kind: how to resolve (validate + defaults), cost and run it.
struct SceneEntry {
    SceneInfo info;
    json (*resolve)(const json& params);                 // throws InputError
    double (*cost)(const json& params);                  // particles x steps
    json (*run)(const json& params, const RunContext&);  // leaf scenes
    Plan (*plan)(const json& params, const std::vector<json>& children);  // composites
};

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

const std::vector<SceneEntry>& table() {
    static const std::vector<SceneEntry> t = {
        {{"custom", "Custom DEM run",
          "Disks, walls, contact model, bonds, periodicity, duration and recording listed "
          "explicitly; the engine's verification scene.",
          false},
         resolve_custom, cost_custom, run_custom_json, nullptr},
    };
    return t;
}

const SceneEntry& entry(std::string_view scene) {
    for (const auto& e : table())
        if (e.info.id == scene) return e;
    throw InputError("/scene", "unknown scene \"" + std::string(scene) + "\"");
}

}  // namespace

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
        entry(scene).resolve(params);
    } catch (const InputError& e) {
        return {{e.field(), e.message()}};
    }
    return {};
}

json resolved_params(std::string_view scene, const json& params) { return entry(scene).resolve(params); }

double estimate_cost(std::string_view scene, const json& params) { return entry(scene).cost(params); }

json run_leaf(std::string_view scene, const json& params, const RunContext& ctx) {
    const SceneEntry& e = entry(scene);
    if (!e.run) throw InputError("/scene", std::string(scene) + " is a composite scene: use plan()");
    return e.run(params, ctx);
}

Plan plan(std::string_view scene, const json& params, const std::vector<json>& children) {
    const SceneEntry& e = entry(scene);
    if (!e.plan) throw InputError("/scene", std::string(scene) + " is a leaf scene: use run_leaf()");
    return e.plan(params, children);
}

json run_scene(std::string_view scene, const json& params, const RunContext& ctx) {
    const SceneEntry& e = entry(scene);
    if (e.run) return e.run(params, ctx);
    // Composite: drive plan() in-process, children one after another. (Children of a sweep are
    // independent; the wave scene itself uses ctx.threads for its force loop.)
    std::vector<json> done;
    for (;;) {
        Plan p = e.plan(params, done);
        if (p.result) return *p.result;
        if (p.next.empty()) throw RunError(std::string(scene) + ": plan returned neither work nor a result");
        for (const json& child : p.next) {
            if (ctx.cancelled()) throw Cancelled();
            done.push_back(run_leaf(child.at("scene").get<std::string>(), child.at("params"), ctx));
        }
    }
}

}  // namespace demcal::io
