// The demcal CLI against a live demcal-server (fake runner): exit codes and --json output.

#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "client/cli.h"
#include "tests/server/server_process.h"

using namespace demcal::client;
using demcal::test::ServerProcess;
using demcal::test::TempDir;
using nlohmann::json;

namespace {

struct Run {
    int code;
    std::string out;
    std::string err;
};

Run cli(const std::string& server, std::vector<std::string> args) {
    std::vector<std::string> all = {"demcal", "--server", server};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<const char*> argv;
    for (const auto& a : all) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_cli(static_cast<int>(argv.size()), argv.data(), {out, err, false});
    return {code, out.str(), err.str()};
}

struct CliLive : ::testing::Test {
    TempDir dir;
    std::unique_ptr<ServerProcess> server;
    std::string params;
    void SetUp() override {
        server = std::make_unique<ServerProcess>(dir.str(), std::vector<std::string>{"--workers", "2"});
        params = dir.str("params.json");
        std::ofstream(params) << demcal::test::custom_inputs(2000);
    }
};

}  // namespace

TEST_F(CliLive, SubmitWaitResultJson) {
    auto r = cli(server->url(), {"--json", "submit", "custom", "--params", params, "--set", "steps=3000", "--wait"});
    ASSERT_EQ(r.code, exit_ok) << r.err;
    json st = json::parse(r.out);
    EXPECT_EQ(st["status"], "successful");
    const std::string id = st["jobID"];
    auto res = cli(server->url(), {"--json", "result", id});
    ASSERT_EQ(res.code, exit_ok) << res.err;
    EXPECT_EQ(json::parse(res.out)["steps"], 3000);  // --set applied over --params
    auto to_dir = cli(server->url(), {"result", id, "-o", dir.str("out")});
    EXPECT_EQ(to_dir.code, exit_ok);
    EXPECT_TRUE(std::filesystem::exists(dir.str("out/" + id + ".json")));
    auto steps = cli(server->url(), {"result", id, "--get", "steps"});
    EXPECT_EQ(steps.out, "3000\n");
    auto missing = cli(server->url(), {"result", id, "--get", "nope.x"});
    EXPECT_EQ(missing.code, exit_usage);
    auto status = cli(server->url(), {"status", id});
    EXPECT_EQ(status.code, exit_ok);
    EXPECT_NE(status.out.find("successful"), std::string::npos);
    auto list = cli(server->url(), {"--json", "jobs", "--status", "successful", "--limit", "5"});
    EXPECT_EQ(list.code, exit_ok);
    EXPECT_EQ(json::parse(list.out)["jobs"].size(), 1u);
    auto procs = cli(server->url(), {"processes"});
    EXPECT_EQ(procs.code, exit_ok);
    EXPECT_NE(procs.out.find("custom"), std::string::npos);
}

TEST_F(CliLive, PlainSubmitPrintsIdThenWaitAndCancel) {
    auto r = cli(server->url(), {"submit", "custom", "--params", params, "--set", "steps=600000"});
    ASSERT_EQ(r.code, exit_ok) << r.err;
    const std::string id = r.out.substr(0, r.out.find('\n'));
    EXPECT_EQ(id.size(), 36u);
    auto c = cli(server->url(), {"cancel", id});
    EXPECT_EQ(c.code, exit_ok) << c.err;
    auto w = cli(server->url(), {"wait", id});
    EXPECT_EQ(w.code, exit_job_failed) << w.err;  // dismissed
    EXPECT_NE(w.out.find("dismissed"), std::string::npos);
}

TEST_F(CliLive, FailedJobExits1AndRefusalsExit2) {
    auto f = cli(server->url(), {"submit", "custom", "--params", params, "--set", "steps=1001", "--wait"});
    EXPECT_EQ(f.code, exit_job_failed);
    EXPECT_NE(f.out.find("failed"), std::string::npos);
    const std::string id = f.out.substr(0, 36);
    auto res = cli(server->url(), {"result", id});
    EXPECT_EQ(res.code, exit_job_failed);
    EXPECT_NE(res.err.find("fake failure"), std::string::npos) << res.err;
    auto invalid = cli(server->url(), {"submit", "custom", "--set", "disks=5"});
    EXPECT_EQ(invalid.code, exit_usage);
    EXPECT_NE(invalid.err.find("422"), std::string::npos) << invalid.err;
    EXPECT_EQ(std::count(invalid.err.begin(), invalid.err.end(), '\n'), 1);
    auto unknown = cli(server->url(), {"status", "00000000-0000-4000-8000-000000000000"});
    EXPECT_EQ(unknown.code, exit_usage);
    auto bad_process = cli(server->url(), {"submit", "nope"});
    EXPECT_EQ(bad_process.code, exit_usage);
}

