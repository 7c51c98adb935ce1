// The HTTP API as a function: Router::handle on requests built in memory, a JobStore on a
// temporary file and a recording JobControl. No sockets.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "io/scene_registry.h"
#include "server/router.h"
#include "tests/server/server_process.h"

using namespace demcal::server;
using nlohmann::json;

namespace {

struct RecordingControl : JobControl {
    int notified = 0;
    std::vector<std::string> cancelled;
    void notify_work() override { ++notified; }
    void cancel(const std::vector<std::string>& ids) override {
        cancelled.insert(cancelled.end(), ids.begin(), ids.end());
    }
};

struct RouterTest : ::testing::Test {
    demcal::test::TempDir dir;
    JobStore store{dir.str("jobs.db")};
    RecordingControl control;
    RouterConfig config = [] {
        RouterConfig c;
        c.openapi_yaml = "openapi: 3.0.3\n";
        return c;
    }();
    std::unique_ptr<Router> router = std::make_unique<Router>(config, store, control);

    static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

    Response call(http::verb verb, const std::string& target, const std::string& body = {},
                  const std::string& content_type = "application/json", const std::string& token = {}) {
        Request req{verb, target, 11};
        if (!body.empty() || verb == http::verb::post) {
            req.set(http::field::content_type, content_type);
            req.body() = body;
            req.prepare_payload();
        }
        if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
        return router->handle(req);
    }
    static json body(const Response& r) { return json::parse(r.body()); }
    static void expect_problem(const Response& r, int status) {
        EXPECT_EQ(r.result_int(), static_cast<unsigned>(status));
        EXPECT_EQ(r[http::field::content_type], "application/problem+json");
        const json p = json::parse(r.body());
        EXPECT_EQ(p["status"], status);
        EXPECT_TRUE(p["type"].is_string());
        EXPECT_TRUE(p["title"].is_string());
        EXPECT_TRUE(p["detail"].is_string());
    }
    std::string submit(long long steps = 2000) {
        auto r = call(http::verb::post, "/processes/custom/execution", demcal::test::execute_body(steps));
        EXPECT_EQ(r.result_int(), 201u) << r.body();
        return body(r)["jobID"];
    }
};

}  // namespace

TEST_F(RouterTest, LandingConformanceApiHealth) {
    auto r = call(http::verb::get, "/");
    EXPECT_EQ(r.result_int(), 200u);
    bool has_api = false;
    const json landing = body(r);
    for (const auto& l : landing["links"]) has_api = has_api || l["rel"] == "service-desc";
    EXPECT_TRUE(has_api);
    auto c = body(call(http::verb::get, "/conformance"));
    EXPECT_EQ(c["conformsTo"].size(), 6u);
    auto api = call(http::verb::get, "/api");
    EXPECT_EQ(api.result_int(), 200u);
    EXPECT_EQ(api.body(), "openapi: 3.0.3\n");
    EXPECT_EQ(body(call(http::verb::get, "/healthz"))["status"], "ok");
}

TEST_F(RouterTest, ProcessesListAndDescribe) {
    const json list = body(call(http::verb::get, "/processes"));
    std::set<std::string> ids;
    for (const auto& p : list["processes"]) {
        ids.insert(p["id"]);
        EXPECT_EQ(p["jobControlOptions"], json({"async-execute", "dismiss"}));
    }
    // Exactly io's scene table (custom, genesis, ucs, wave, sweep, calibrate as they land).
    EXPECT_EQ(ids.size(), demcal::io::scene_kinds().size());
    for (const auto& s : demcal::io::scene_kinds()) {
        EXPECT_TRUE(ids.count(s.id)) << s.id;
        auto d = call(http::verb::get, "/processes/" + s.id);
        ASSERT_EQ(d.result_int(), 200u);
        auto dj = body(d);
        EXPECT_TRUE(dj["inputs"].is_object());
        EXPECT_TRUE(dj["outputs"].is_object());
        EXPECT_EQ(dj["dem:limits"]["maxCost"], config.max_cost);
        EXPECT_EQ(dj["dem:composite"], s.composite);
    }
    auto missing = call(http::verb::get, "/processes/nope");
    expect_problem(missing, 404);
    EXPECT_EQ(body(missing)["type"], "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-process");
}

