#include <gtest/gtest.h>

#include "server/ids.h"
#include "server/target.h"

using namespace demcal::server;

TEST(Target, SegmentsAndQuery) {
    auto t = parse_target("/jobs/abc/results?partial=true&status=a%2Cb&x=1+2");
    ASSERT_TRUE(t);
    EXPECT_EQ(t->segments, (std::vector<std::string>{"jobs", "abc", "results"}));
    EXPECT_EQ(t->query.at("partial"), "true");
    EXPECT_EQ(t->query.at("status"), "a,b");
    EXPECT_EQ(t->query.at("x"), "1 2");
}

TEST(Target, RootTrailingSlashAndEmptyPairs) {
    EXPECT_TRUE(parse_target("/")->segments.empty());
    EXPECT_EQ(parse_target("/jobs/")->segments, std::vector<std::string>{"jobs"});
    auto t = parse_target("/jobs?&&limit=5&flag");
    EXPECT_EQ(t->query.at("limit"), "5");
    EXPECT_EQ(t->query.at("flag"), "");
}

TEST(Target, RejectsMalformed) {
    EXPECT_FALSE(parse_target(""));
    EXPECT_FALSE(parse_target("jobs"));
    EXPECT_FALSE(parse_target("http://x/jobs"));
    EXPECT_FALSE(parse_target("/jobs?x=%4"));
    EXPECT_FALSE(parse_target("/jo%zzbs"));
}

TEST(Target, EncodeDecodeRoundTrip) {
    const std::string s = "a b&c=d/é%";
    EXPECT_EQ(percent_decode(percent_encode(s), false).value(), s);
}

TEST(Ids, UuidShapeAndUniqueness) {
    std::set<std::string> seen;
    for (int i = 0; i < 1000; ++i) {
        auto id = new_job_id();
        EXPECT_TRUE(looks_like_job_id(id)) << id;
        EXPECT_EQ(id[14], '4');
        seen.insert(id);
    }
    EXPECT_EQ(seen.size(), 1000u);
    EXPECT_FALSE(looks_like_job_id("not-an-id"));
    auto ts = now_rfc3339();
    EXPECT_EQ(ts.size(), 24u);
    EXPECT_EQ(ts.back(), 'Z');
}
