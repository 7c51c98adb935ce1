#include <gtest/gtest.h>

#include <sstream>

#include "client/cli.h"
#include "client/http_client.h"
#include "client/params.h"

using namespace demcal::client;
using nlohmann::json;

TEST(Params, SetNestedKeysWithJsonOrStringValues) {
    json in = json::object();
    apply_set(in, "fidelity=fast");
    apply_set(in, "contact.emod=1.5e8");
    apply_set(in, "contact.dp_nratio=0.1");
    apply_set(in, "flag=true");
    apply_set(in, "list=[1,2,3]");
    apply_set(in, "quoted=\"42\"");
    apply_set(in, "text=hello world");
    apply_set(in, "n=7");
    EXPECT_EQ(in["fidelity"], "fast");
    EXPECT_DOUBLE_EQ(in["contact"]["emod"].get<double>(), 1.5e8);
    EXPECT_EQ(in["flag"], true);
    EXPECT_EQ(in["list"], json({1, 2, 3}));
    EXPECT_EQ(in["quoted"], "42");
    EXPECT_EQ(in["text"], "hello world");
    EXPECT_TRUE(in["n"].is_number_integer());
    apply_set(in, "contact.emod=2");  // later --set wins
    EXPECT_EQ(in["contact"]["emod"], 2);
}

TEST(Params, MalformedAssignmentsAreUsageErrors) {
    json in = json::object();
    EXPECT_THROW(apply_set(in, "novalue"), UsageError);
    EXPECT_THROW(apply_set(in, "=1"), UsageError);
    EXPECT_THROW(apply_set(in, "a..b=1"), UsageError);
    apply_set(in, "a=1");
    EXPECT_THROW(apply_set(in, "a.b=1"), UsageError);  // a is a number
    EXPECT_EQ(parse_value(std::string(100, '[') + std::string(100, ']')).is_string(), true);
}

TEST(ServerUrlParse, Forms) {
    auto a = parse_server_url("http://127.0.0.1:8080");
    ASSERT_TRUE(a);
    EXPECT_EQ(a->host, "127.0.0.1");
    EXPECT_EQ(a->port, "8080");
    auto b = parse_server_url("http://example.test/demcal/");
    ASSERT_TRUE(b);
    EXPECT_EQ(b->port, "80");
    EXPECT_EQ(b->base_path, "/demcal");
    auto c = parse_server_url("[::1]:9000");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->host, "::1");
    EXPECT_FALSE(parse_server_url("https://x:1"));
    EXPECT_FALSE(parse_server_url("http://:80"));
    EXPECT_FALSE(parse_server_url("http://h:port"));
}

TEST(Cli, UsageErrorsExit2AndUnreachableExit3) {
    std::ostringstream out, err;
    const char* none[] = {"demcal"};
    EXPECT_EQ(run_cli(1, none, {out, err, false}), exit_usage);
    const char* bad_url[] = {"demcal", "--server", "ftp://x", "jobs"};
    EXPECT_EQ(run_cli(4, bad_url, {out, err, false}), exit_usage);
    const char* bad_set[] = {"demcal", "--server", "http://127.0.0.1:1", "submit", "custom", "--set", "oops"};
    EXPECT_EQ(run_cli(7, bad_set, {out, err, false}), exit_usage);
    std::ostringstream err2;
    const char* down[] = {"demcal", "--server", "http://127.0.0.1:1", "jobs"};
    EXPECT_EQ(run_cli(4, down, {out, err2, false}), exit_unreachable);
    EXPECT_NE(err2.str().find("cannot connect"), std::string::npos) << err2.str();
    const std::string line = err2.str();
    EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);  // one readable line
}