TEST_F(RouterTest, ExecuteCreatesJobWithLocation) {
    auto r = call(http::verb::post, "/processes/custom/execution", demcal::test::execute_body(2000));
    ASSERT_EQ(r.result_int(), 201u) << r.body();
    auto s = body(r);
    EXPECT_EQ(r[http::field::location], "/jobs/" + s["jobID"].get<std::string>());
    EXPECT_EQ(s["status"], "accepted");
    EXPECT_EQ(s["processID"], "custom");
    EXPECT_EQ(s["type"], "process");
    EXPECT_EQ(s["progress"], 0);
    EXPECT_TRUE(s["created"].get<std::string>().ends_with("Z"));
    EXPECT_EQ(control.notified, 1);
    auto g = call(http::verb::get, "/jobs/" + s["jobID"].get<std::string>());
    EXPECT_EQ(g.result_int(), 200u);
    EXPECT_EQ(body(g)["jobID"], s["jobID"]);
}

TEST_F(RouterTest, MalformedAndInvalidRequests) {
    const std::string exec = "/processes/custom/execution";
    expect_problem(call(http::verb::post, exec, "{\"inputs\": {", "application/json"), 400);
    expect_problem(call(http::verb::post, exec, "", "application/json"), 400);
    expect_problem(call(http::verb::post, exec, std::string(100000, '['), "application/json"), 400);
    expect_problem(call(http::verb::post, exec, "{}", "text/plain"), 415);
    expect_problem(call(http::verb::post, exec, "[1,2]"), 422);
    auto unknown_key = call(http::verb::post, exec, R"({"inputs": {}, "bogus": 1})");
    expect_problem(unknown_key, 422);
    EXPECT_EQ(body(unknown_key)["errors"][0]["pointer"], "/bogus");
    auto not_object = call(http::verb::post, exec, R"({"inputs": 5})");
    expect_problem(not_object, 422);
    EXPECT_EQ(body(not_object)["errors"][0]["pointer"], "/inputs");
    auto bad_value = call(http::verb::post, exec, R"({"inputs": {"disks": 5, "steps": 10}})");
    expect_problem(bad_value, 422);
    EXPECT_EQ(body(bad_value)["errors"][0]["pointer"].get<std::string>().rfind("/inputs", 0), 0u);
    expect_problem(call(http::verb::post, "/processes/nope/execution", "{}"), 404);
    expect_problem(call(http::verb::get, "/nothing/here"), 404);
    auto job404 = call(http::verb::get, "/jobs/00000000-0000-4000-8000-000000000000");
    expect_problem(job404, 404);
    EXPECT_EQ(body(job404)["type"], "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-job");
    expect_problem(call(http::verb::get, "/jobs/not-a-uuid"), 404);
    auto m = call(http::verb::put, "/jobs");
    expect_problem(m, 405);
    EXPECT_EQ(m[http::field::allow], "GET");
    auto m2 = call(http::verb::post, "/jobs/00000000-0000-4000-8000-000000000000");
    EXPECT_EQ(m2[http::field::allow], "GET, DELETE");
    expect_problem(call(http::verb::get, "/jobs?limit=0"), 400);
    expect_problem(call(http::verb::get, "/jobs?status=bogus"), 400);
    expect_problem(call(http::verb::get, "/jobs?%zz"), 400);
    EXPECT_EQ(control.notified, 0);
}

TEST_F(RouterTest, JobSizeCapIs422) {
    config.max_cost = 1000;  // the custom job is 2 disks x 2000 steps
    router = std::make_unique<Router>(config, store, control);
    auto r = call(http::verb::post, "/processes/custom/execution", demcal::test::execute_body(2000));
    expect_problem(r, 422);
    EXPECT_NE(body(r)["errors"][0]["message"].get<std::string>().find("exceeds"), std::string::npos);
}

