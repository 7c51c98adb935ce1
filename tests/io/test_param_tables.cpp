// The descriptor tables against hostile input, walked row by row: for every process and every
// numeric input it describes (the same table that validates), overflowing, huge, negative and
// non-number values are refused naming that input, values inside the described range are not
// refused for that input, every described input accepts its default, every undescribed key is
// refused (with a "did you mean" for a typo), and every error is reported at once.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "io/job.h"
#include "io/scene_registry.h"

using demcal::InputError;
using nlohmann::json;
namespace io = demcal::io;

namespace {

// The smallest valid params of each scene (custom and calibrate have required inputs).
json base_params(const std::string& scene) {
    if (scene == "custom")
        return json::parse(R"({"model":"linear","contact":{"emod":1e8},"disks":[{"radius":0.01},)"
                           R"({"x":0.03,"radius":0.01}],"steps":10,"duration":0.001})");
    if (scene == "calibrate") return {{"eta_target", 0.05}};
    if (scene == "calibrate_static") return {{"targets", {{"ucs_pa", 1e8}}}};
    return json::object();
}

bool has_error_at(const std::vector<io::FieldError>& errors, const std::string& pointer) {
    for (const auto& e : errors)
        if (e.pointer == pointer) return true;
    return false;
}

// The range as the table prints it: "[1e-06, 10]", "(0, 1e+13]".
std::string range_text(const json& s) {
    std::ostringstream t;
    t.precision(6);
    t << (s.value("exclusiveMinimum", false) ? '(' : '[') << s["minimum"].get<double>() << ", "
      << s["maximum"].get<double>() << (s.value("exclusiveMaximum", false) ? ')' : ']');
    return t.str();
}

// A refusal of the value itself (its type or the described range), as opposed to a rule across
// fields (d_min <= d_max, local damping 0 in a wave run) that may also name the field.
bool has_range_error_at(const std::vector<io::FieldError>& errors, const std::string& pointer, const json& schema) {
    for (const auto& e : errors)
        if (e.pointer == pointer && (e.message.find("must be in " + range_text(schema)) != std::string::npos ||
                                     e.message.rfind("must be a", 0) == 0))
            return true;
    return false;
}

// Every numeric input of a scene as (JSON pointer into params, its schema): top-level numbers
// and the number properties of the custom scene's disks.
std::vector<std::pair<std::string, json>> numeric_inputs(const std::string& scene) {
    std::vector<std::pair<std::string, json>> out;
    const json inputs = io::describe_inputs(scene);
    for (const auto& [name, d] : inputs.items()) {
        const json& s = d["schema"];
        if (s.value("type", "") == "number" || s.value("type", "") == "integer") out.emplace_back("/" + name, s);
        if (s.value("type", "") == "array" && s.contains("items") && s["items"].value("type", "") == "object")
            for (const auto& [k, p] : s["items"]["properties"].items())
                if (p.value("type", "") == "number" || p.value("type", "") == "integer")
                    out.emplace_back("/" + name + "/0/" + k, p);
    }
    return out;
}

bool in_schema_range(const json& s, double v) {
    const double lo = s["minimum"], hi = s["maximum"];
    const bool lo_ok = s.value("exclusiveMinimum", false) ? v > lo : v >= lo;
    const bool hi_ok = s.value("exclusiveMaximum", false) ? v < hi : v <= hi;
    return lo_ok && hi_ok && (s["type"] != "integer" || v == std::floor(v));
}

}  // namespace

TEST(ParamTables, EveryNumericInputHasAFiniteRangeAndRefusesHostileValues) {
    int checked = 0;
    for (const auto& scene : io::scene_kinds()) {
        for (const auto& [pointer, schema] : numeric_inputs(scene.id)) {
            SCOPED_TRACE(scene.id + pointer);
            ASSERT_TRUE(schema.contains("minimum") && schema.contains("maximum"));
            ASSERT_TRUE(std::isfinite(schema["maximum"].get<double>()));
            for (double v : {1e308, -1e308, -1.0, 0.5, 1e9}) {
                json p = base_params(scene.id);
                p[json::json_pointer(pointer)] = v;
                const auto errors = io::validate(scene.id, p);
                if (in_schema_range(schema, v))
                    EXPECT_FALSE(has_range_error_at(errors, pointer, schema)) << v;
                else
                    EXPECT_TRUE(has_range_error_at(errors, pointer, schema)) << v;
                // Never anything but an InputError on the way to a job size (no 500s).
                try {
                    (void)io::estimate_cost(scene.id, p);
                } catch (const InputError&) {
                }
                ++checked;
            }
            json p = base_params(scene.id);
            p[json::json_pointer(pointer)] = "NaN";
            EXPECT_TRUE(has_error_at(io::validate(scene.id, p), pointer));
            // 1e999 is not a double: the job text is refused naming the same input.
            json envelope = {{"scene", scene.id}, {"params", base_params(scene.id)}};
            envelope["params"][json::json_pointer(pointer)] = 12345.0;
            std::string text = envelope.dump();
            text.replace(text.find("12345.0"), 7, "1e999");
            try {
                io::parse_job(text);
                ADD_FAILURE() << "1e999 accepted";
            } catch (const InputError& e) {
                EXPECT_EQ(e.field(), "/params" + pointer);
            }
        }
    }
    EXPECT_GT(checked, 500);
}

