// Live responses against openapi.yaml's schemas: the openapi_lint step writes the dereferenced
// component schemas (build/openapi-schemas.json); a small validator for the JSON Schema subset
// openapi.yaml uses (type, nullable, required, properties, additionalProperties, items, enum,
// allOf/anyOf/oneOf, minimum/maximum) checks statusInfo, problem, process list, job list and more.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "tests/server/server_process.h"

using nlohmann::json;
using demcal::test::ServerProcess;
using demcal::test::TempDir;

namespace {

bool type_ok(const std::string& type, const json& v) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "integer") return v.is_number_integer();
    if (type == "number") return v.is_number();
    if (type == "boolean") return v.is_boolean();
    return false;
}

// Appends "path: reason" for every violation.
void validate(const json& schema, const json& v, const std::string& path, std::vector<std::string>& errors) {
    if (!schema.is_object()) return;
    if (v.is_null() && schema.value("nullable", false)) return;
    if (schema.contains("allOf"))
        for (const auto& s : schema["allOf"]) validate(s, v, path, errors);
    for (const char* any : {"anyOf", "oneOf"}) {
        if (!schema.contains(any)) continue;
        bool matched = false;
        for (const auto& s : schema[any]) {
            std::vector<std::string> e;
            validate(s, v, path, e);
            matched = matched || e.empty();
        }
        if (!matched) errors.push_back(path + ": matches none of " + any);
    }
    if (schema.contains("type") && !type_ok(schema["type"], v)) {
        errors.push_back(path + ": expected " + schema["type"].get<std::string>() + ", got " + v.dump().substr(0, 60));
        return;
    }
    if (schema.contains("enum")) {
        bool found = false;
        for (const auto& e : schema["enum"]) found = found || e == v;
        if (!found) errors.push_back(path + ": " + v.dump() + " not in enum");
    }
    if (v.is_number()) {
        if (schema.contains("minimum") && v.get<double>() < schema["minimum"].get<double>())
            errors.push_back(path + ": below minimum");
        if (schema.contains("maximum") && v.get<double>() > schema["maximum"].get<double>())
            errors.push_back(path + ": above maximum");
    }
    if (v.is_object()) {
        if (schema.contains("required"))
            for (const auto& r : schema["required"])
                if (!v.contains(r.get<std::string>())) errors.push_back(path + ": missing required " + r.get<std::string>());
        const json props = schema.value("properties", json::object());
        for (const auto& [k, child] : v.items()) {
            if (props.contains(k)) {
                validate(props[k], child, path + "/" + k, errors);
            } else if (schema.contains("additionalProperties")) {
                const auto& ap = schema["additionalProperties"];
                if (ap.is_boolean() && !ap.get<bool>()) errors.push_back(path + ": unexpected property " + k);
                if (ap.is_object()) validate(ap, child, path + "/" + k, errors);
            }
        }
    }
    if (v.is_array() && schema.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i) validate(schema["items"], v[i], path + "/" + std::to_string(i), errors);
}

class OpenApiLive : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        std::ifstream f(std::string(DEMCAL_BINARY_DIR) + "/openapi-schemas.json");
        if (f) schemas_ = json::parse(f);
    }
    void SetUp() override {
        if (schemas_.is_null()) GTEST_SKIP() << "openapi-schemas.json missing: run the openapi_lint test first";
    }
    void conforms(const std::string& schema, const std::string& body, const std::string& what) {
        ASSERT_TRUE(schemas_.contains(schema)) << schema;
        json v = json::parse(body, nullptr, false);
        ASSERT_FALSE(v.is_discarded()) << what << ": not JSON: " << body.substr(0, 200);
        std::vector<std::string> errors;
        validate(schemas_[schema], v, what, errors);
        for (const auto& e : errors) ADD_FAILURE() << schema << " violation: " << e;
    }
    static inline json schemas_;
};

}  // namespace

TEST_F(OpenApiLive, ResponsesMatchSchemas) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1"});
    auto c = server.client();
    conforms("LandingPage", c.get("/").body, "GET /");
    conforms("ConfClasses", c.get("/conformance").body, "GET /conformance");
    conforms("Health", c.get("/healthz").body, "GET /healthz");
    conforms("ProcessList", c.get("/processes").body, "GET /processes");
    const json processes = json::parse(c.get("/processes").body);
    for (const auto& p : processes["processes"]) {
        const std::string path = "/processes/" + p["id"].get<std::string>();
        conforms("Process", c.get(path).body, "GET " + path);
    }

    auto created = c.request("POST", "/processes/custom/execution", demcal::test::execute_body(3000));
    ASSERT_EQ(created.status, 201);
    conforms("StatusInfo", created.body, "POST execution (201)");
    const std::string id = json::parse(created.body)["jobID"];
    conforms("Problem", c.get("/jobs/" + id + "/results").body, "results not ready");
    for (int i = 0; i < 200; ++i) {
        auto s = c.get("/jobs/" + id);
        conforms("StatusInfo", s.body, "GET /jobs/{id}");
        if (json::parse(s.body)["status"] == "successful") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    conforms("Result", c.get("/jobs/" + id + "/results").body, "GET results");
    c.request("POST", "/processes/custom/execution", demcal::test::execute_body(1001));
    conforms("JobList", c.get("/jobs?limit=1").body, "GET /jobs?limit=1");
    conforms("JobList", c.get("/jobs").body, "GET /jobs");

    conforms("Problem", c.request("POST", "/processes/custom/execution", "{oops").body, "400");
    conforms("Problem", c.request("POST", "/processes/custom/execution", "{}", "text/plain").body, "415");
    conforms("Problem", c.request("POST", "/processes/custom/execution", R"({"inputs":{"disks":1}})").body, "422");
    conforms("Problem", c.get("/jobs/00000000-0000-4000-8000-000000000000").body, "404");
    conforms("Problem", c.request("PUT", "/processes").body, "405");
    auto del = c.request("DELETE", "/jobs/" + id);
    conforms("StatusInfo", del.body, "DELETE");
}