TEST_F(RouterTest, BodyLimitIs413) {
    config.max_body = 100;
    router = std::make_unique<Router>(config, store, control);
    expect_problem(call(http::verb::post, "/processes/custom/execution", demcal::test::execute_body(2000)), 413);
}

TEST_F(RouterTest, ResultsNotReadyThenAvailable) {
    const std::string id = submit();
    auto nr = call(http::verb::get, "/jobs/" + id + "/results");
    expect_problem(nr, 404);
    EXPECT_EQ(body(nr)["type"], "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/result-not-ready");
    auto c = store.claim_next("w");
    store.finish_success(id, c->attempt, R"({"answer":42})");
    auto ok = call(http::verb::get, "/jobs/" + id + "/results");
    EXPECT_EQ(ok.result_int(), 200u);
    EXPECT_EQ(body(ok)["answer"], 42);
    auto st = body(call(http::verb::get, "/jobs/" + id));
    EXPECT_EQ(st["status"], "successful");
    EXPECT_EQ(st["progress"], 100);
    EXPECT_TRUE(st.contains("finished"));
}

TEST_F(RouterTest, FailedResultsAreProblems) {
    const std::string id = submit();
    auto c = store.claim_next("w");
    store.finish_failure(id, c->attempt, "run failed: NaN at step 12");
    auto r = call(http::verb::get, "/jobs/" + id + "/results");
    expect_problem(r, 500);
    EXPECT_EQ(body(r)["detail"], "run failed: NaN at step 12");
}

TEST_F(RouterTest, DeleteDismissesRunningThenRemoves) {
    const std::string id = submit();
    store.claim_next("w");
    auto d = call(http::verb::delete_, "/jobs/" + id);
    ASSERT_EQ(d.result_int(), 200u);
    EXPECT_EQ(body(d)["status"], "dismissed");
    EXPECT_EQ(control.cancelled, std::vector<std::string>{id});
    expect_problem(call(http::verb::get, "/jobs/" + id + "/results"), 410);
    auto again = call(http::verb::delete_, "/jobs/" + id);
    EXPECT_EQ(again.result_int(), 200u);
    expect_problem(call(http::verb::get, "/jobs/" + id), 404);
    expect_problem(call(http::verb::delete_, "/jobs/" + id), 404);
}

TEST_F(RouterTest, JobListPagingAndFilters) {
    std::vector<std::string> ids;
    for (int i = 0; i < 5; ++i) ids.push_back(submit());
    auto page = body(call(http::verb::get, "/jobs?limit=2"));
    ASSERT_EQ(page["jobs"].size(), 2u);
    EXPECT_EQ(page["jobs"][0]["jobID"], ids[4]);
    std::string next;
    for (const auto& l : page["links"])
        if (l["rel"] == "next") next = l["href"];
    ASSERT_FALSE(next.empty());
    auto page2 = body(call(http::verb::get, next));
    EXPECT_EQ(page2["jobs"][0]["jobID"], ids[2]);
    auto running = body(call(http::verb::get, "/jobs?status=running,failed"));
    EXPECT_EQ(running["jobs"].size(), 0u);
    auto by_process = body(call(http::verb::get, "/jobs?processID=custom&limit=100"));
    EXPECT_EQ(by_process["jobs"].size(), 5u);
}

TEST_F(RouterTest, BearerTokenGuardsAllButHealth) {
    config.token = "s3cret";
    router = std::make_unique<Router>(config, store, control);
    auto r = call(http::verb::get, "/jobs");
    expect_problem(r, 401);
    EXPECT_NE(std::string(r[http::field::www_authenticate]).find("Bearer"), std::string::npos);
    expect_problem(call(http::verb::get, "/jobs", {}, "application/json", "wrong"), 401);
    EXPECT_EQ(call(http::verb::get, "/jobs", {}, "application/json", "s3cret").result_int(), 200u);
    EXPECT_EQ(call(http::verb::get, "/healthz").result_int(), 200u);
}

