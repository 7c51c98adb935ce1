#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "core/error.h"
#include "core/engine/plausibility.h"
#include "io/job.h"
#include "io/scene_registry.h"

using demcal::InputError;
using demcal::io::parse_job;

namespace {

std::string field_of(const std::string& text) {
    try {
        parse_job(text);
    } catch (const InputError& e) {
        return e.field();
    }
    return "<accepted>";
}

}  // namespace

TEST(Job, ParsesEnvelope) {
    auto job = parse_job(R"({"scene": "custom", "params": {"steps": 3}})");
    EXPECT_EQ(job.scene, "custom");
    EXPECT_EQ(job.params["steps"], 3);
}

TEST(Job, RejectsMalformedAndUnknown) {
    EXPECT_EQ(field_of("{\"scene\": "), "/");
    EXPECT_EQ(field_of(R"({"scene": "nope"})"), "/scene");
    EXPECT_EQ(field_of(R"({"scene": "custom", "parms": {}})"), "/parms");
    EXPECT_EQ(field_of(R"({"scene": "custom", "params": []})"), "/params");
    EXPECT_EQ(field_of("[1, 2]"), "/");
}

TEST(Job, DeepNestingIsAnErrorNotACrash) {
    std::string deep(100000, '[');
    EXPECT_EQ(field_of(deep), "/");
    std::string ok = std::string(20, '[') + std::string(20, ']');
    EXPECT_NO_THROW(demcal::io::parse_json_capped(ok));
}

namespace {

// "[[...[]...]]" nested `levels` deep, or {"a":{"a":...{}}} with objects.
std::string nested(int levels, bool objects) {
    std::string s;
    for (int k = 0; k < levels; ++k) s += objects ? (k + 1 < levels ? "{\"a\":" : "{") : "[";
    for (int k = 0; k < levels; ++k) s += objects ? "}" : "]";
    return s;
}

bool accepted(const std::string& text, int max_depth) {
    try {
        demcal::io::parse_json_capped(text, max_depth);
        return true;
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "/");
        return false;
    }
}

}  // namespace

TEST(Job, DepthCapIsExact) {
    // max_depth levels pass, one more is rejected, for arrays and objects, and at the default cap.
    for (bool objects : {false, true}) {
        EXPECT_TRUE(accepted(nested(5, objects), 5));
        EXPECT_FALSE(accepted(nested(6, objects), 5));
        EXPECT_TRUE(accepted(nested(demcal::io::max_json_depth, objects), demcal::io::max_json_depth));
        EXPECT_FALSE(accepted(nested(demcal::io::max_json_depth + 1, objects), demcal::io::max_json_depth));
    }
    // depth is the deepest point, not the number of brackets: many shallow siblings pass
    std::string wide = "[";
    for (int k = 0; k < 1000; ++k) wide += std::string(k ? "," : "") + "[[]]";
    EXPECT_TRUE(accepted(wide + "]", 3));
    EXPECT_FALSE(accepted("[" + wide + "]]", 3));
}