TEST(ParamTables, EveryDescribedInputAcceptsItsDefaultAndUndescribedKeysAreRefused) {
    for (const auto& scene : io::scene_kinds()) {
        const json inputs = io::describe_inputs(scene.id);
        EXPECT_GE(inputs.size(), 5u) << scene.id;
        for (const auto& [name, d] : inputs.items()) {
            SCOPED_TRACE(scene.id + "/" + name);
            EXPECT_FALSE(d.value("description", "").empty());
            if (!d["schema"].contains("default")) continue;
            json p = base_params(scene.id);
            p[name] = d["schema"]["default"];
            EXPECT_TRUE(io::validate(scene.id, p).empty()) << io::validate(scene.id, p).front().message;
        }
        json p = base_params(scene.id);
        p["zz_not_an_input"] = 1;
        EXPECT_TRUE(has_error_at(io::validate(scene.id, p), "/zz_not_an_input")) << scene.id;
    }
    const auto typo = io::validate("ucs", {{"emdo", 5e10}});
    ASSERT_EQ(typo.size(), 1u);
    EXPECT_NE(typo[0].message.find("did you mean \"emod\""), std::string::npos) << typo[0].message;
}

TEST(ParamTables, AllErrorsAtOnceEachNamingItsField) {
    const auto errors = io::validate("wave", {{"frequency", -1}, {"amplitude", "loud"}, {"confining_stress", 1e308},
                                              {"timestep", 1e308}, {"partcles", 5}});
    EXPECT_EQ(errors.size(), 5u);
    for (const char* p : {"/frequency", "/amplitude", "/confining_stress", "/timestep", "/partcles"})
        EXPECT_TRUE(has_error_at(errors, p)) << p;
    // The custom scene's duration is named itself, not the steps it stands in for.
    json c = base_params("custom");
    c.erase("steps");
    c["duration"] = -0.002;
    const auto d = io::validate("custom", c);
    ASSERT_FALSE(d.empty());
    EXPECT_EQ(d.front().pointer, "/duration");
    // A range without its step is an error, not a default that makes dozens of runs.
    EXPECT_TRUE(has_error_at(io::validate("sweep", {{"dp_nratio_values", {{"start", 0.1}, {"stop", 0.9}}}}),
                             "/dp_nratio_values/step"));
}