TEST_F(RouterTest, StaticCalibrationTargetsAreCheckedAndModelFromTakesAJobsParameters) {
    auto bad = call(http::verb::post, "/processes/calibrate_static/execution",
                    R"({"inputs": {"fidelity": "fast", "targets": {"ucs_pa": -68.6e6}}})");
    expect_problem(bad, 422);
    EXPECT_EQ(body(bad)["errors"][0]["pointer"], "/inputs/targets/ucs_pa");
    auto overflow = call(http::verb::post, "/processes/calibrate_static/execution",
                         R"({"inputs": {"targets": {"youngs_pa": 1e999}}})");
    expect_problem(overflow, 400);  // JSON has no infinity: a number beyond double is malformed
    // model_from naming no job, then a job without parameters, then a calibrate_static-like result.
    auto none = call(http::verb::post, "/processes/ucs/execution",
                     R"({"inputs": {"model_from": "00000000-0000-4000-8000-000000000000"}})");
    expect_problem(none, 422);
    EXPECT_EQ(body(none)["errors"][0]["pointer"], "/inputs/model_from");
    const std::string id = submit();
    auto running = call(http::verb::post, "/processes/ucs/execution", json{{"inputs", {{"model_from", id}}}}.dump());
    expect_problem(running, 422);
    auto c = store.claim_next("w");
    store.finish_success(id, c->attempt, R"({"parameters": {"emod": 40e9, "pb_ten": 50e6}})");
    auto ok = call(http::verb::post, "/processes/ucs/execution",
                   json{{"inputs", {{"fidelity", "fast"}, {"model_from", id}}}}.dump());
    ASSERT_EQ(ok.result_int(), 201u) << ok.body();
    const auto stored = store.get(body(ok)["jobID"].get<std::string>());
    ASSERT_TRUE(stored.has_value());
    const json inputs = json::parse(stored->inputs);
    EXPECT_EQ(inputs["model_from"]["emod"], 40e9);  // the job is self-contained
    EXPECT_EQ(demcal::io::resolved_params("ucs", inputs)["pb_ten"], 50e6);
}

// Issue 15: numbers that overflow or that no run could use are 400/422 naming the field, never 500;
// every invalid input is reported at once.
TEST_F(RouterTest, HostileNumbersNameTheirFieldAndAllErrorsComeAtOnce) {
    std::string overflow = demcal::test::execute_body(2000);
    overflow.replace(overflow.find("\"radius\":0.01"), 13, "\"radius\":1e999");
    auto r = call(http::verb::post, "/processes/custom/execution", overflow);
    expect_problem(r, 400);
    EXPECT_EQ(body(r)["errors"][0]["pointer"], "/inputs/disks/0/radius") << r.body();

    std::string huge = demcal::test::execute_body(2000);
    huge.replace(huge.find("\"radius\":0.01"), 13, "\"radius\":1e308");
    r = call(http::verb::post, "/processes/custom/execution", huge);
    expect_problem(r, 422);
    EXPECT_EQ(body(r)["errors"][0]["pointer"], "/inputs/disks/0/radius") << r.body();

    r = call(http::verb::post, "/processes/wave/execution",
             R"({"inputs":{"timestep":1e308,"confining_stress":1e308,"density":1e308,"emdo":1}})");
    expect_problem(r, 422);
    std::set<std::string> pointers;
    const json problem_doc = body(r);
    for (const auto& e : problem_doc["errors"]) pointers.insert(e["pointer"].get<std::string>());
    EXPECT_EQ(pointers, (std::set<std::string>{"/inputs/timestep", "/inputs/confining_stress", "/inputs/density",
                                                "/inputs/emdo"}))
        << r.body();
    EXPECT_NE(r.body().find("did you mean \\\"emod\\\""), std::string::npos) << r.body();
}