TEST_F(CliLive, BinaryExitCodes) {
    // The real executable, for the process-level contract (exit status, stdout).
    const std::string cmd = demcal::test::cli_binary() + " --server " + server->url() + " --json processes";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_TRUE(p);
    std::string out;
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
    const int st = ::pclose(p);
    EXPECT_EQ(WEXITSTATUS(st), 0);
    EXPECT_GE(json::parse(out)["processes"].size(), 1u);
    const int down = std::system((demcal::test::cli_binary() + " --server http://127.0.0.1:1 jobs 2>/dev/null").c_str());
    EXPECT_EQ(WEXITSTATUS(down), exit_unreachable);
}

TEST_F(CliLive, WorkflowPaperChainsTheCalibratedModelIntoSweepAndCalibrate) {
    // The fake runner measures nothing, so calibrate_static ends `unreachable` at once; what is
    // tested here is the chain: three jobs, the later two built on the first by model_from, and
    // one summary document.
    auto r = cli(server->url(), {"--json", "workflow", "paper", "--fidelity", "fast", "--static-set", "strain_rate=2", "--sweep-set",
                                 "dp_nratio_values=[0.2]", "--calibrate-set", "max_runs=2", "--timeout", "60"});
    ASSERT_EQ(r.code, exit_ok) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["workflow"], "paper");
    EXPECT_EQ(s["calibrate_static"]["status"], "unreachable");
    EXPECT_EQ(s["calibrate_static"]["targets"]["poisson"]["value"], 0.25);  // Table 3.2
    for (const char* stage : {"sweep", "calibrate"}) {
        auto st = cli(server->url(), {"--json", "result", s[stage]["job"].get<std::string>(), "--get", "provenance.params"});
        ASSERT_EQ(st.code, exit_ok) << st.err;
        const json used = json::parse(st.out);
        EXPECT_EQ(used["fidelity"], "fast") << stage;
        EXPECT_EQ(used["emod"], s["calibrate_static"]["free_parameters"]["emod"]) << stage;  // via model_from
    }
    EXPECT_EQ(s["sweep"]["rows"].size(), 2u);  // beta 0 and 0.2
    auto bad = cli(server->url(), {"workflow", "nonsense"});
    EXPECT_EQ(bad.code, exit_usage);
}

// Issue 15: cancel is not delete; rm needs --yes; --timeout has its own exit code; --json after
// the subcommand; a process's inputs as a table; --params takes a demcal-run job file.
TEST_F(CliLive, CancelIsNotDeleteAndExitCodesAreHonest) {
    auto done = cli(server->url(), {"submit", "custom", "--params", params, "--wait", "--json"});
    ASSERT_EQ(done.code, exit_ok) << done.err;
    const std::string id = json::parse(done.out)["jobID"];
    auto c = cli(server->url(), {"cancel", id});
    EXPECT_EQ(c.code, exit_usage);
    EXPECT_NE(c.err.find("demcal rm " + id + " --yes"), std::string::npos) << c.err;
    EXPECT_EQ(cli(server->url(), {"status", id}).code, exit_ok);  // still there
    EXPECT_EQ(cli(server->url(), {"rm", id}).code, exit_usage);   // no --yes
    EXPECT_EQ(cli(server->url(), {"rm", id, "--yes"}).code, exit_ok);
    EXPECT_EQ(cli(server->url(), {"status", id}).code, exit_usage);  // gone: 404

    auto slow = cli(server->url(), {"submit", "custom", "--params", params, "--set", "steps=600000", "--wait",
                                    "--timeout", "0.3"});
    EXPECT_EQ(slow.code, exit_timeout) << slow.err;
    EXPECT_NE(slow.err.find("demcal wait "), std::string::npos) << slow.err;

    const std::string job_file = dir.str("job.json");
    std::ofstream(job_file) << R"({"scene": "custom", "params": )" << demcal::test::custom_inputs(1000) << "}";
    auto from_file = cli(server->url(), {"submit", "custom", "--params", job_file, "--wait"});
    EXPECT_EQ(from_file.code, exit_ok) << from_file.err;

    auto inputs = cli(server->url(), {"processes", "calibrate"});
    ASSERT_EQ(inputs.code, exit_ok) << inputs.err;
    EXPECT_NE(inputs.out.find("eta_target *"), std::string::npos) << inputs.out;
    EXPECT_NE(inputs.out.find("peak|energy"), std::string::npos) << inputs.out;
    EXPECT_NE(inputs.out.find("pb_ten"), std::string::npos);
    auto j = cli(server->url(), {"processes", "ucs", "--json"});
    ASSERT_EQ(j.code, exit_ok) << j.err;
    EXPECT_TRUE(json::parse(j.out)["inputs"].contains("emod"));
}