TEST(ParamTables, EveryResolvedKeyIsDescribedWithItsUnitRangeAndDescription) {
    // The resolved params are every input after defaults: each must be one the process describes
    // (GET /processes/{id} lists it), numbers with a unit and a finite range. (custom's resolved
    // params add the derived disk_count.)
    for (const auto& scene : io::scene_kinds()) {
        if (scene.id == "custom") continue;
        const json inputs = io::describe_inputs(scene.id);
        const json resolved = io::resolved_params(scene.id, base_params(scene.id));
        for (const auto& [name, value] : resolved.items()) {
            SCOPED_TRACE(scene.id + "/" + name);
            ASSERT_TRUE(inputs.contains(name)) << "resolved but not described";
            const json& d = inputs[name];
            EXPECT_FALSE(d.value("description", "").empty());
            json s = d["schema"];
            if (s.value("type", "") == "array" && s.contains("items")) s = s["items"];
            if (s.value("type", "") == "number") {
                // (the wave scenes' paper_kn, paper_ks, paper_m have no unit yet: io/wave_json.cpp)
                EXPECT_TRUE(name.starts_with("paper_") || d.contains("dem:unit"));
                EXPECT_TRUE(s.contains("minimum") && s.contains("maximum"));
            }
        }
    }
    // The static scenes' own keys, with their units.
    const json biaxial = io::describe_inputs("biaxial");
    EXPECT_EQ(biaxial["confining_pa"]["dem:unit"], "Pa");
    EXPECT_EQ(biaxial["confining_pa"]["schema"]["default"], json({1e6, 5e6, 10e6}));
    EXPECT_EQ(biaxial["confining_pa"]["schema"]["items"]["maximum"], 1e9);
    for (const char* k : {"side_wall_emod", "servo_relaxation", "confine_tolerance", "confine_max_steps", "seed_count"})
        EXPECT_TRUE(biaxial.contains(k)) << k;
    EXPECT_FALSE(biaxial.contains("lateral_method"));
    const json brazilian = io::describe_inputs("brazilian");
    EXPECT_EQ(brazilian["diameter"]["dem:unit"], "m");
    EXPECT_EQ(brazilian["diameter"]["schema"]["default"], 0.05);
    EXPECT_TRUE(brazilian.contains("relax_steps"));
    EXPECT_FALSE(brazilian.contains("width"));
    const json cal = io::describe_inputs("calibrate_static");
    EXPECT_EQ(cal["targets"]["minOccurs"], 1);
    for (const char* k : {"ucs_pa", "youngs_pa", "poisson", "friction_angle_deg", "tensile_strength_pa"})
        EXPECT_TRUE(cal["targets"]["schema"]["properties"].contains(k)) << k;
    for (const char* k : {"tolerances", "free", "max_runs", "confining_pa", "diameter", "emod", "pb_ten", "strain_rate"})
        EXPECT_TRUE(cal.contains(k)) << k;
    EXPECT_EQ(cal["free"]["schema"]["default"]["pb_fa"]["max"], 85.0);
}

TEST(ParamTables, StaticScenesOwnKeysAreTableRowsWithAllErrorsAtOnce) {
    // Range errors of the scene's own keys and of the shared keys together, each named.
    const auto b = io::validate("biaxial", {{"confining_pa", {1e6, -2e6}}, {"servo_relaxation", 1.5},
                                            {"confine_max_steps", 10}, {"strain_rate", 0.0}, {"sevo_relaxation", 1}});
    EXPECT_EQ(b.size(), 5u);
    for (const char* p : {"/confining_pa/1", "/servo_relaxation", "/confine_max_steps", "/strain_rate", "/sevo_relaxation"})
        EXPECT_TRUE(has_error_at(b, p)) << p;
    const auto z = io::validate("brazilian", {{"width", 0.05}, {"diameter", -1.0}, {"relax_steps", 0.5}});
    EXPECT_EQ(z.size(), 3u);
    ASSERT_TRUE(has_error_at(z, "/width"));
    EXPECT_NE(z.front().message.find("diameter"), std::string::npos) << z.front().message;
    const auto c = io::validate("calibrate_static", {{"targets", {{"ucs_pa", "big"}, {"density", 1.0}}},
                                                     {"free", {{"emod", {{"min", -1.0}}}}},
                                                     {"max_runs", 0}, {"diameter", 1e308}});
    for (const char* p : {"/targets/ucs_pa", "/targets/density", "/free/emod/min", "/max_runs", "/diameter"})
        EXPECT_TRUE(has_error_at(c, p)) << p;
    // seed_count = N stands for seed, seed + 1, ... on every static scene, ucs included.
    for (const char* scene : {"ucs", "biaxial", "brazilian"}) {
        const json r = io::resolved_params(scene, {{"seed", 7}, {"seed_count", 3}});
        EXPECT_EQ(r["seeds"], json({7, 8, 9})) << scene;
        EXPECT_FALSE(r.contains("seed_count"));
        EXPECT_TRUE(has_error_at(io::validate(scene, {{"seeds", {1}}, {"seed_count", 2}}), "/seed_count")) << scene;
    }
    // Tolerances land on their targets; a tolerance without a target is an error.
    const json cal = io::resolved_params(
        "calibrate_static", {{"targets", {{"poisson", 0.25}, {"ucs_pa", 6e7}}}, {"tolerances", {{"poisson", 0.02}}}});
    EXPECT_EQ(cal["tolerances"], json({{"poisson", 0.02}, {"ucs_pa", 0.02}}));
    EXPECT_TRUE(has_error_at(io::validate("calibrate_static", {{"targets", {{"ucs_pa", 6e7}}}, {"tolerances", {{"poisson", 0.02}}}}),
                             "/tolerances/poisson"));
    // The resolved params read back to themselves.
    for (const char* scene : {"biaxial", "brazilian", "calibrate_static"}) {
        const json r = io::resolved_params(scene, base_params(scene));
        EXPECT_EQ(io::resolved_params(scene, r), r) << scene;
    }
}
