#include <gtest/gtest.h>

#include <sstream>

#include "client/cli.h"
#include "client/cli_output.h"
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

// Issue 15: --table for column objects (a UCS curve), or a reason; the sweep table with beta_n
// first, eta in % and the child jobs; the key results and every warning of a result.
TEST(CliOutput, ColumnObjectsPrintAsTablesOrSayWhyNot) {
    std::ostringstream out;
    print_value(out, json{{"axial_strain", {0.001, 0.002}}, {"axial_stress_pa", {1e6, 2.5e6}}}, true);
    EXPECT_EQ(out.str(), "axial_strain  axial_stress_pa\n0.001         1e+06\n0.002         2.5e+06\n");
    std::ostringstream rows;
    print_value(rows, json::array({{{"a", 1}, {"b", "x"}}, {{"a", 2}}}), true);
    EXPECT_EQ(rows.str(), "a  b\n1  x\n2  null\n");
    try {
        print_value(out, json{{"axial_strain", {0.001, 0.002}}, {"cracks", {1}}}, true);
        ADD_FAILURE() << "accepted";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("differ in length"), std::string::npos) << e.what();
    }
    try {
        print_value(out, json{{"ucs_pa", 1e8}, {"curve", {{"x", {1}}}}}, true);
        ADD_FAILURE() << "accepted";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("\"curve\" is not a list of numbers"), std::string::npos) << e.what();
    }
    EXPECT_THROW(print_value(out, json(3.0), true), UsageError);
}

TEST(CliOutput, SweepTableHasBetaFirstEtaInPercentAndTheChildJobs) {
    const json sweep = {{"scene", "sweep"},
                        {"rows", {{{"dp_nratio", 0.0}, {"eta_peak", 0.0123}, {"eta_energy", 0.02}},
                                  {{"dp_nratio", 0.5}, {"eta_peak", 0.07}, {"eta_energy", 0.08}}}},
                        {"child_jobs", {"job-a", "job-b"}}};
    const TextTable t = sweep_table(sweep);
    ASSERT_GE(t.columns.size(), 3u);
    EXPECT_EQ(t.columns[0], "beta_n");
    EXPECT_EQ(t.columns[1], "eta_peak [%]");
    EXPECT_EQ(t.columns.back(), "job");
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_DOUBLE_EQ(t.rows[0][1].get<double>(), 1.23);
    EXPECT_DOUBLE_EQ(t.rows[1][0].get<double>(), 0.5);
    EXPECT_EQ(t.rows[1].back(), "job-b");
    const TextTable c = calibrate_table({{"history", {{{"dp_nratio", 0.0}, {"eta", 0.01}}}}});
    EXPECT_EQ(c.columns, (std::vector<std::string>{"beta_n", "eta [%]", "job"}));
    EXPECT_DOUBLE_EQ(c.rows[0][1].get<double>(), 1.0);
}

TEST(CliOutput, KeyResultsAndWarnings) {
    const json ucs = {{"ucs_pa", 6.9e7}, {"youngs_pa", 6.8e10}, {"poisson", 0.25}, {"steps", 10},
                      {"warnings", {"UNUSUAL INPUT (run with allow_unusual): emod"}},
                      {"specimen_warnings", {"porosity 0.2 differs"}}};
    const json k = key_results("ucs", ucs);
    EXPECT_EQ(k, (json{{"ucs_pa", 6.9e7}, {"youngs_pa", 6.8e10}, {"poisson", 0.25}}));
    EXPECT_EQ(key_results("calibrate", {{"status", "exhausted"}, {"beta_n", nullptr}, {"best_beta_n", 0.3}}),
              (json{{"status", "exhausted"}, {"beta_n", nullptr}, {"best_beta_n", 0.3}}));
    EXPECT_EQ(result_warnings(ucs), (std::vector<std::string>{"UNUSUAL INPUT (run with allow_unusual): emod",
                                                             "specimen: porosity 0.2 differs"}));
}

TEST(CliOutput, JobStatesRoundTripAndUnknownIsNotFinal) {
    for (const char* s : {"accepted", "running", "successful", "failed", "dismissed"})
        EXPECT_STREQ(to_string(parse_job_state(s)), s);
    EXPECT_EQ(parse_job_state("succeeded"), JobState::unknown);
    EXPECT_TRUE(is_final_status("dismissed"));
    EXPECT_FALSE(is_final_status("running"));
    EXPECT_FALSE(is_final_status("nonsense"));
}