// Issue 15: a calibration that ends without an answer exits 4 from `submit --wait` and from
// `wait`, says why on stderr, and its result holds beta_n null and the best point instead.
TEST_F(CliLive, CalibrationWithoutAnAnswerExits4) {
    // The fake runner's wave gives eta = 0.01 + 0.05 dp_nratio: 0.005 is below eta_0.
    auto r = cli(server->url(), {"submit", "calibrate", "--set", "fidelity=fast", "--set", "eta_target=0.005", "--wait"});
    EXPECT_EQ(r.code, exit_not_converged) << r.err;
    EXPECT_NE(r.err.find("calibration unreachable"), std::string::npos) << r.err;
    const std::string id = r.out.substr(0, 36);
    auto w = cli(server->url(), {"wait", id});
    EXPECT_EQ(w.code, exit_not_converged) << w.err;
    auto res = cli(server->url(), {"--json", "result", id});
    ASSERT_EQ(res.code, exit_ok) << res.err;
    const json cal = json::parse(res.out);
    EXPECT_TRUE(cal["beta_n"].is_null()) << res.out;
    EXPECT_EQ(cal["best_beta_n"], 0.0);
    EXPECT_EQ(cal["best_eta"], 0.01);
    // Out of runs before the target (0.055 needs dp_nratio 0.9; two runs: beta 0 and one guess).
    auto e = cli(server->url(), {"submit", "calibrate", "--set", "fidelity=fast", "--set", "eta_target=0.055", "--set",
                                 "max_runs=2", "--set", "tolerance=0.001", "--wait"});
    EXPECT_EQ(e.code, exit_not_converged) << e.err;
    EXPECT_NE(e.err.find("calibration exhausted"), std::string::npos) << e.err;
    // A converged one exits 0 (eta_0 = 0.01 is the target).
    auto ok = cli(server->url(), {"submit", "calibrate", "--set", "fidelity=fast", "--set", "eta_target=0.01", "--wait"});
    EXPECT_EQ(ok.code, exit_ok) << ok.err;
}