TEST_F(RouterTest, ProcessDescriptionsListEveryInputWithUnitRangeAndDefault) {
    for (const char* id : {"calibrate", "custom", "wave"}) {
        const json d = body(call(http::verb::get, std::string("/processes/") + id));
        ASSERT_FALSE(d["inputs"].empty()) << id;
        for (const auto& [name, in] : d["inputs"].items()) {
            EXPECT_TRUE(in["description"].is_string()) << id << "/" << name;
            EXPECT_TRUE(in["schema"].contains("type") || in["schema"].contains("oneOf")) << id << "/" << name;
        }
    }
    const json cal = body(call(http::verb::get, "/processes/calibrate"));
    EXPECT_EQ(cal["inputs"]["eta_target"]["minOccurs"], 1);
    EXPECT_EQ(cal["inputs"]["pb_ten"]["dem:unit"], "Pa");
    EXPECT_EQ(cal["inputs"]["measure"]["schema"]["enum"], json({"peak", "energy"}));
    EXPECT_EQ(cal["inputs"]["tolerance"]["schema"]["default"], 0.02);
}

TEST_F(RouterTest, JobInputsAtEveryState) {
    const std::string id = submit(2000);
    auto r = call(http::verb::get, "/jobs/" + id + "/inputs");
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(body(r)["inputs"]["steps"], 2000);
    EXPECT_EQ(body(r)["processID"], "custom");
    call(http::verb::delete_, "/jobs/" + id);  // dismissed: still there
    EXPECT_EQ(body(call(http::verb::get, "/jobs/" + id + "/inputs"))["inputs"]["steps"], 2000);
}

// Issue 15: a modulus or strength implausible for rock is a 422 naming the field and the likely
// unit, unless the job sets allow_unusual.
TEST_F(RouterTest, ImplausibleInputsAre422UnlessAllowUnusual) {
    auto r = call(http::verb::post, "/processes/ucs/execution",
                  R"({"inputs":{"fidelity":"fast","emod":55}})");
    expect_problem(r, 422);
    const json p = body(r);
    ASSERT_EQ(p["errors"].size(), 3u) << r.body();  // emod, emod vs pb_emod, 0.1 MPa vs 55 Pa
    EXPECT_EQ(p["errors"][0]["pointer"], "/inputs/emod");
    EXPECT_NE(p["errors"][0]["message"].get<std::string>().find("did you mean 55 GPa = 5.5e+10?"), std::string::npos)
        << r.body();
    r = call(http::verb::post, "/processes/ucs/execution",
             R"({"inputs":{"fidelity":"fast","emod":55,"allow_unusual":true}})");
    EXPECT_EQ(r.result_int(), 201u) << r.body();
    const json d = body(call(http::verb::get, "/processes/ucs"));
    EXPECT_EQ(d["inputs"]["allow_unusual"]["schema"]["type"], "boolean");
}

// The job-size cap bounds one run on a worker: a calibrate_static counts its largest child, not
// max_runs x its trial, so the fast Table 3.2 calibration at the paper's 0.05 1/s fits the
// default cap (before: 10 x (ucs + 3 biaxial tests) > 2e10) while a child too big for the cap
// still refuses the calibration.
TEST_F(RouterTest, DefaultFastCalibrateStaticFitsTheDefaultCap) {
    const json table32 = {{"fidelity", "fast"},
                          {"targets", {{"ucs_pa", 68.6e6}, {"youngs_pa", 67.8e9}, {"poisson", 0.25}, {"friction_angle_deg", 30.0}}}};
    auto ok = call(http::verb::post, "/processes/calibrate_static/execution", json{{"inputs", table32}}.dump());
    EXPECT_EQ(ok.result_int(), 201u) << ok.body();
    const double cost = demcal::io::estimate_cost("calibrate_static", table32);
    const demcal::io::Plan p = demcal::io::plan("calibrate_static", table32, {});
    double largest = 0.0;
    for (const auto& c : p.next) {
        const double child = demcal::io::estimate_cost(c["scene"].get<std::string>(), c["params"]);
        EXPECT_LE(child, cost * (1 + 1e-12));
        largest = std::max(largest, child);
    }
    EXPECT_NEAR(cost, largest, 1e-9 * largest);  // the largest child, genesis included
    EXPECT_LT(cost, config.max_cost);
    config.max_cost = 0.5 * cost;
    router = std::make_unique<Router>(config, store, control);
    expect_problem(call(http::verb::post, "/processes/calibrate_static/execution", json{{"inputs", table32}}.dump()), 422);
}
