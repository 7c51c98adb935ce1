#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "io/job.h"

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