TEST(Job, BracketsInsideStringsDoNotCount) {
    EXPECT_TRUE(accepted(R"(["[[[[[[{{{{{"])", 1));
    // an escaped quote does not end the string, an escaped backslash does not escape the quote
    EXPECT_TRUE(accepted(R"(["\"[[[[[["])", 1));
    EXPECT_FALSE(accepted(R"(["\\", [[]]])", 2));
    EXPECT_TRUE(accepted(R"({"k[[[": "}}}[[["})", 1));
}

TEST(Job, MalformedTextIsStillRejectedAfterTheScan) {
    EXPECT_FALSE(accepted("[1, 2", 64));
    EXPECT_FALSE(accepted("]]]", 64));
    EXPECT_FALSE(accepted(R"(["unterminated)", 64));
}

TEST(Job, LargeArrayOfObjectsParses) {
    // the shape of a 1 M-disk custom job, smaller: the parse keeps every object
    std::string text = "[";
    for (int k = 0; k < 20000; ++k) text += std::string(k ? "," : "") + R"({"x":1,"y":[2,3]})";
    const auto j = demcal::io::parse_json_capped(text + "]");
    ASSERT_EQ(j.size(), 20000u);
    EXPECT_EQ(j[19999]["y"][1], 3);
}

// Issue 15: a result that holds a non-finite number is a failed run naming the field.
TEST(Job, NonFiniteResultFailsNamingTheField) {
    nlohmann::json r = {{"scene", "custom"}, {"energy", {{"kinetic_j", 1.0}, {"balance_j", 2.0}}},
                        {"history", {{"x", {0.0, 1.0, 2.0}}}}};
    EXPECT_FALSE(demcal::io::first_non_finite(r));
    EXPECT_NO_THROW(demcal::io::require_finite_result(r, "custom"));
    r["history"]["x"][2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(demcal::io::first_non_finite(r).value_or(""), "/history/x/2");
    r["history"]["x"][2] = 0.0;
    r["energy"]["kinetic_j"] = std::numeric_limits<double>::infinity();
    try {
        demcal::io::require_finite_result(r, "custom");
        ADD_FAILURE() << "accepted";
    } catch (const demcal::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("/energy/kinetic_j"), std::string::npos) << e.what();
    }
}

// ---- issue 15: unit and plausibility guards -------------------------------------------------

namespace {

using nlohmann::json;
namespace io = demcal::io;

const io::FieldError* error_at(const std::vector<io::FieldError>& errors, const std::string& pointer) {
    for (const auto& e : errors)
        if (e.pointer == pointer) return &e;
    return nullptr;
}

}  // namespace

TEST(Unusual, ImplausibleModuliAndStrengthsAreRefusedNamingTheFieldAndTheLikelyUnit) {
    const auto e = io::validate("ucs", {{"fidelity", "fast"}, {"emod", 55}, {"pb_ten", 70}, {"pb_coh", 150}});
    // emod, pb_ten, pb_coh, emod vs pb_emod (55 Pa vs 55 GPa) and the genesis stress vs emod
    ASSERT_EQ(e.size(), 5u);
    const auto* emod = error_at(e, "/emod");
    ASSERT_TRUE(emod);
    EXPECT_NE(emod->message.find("emod = 55 Pa"), std::string::npos) << emod->message;
    EXPECT_NE(emod->message.find("did you mean 55 GPa = 5.5e+10?"), std::string::npos) << emod->message;
    EXPECT_NE(emod->message.find("allow_unusual"), std::string::npos) << emod->message;
    const auto* ten = error_at(e, "/pb_ten");
    ASSERT_TRUE(ten);
    EXPECT_NE(ten->message.find("did you mean 70 MPa = 7e+07?"), std::string::npos) << ten->message;
    ASSERT_TRUE(error_at(e, "/pb_coh"));
    // The thresholds are the issue's: 1e6 Pa for moduli, 1e4 Pa for strengths; just above passes.
    EXPECT_TRUE(io::validate("genesis", {{"fidelity", "fast"}, {"emod", 1e6}, {"pb_emod", 1e6},
                                         {"pb_ten", 1e4}, {"pb_coh", 1e4}, {"confining_stress", 1e3}})
                    .empty());
    EXPECT_TRUE(error_at(io::validate("genesis", {{"fidelity", "fast"}, {"emod", 0.99e6}}), "/emod"));
    // The paper's model is not unusual.
    EXPECT_TRUE(io::validate("ucs", {{"fidelity", "fast"}}).empty());
}

TEST(Unusual, ModulusRatioAndConfinementAreCrossChecked) {
    // emod and pb_emod 1e4 x apart: the one that is low is named.
    const auto ratio = io::validate("wave", {{"fidelity", "fast"}, {"pb_emod", 5.5e6}});
    ASSERT_EQ(ratio.size(), 1u);
    EXPECT_EQ(ratio[0].pointer, "/pb_emod");
    EXPECT_NE(ratio[0].message.find("differ by 10000x"), std::string::npos) << ratio[0].message;
    EXPECT_TRUE(io::validate("wave", {{"fidelity", "fast"}, {"pb_emod", 5.5e7}}).empty());  // 1e3 x: allowed
    // A confining stress above 1e-3 x emod (55 GPa -> 55 MPa).
    const auto conf = io::validate("wave", {{"fidelity", "fast"}, {"confining_stress", 6e7}});
    ASSERT_EQ(conf.size(), 1u);
    EXPECT_EQ(conf[0].pointer, "/confining_stress");
    EXPECT_TRUE(io::validate("wave", {{"fidelity", "fast"}, {"confining_stress", 5e7}}).empty());
    const auto biax = io::validate("biaxial", {{"fidelity", "fast"}, {"confining_pa", {1e6, 1e8}}});
    ASSERT_EQ(biax.size(), 1u);
    EXPECT_EQ(biax[0].pointer, "/confining_pa/1");
    // The static calibration's targets are checked as what they are (E a modulus, UCS a strength).
    const auto cs = io::validate("calibrate_static", {{"targets", {{"ucs_pa", 68.6}, {"youngs_pa", 67.8}}}});
    EXPECT_TRUE(error_at(cs, "/targets/ucs_pa"));
    EXPECT_TRUE(error_at(cs, "/targets/youngs_pa"));
}

TEST(Unusual, AllowUnusualRunsAndTheResultCarriesALoudWarning) {
    const json params = {{"fidelity", "fast"}, {"emod", 55}, {"allow_unusual", true}};
    EXPECT_TRUE(io::validate("ucs", params).empty());
    EXPECT_EQ(io::resolved_params("ucs", params)["allow_unusual"], true);  // the provenance reruns it
    EXPECT_FALSE(io::resolved_params("ucs", {{"fidelity", "fast"}}).contains("allow_unusual"));
    json result = {{"scene", "ucs"}, {"warnings", {"a scene warning"}}};
    io::add_unusual_warnings("ucs", params, result);
    // emod, emod vs pb_emod, the confining stress vs emod, then the scene's own
    ASSERT_EQ(result["warnings"].size(), 4u);
    EXPECT_EQ(result["warnings"][0].get<std::string>().rfind("UNUSUAL INPUT", 0), 0u) << result["warnings"];
    EXPECT_EQ(result["warnings"][3], "a scene warning");
    EXPECT_EQ(result["unusual_inputs"][0]["pointer"], "/emod");
    // Without the flag, or with nothing unusual, the result is left alone.
    json plain = {{"warnings", json::array()}};
    io::add_unusual_warnings("ucs", {{"fidelity", "fast"}, {"allow_unusual", true}}, plain);
    EXPECT_FALSE(plain.contains("unusual_inputs"));
    // Not a boolean: an error naming it. The custom scene (toy materials welcome) has no such key.
    EXPECT_EQ(io::validate("ucs", {{"allow_unusual", "yes"}}).at(0).pointer, "/allow_unusual");
    EXPECT_TRUE(error_at(io::validate("custom", {{"allow_unusual", true}}), "/allow_unusual"));
    EXPECT_TRUE(io::describe_inputs("wave").contains("allow_unusual"));
    EXPECT_FALSE(io::describe_inputs("custom").contains("allow_unusual"));
}

TEST(Unusual, CompositesPassThePermissionToTheirChildren) {
    const json sweep = {{"fidelity", "fast"}, {"emod", 55}, {"allow_unusual", true}, {"dp_nratio_values", {0.2}}};
    ASSERT_TRUE(io::validate("sweep", sweep).empty());
    const io::Plan p = io::plan("sweep", sweep, {});
    ASSERT_FALSE(p.next.empty());
    for (const json& child : p.next) {
        EXPECT_EQ(child["params"]["allow_unusual"], true);
        EXPECT_TRUE(io::validate("wave", child["params"]).empty());
    }
    json no = sweep;
    no.erase("allow_unusual");
    EXPECT_FALSE(io::validate("sweep", no).empty());
}

TEST(Unusual, ABlowUpSaysTheStageTheStepAndTheLikelyCause) {
    // Two disks closing at 2 m/s with a timestep 10 x their stability limit (~9e-5 s).
    const json params = json::parse(
        R"({"model":"linear","contact":{"emod":1e8},"timestep":1e-3,"steps":4000,
            "disks":[{"x":0,"radius":0.01,"vx":1},{"x":0.0205,"radius":0.01,"vx":-1}]})");
    try {
        demcal::io::run_job(demcal::io::Job{"custom", params}, demcal::RunContext{});
        ADD_FAILURE() << "the run did not fail";
    } catch (const demcal::RunError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("in stage 'run' at step "), std::string::npos) << m;
        EXPECT_NE(m.find("likely cause: the timestep 0.001 s exceeds the stability estimate"), std::string::npos) << m;
        EXPECT_NE(m.find("timestep override is too large"), std::string::npos) << m;
    }
    // The cause names a unit mistake when the timestep is fine but a modulus is not rock's.
    demcal::ContactModelDef soft;
    soft.linear.emod = 55;
    EXPECT_NE(demcal::likely_blowup_cause(soft, 1e-6, 2e-6, false).find("did you mean 55 GPa"), std::string::npos);
    EXPECT_NE(demcal::likely_blowup_cause({}, 1e-6, 2e-6, false).find("overlapping disks"), std::string::npos);
}