// Issue 15: --wait ends with the key results, the sweep's table (beta_n first, eta in %, child
// jobs) and every warning (an allow_unusual run's included); --json numbers round-trip.
TEST_F(CliLive, WaitPrintsKeyResultsTablesAndWarningsAndJsonIsFullPrecision) {
    auto r = cli(server->url(), {"submit", "sweep", "--set", "fidelity=fast", "--set", "dp_nratio_values=[0.1,0.2]",
                                 "--set", "emod=55", "--set", "allow_unusual=true", "--wait"});
    ASSERT_EQ(r.code, exit_ok) << r.err;
    const std::string id = r.out.substr(0, 36);
    EXPECT_NE(r.out.find("  eta0_peak: 0.01\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("beta_n  eta_peak [%]"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("demcal: warning: UNUSUAL INPUT (run with allow_unusual): emod = 55 Pa"), std::string::npos)
        << r.err;
    // the table's job column holds the children's ids, in plan order
    auto kids = cli(server->url(), {"--json", "jobs", "--parent", id});
    ASSERT_EQ(kids.code, exit_ok);
    std::map<int, std::string> by_index;
    const json kid_list = json::parse(kids.out);
    for (const auto& k : kid_list["jobs"]) by_index[k["dem:childIndex"].get<int>()] = k["jobID"].get<std::string>();
    ASSERT_EQ(by_index.size(), 3u) << kids.out << r.out;
    auto table = cli(server->url(), {"result", id, "--table"});
    ASSERT_EQ(table.code, exit_ok) << table.err;
    std::istringstream lines(table.out);
    std::string header, row0, row1;
    std::getline(lines, header);
    std::getline(lines, row0);
    std::getline(lines, row1);
    EXPECT_EQ(header.rfind("beta_n", 0), 0u) << table.out;
    EXPECT_NE(header.find("eta_peak [%]"), std::string::npos);
    EXPECT_EQ(row1.rfind("0.1 ", 0), 0u) << table.out;
    EXPECT_NE(row1.find(" 1.5 "), std::string::npos) << table.out;  // eta = 0.015 as 1.5 %
    EXPECT_NE(row1.find(by_index[1]), std::string::npos) << table.out;
    EXPECT_NE(row0.find(by_index[0]), std::string::npos) << table.out;
    // --json: every digit (0.01 + 0.05 * 0.1 is not 0.015 in binary); for people, 5 digits.
    auto precise = cli(server->url(), {"--json", "result", id, "--get", "rows.1.eta_peak"});
    ASSERT_EQ(precise.code, exit_ok) << precise.err;
    EXPECT_EQ(json::parse(precise.out).get<double>(), 0.01 + 0.05 * 0.1);
    EXPECT_EQ(cli(server->url(), {"result", id, "--get", "rows.1.eta_peak"}).out, "0.015\n");
    // --json --wait: the status document plus the key results and the warnings
    auto j = cli(server->url(), {"--json", "wait", id});
    ASSERT_EQ(j.code, exit_ok) << j.err;
    const json doc = json::parse(j.out);
    EXPECT_EQ(doc["status"], "successful");
    EXPECT_EQ(doc["key_results"]["points_total"], 3);
    EXPECT_EQ(doc["warnings"][0].get<std::string>().rfind("UNUSUAL INPUT", 0), 0u) << j.out;
    // not a table: said why
    auto notab = cli(server->url(), {"result", id, "--get", "provenance", "--table"});
    EXPECT_EQ(notab.code, exit_usage);
    EXPECT_NE(notab.err.find("not a table"), std::string::npos) << notab.err;
}

// The same workflow against the real demcal-run at fast fidelity (the fake runner above measures
// nothing): the calibration's children measure the model, the sweep and the calibration run real
// waves on the calibrated model. Kept to a few minutes: two calibration trials at 2 1/s and two
// confinements, a one-point sweep and a two-run calibration.
TEST_F(CliLive, WorkflowPaperRunsOnTheRealRunner) {
    TempDir real_dir;
    ServerProcess real(real_dir.str(), {"--workers", "2"}, demcal::test::real_runner());
    auto r = cli(real.url(), {"--json", "workflow", "paper", "--fidelity", "fast", "--static-set", "strain_rate=2",
                              "--static-set", "max_runs=2", "--static-set", "confining_pa=[1e6,10e6]", "--sweep-set",
                              "dp_nratio_values=[0.2]", "--calibrate-set", "max_runs=2", "--timeout", "900"});
    ASSERT_EQ(r.code, exit_ok) << r.err;
    const json s = json::parse(r.out);
    const json& cs = s["calibrate_static"];
    std::printf("[ report ] workflow on demcal-run: calibrate_static %s after %d trials, achieved %s; sweep eta0 %s; "
                "calibrate %s beta_n %s\n",
                cs["status"].get<std::string>().c_str(), cs["iterations"].get<int>(), cs["achieved"].dump().c_str(),
                s["sweep"]["eta0_peak"].dump().c_str(), s["calibrate"]["status"].dump().c_str(),
                s["calibrate"]["beta_n"].dump().c_str());
    // Two trials of ucs + biaxial ran and measured every Table 3.2 target.
    EXPECT_TRUE(cs["status"] == "converged" || cs["status"] == "exhausted" || cs["status"] == "unreachable") << cs.dump();
    EXPECT_GE(cs["iterations"].get<int>(), 1);
    EXPECT_LE(cs["iterations"].get<int>(), 2);
    for (const char* k : {"ucs_pa", "youngs_pa", "poisson", "friction_angle_deg"}) EXPECT_TRUE(cs["achieved"].contains(k)) << k;
    EXPECT_GT(cs["achieved"]["ucs_pa"].get<double>(), 1e6);
    EXPECT_GT(cs["achieved"]["youngs_pa"].get<double>(), 1e9);
    EXPECT_GT(cs["achieved"]["friction_angle_deg"].get<double>(), 0.0);
    // The waves ran on the calibrated model and measured an attenuation.
    ASSERT_EQ(s["sweep"]["rows"].size(), 2u);
    for (const auto& row : s["sweep"]["rows"]) EXPECT_TRUE(row.dump().find("eta") != std::string::npos) << row.dump();
    EXPECT_TRUE(s["sweep"]["eta0_peak"].is_number());
    EXPECT_FALSE(s["calibrate"]["status"].get<std::string>().empty());
    for (const char* stage : {"sweep", "calibrate"}) {
        auto st = cli(real.url(), {"--json", "result", s[stage]["job"].get<std::string>(), "--get", "provenance.params"});
        ASSERT_EQ(st.code, exit_ok) << st.err;
        const json used = json::parse(st.out);
        EXPECT_EQ(used["emod"], cs["free_parameters"]["emod"]) << stage;
        EXPECT_EQ(used["pb_ten"], cs["free_parameters"]["pb_ten"]) << stage;
    }
}
