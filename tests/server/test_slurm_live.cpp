// demcal-server with --executor slurm on a real single-node Slurm (tests/server/slurm_cluster.h),
// running the real demcal-run (a fast sweep on the chain geometry: the smallest real sweep) or
// fake_runner (for the time limit). Each test starts its own cluster and stops it by pid.
//
// Skipped, with the reason printed, only when the Slurm daemons cannot start here.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/server_process.h"
#include "tests/server/slurm_cluster.h"

using demcal::test::ServerProcess;
using demcal::test::SlurmCluster;
using demcal::test::TempDir;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// 6 points + beta_n = 0, fast fidelity, the 1D chain (the cheapest real wave run).
const std::string sweep_body =
    R"({"inputs":{"fidelity":"fast","geometry":"chain","dp_nratio_values":[0.1,0.2,0.3,0.4,0.5,0.6],"include_zero":true}})";

json get_json(demcal::client::HttpClient& c, const std::string& path) {
    auto r = c.get(path);
    EXPECT_EQ(r.status, 200) << path << ": " << r.body;
    return json::parse(r.body, nullptr, false);
}

std::string post(demcal::client::HttpClient& c, const std::string& process, const std::string& body) {
    auto r = c.request("POST", "/processes/" + process + "/execution", body);
    EXPECT_EQ(r.status, 201) << r.body;
    return json::parse(r.body).value("jobID", "");
}

json wait_final(demcal::client::HttpClient& c, const std::string& id, std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    json s;
    while (Clock::now() < deadline) {
        s = get_json(c, "/jobs/" + id);
        if (s["status"] == "successful" || s["status"] == "failed" || s["status"] == "dismissed") return s;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return s;
}

int count_children(demcal::client::HttpClient& c, const std::string& id, const std::string& status) {
    int n = 0;
    const json list = get_json(c, "/jobs?parent=" + id + "&limit=1000");
    for (const auto& k : list["jobs"]) n += k["status"] == status ? 1 : 0;
    return n;
}

// The sweep's rows from a local-executor server (the reference for the Slurm runs).
json local_rows() {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::real_runner());
    auto c = server.client();
    const std::string id = post(c, "sweep", sweep_body);
    const json s = wait_final(c, id, std::chrono::seconds(120));
    EXPECT_EQ(s["status"], "successful") << s.dump();
    return get_json(c, "/jobs/" + id + "/results")["rows"];
}

std::vector<std::string> slurm_args(const std::string& shared, std::vector<std::string> more = {}) {
    std::vector<std::string> a = {"--executor", "slurm", "--shared-dir", shared, "--slurm-poll-ms", "250"};
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

// Job name -> number of sbatch calls, from the executor's submissions.log ("<time> sbatch <id> <name>").
std::map<std::string, int> submitted_names(const std::string& path) {
    std::map<std::string, int> n;
    std::ifstream f(path);
    for (std::string line; std::getline(f, line);)
        if (line.find(" sbatch ") != std::string::npos) ++n[line.substr(line.rfind(' ') + 1)];
    return n;
}

// Job name -> number of finished Slurm jobs, from Slurm's jobcomp/filetxt file ("... Name=<name> ...").
std::map<std::string, int> finished_names(const std::string& path) {
    std::map<std::string, int> n;
    std::ifstream f(path);
    for (std::string line; std::getline(f, line);) {
        const auto at = line.find(" Name=");
        if (at == std::string::npos) continue;
        const auto from = at + 6;
        ++n[line.substr(from, line.find(' ', from) - from)];
    }
    return n;
}

class SlurmLive : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string why = cluster_.start();
        if (!why.empty()) {
            std::printf("[  SKIP    ] Slurm daemons cannot start here: %s\n", why.c_str());
            GTEST_SKIP() << "Slurm daemons cannot start here: " << why;
        }
    }
    SlurmCluster cluster_;
};

}  // namespace

TEST_F(SlurmLive, SlurmSweepRowsEqualLocalExecutor) {
    const json reference = local_rows();
    ASSERT_EQ(reference.size(), 7u) << reference.dump().substr(0, 300);

    TempDir dir;
    ServerProcess server(dir.str(), slurm_args(dir.str("shared")), demcal::test::real_runner());
    auto c = server.client();
    const std::string id = post(c, "sweep", sweep_body);
    const json s = wait_final(c, id, std::chrono::seconds(120));
    ASSERT_EQ(s["status"], "successful") << s.dump();
    EXPECT_EQ(get_json(c, "/jobs/" + id + "/results")["rows"], reference);  // same seeds: identical numbers
    EXPECT_EQ(count_children(c, id, "successful"), 7);
    // Every child went through sbatch exactly once, and Slurm recorded each as COMPLETED.
    const auto submitted = submitted_names(dir.str("shared/slurm/submissions.log"));
    EXPECT_EQ(submitted.size(), 7u);
    for (const auto& [name, n] : submitted) EXPECT_EQ(n, 1) << name;
    int completed = 0;
    std::ifstream comp(cluster_.jobcomp());
    for (std::string line; std::getline(comp, line);)
        completed += line.find("Name=demcal.") != std::string::npos && line.find("JobState=COMPLETED") != std::string::npos;
    EXPECT_EQ(completed, 7);
}

TEST_F(SlurmLive, SlurmCancelRunningSweepLeavesNoSlurmJob) {
    TempDir dir;
    ServerProcess server(dir.str(), slurm_args(dir.str("shared")), demcal::test::real_runner());
    auto c = server.client();
    // The default (2D specimen) geometry: each point runs for seconds, long enough to cancel.
    const std::string id =
        post(c, "sweep", R"({"inputs":{"fidelity":"fast","dp_nratio_values":[0.1,0.3,0.5],"include_zero":true}})");
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline && count_children(c, id, "running") == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_GT(count_children(c, id, "running"), 0) << "no child reached Slurm";
    ASSERT_FALSE(cluster_.active_jobs().empty());
    ASSERT_EQ(c.request("DELETE", "/jobs/" + id).status, 200);
    const auto gone_by = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < gone_by && !cluster_.active_jobs().empty())
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(cluster_.active_jobs().empty()) << "squeue still lists jobs";
    EXPECT_EQ(get_json(c, "/jobs/" + id)["status"], "dismissed");
    EXPECT_EQ(count_children(c, id, "running") + count_children(c, id, "accepted"), 0);
}

// Two crashes: one between an accepted sbatch and recording its id (test hook), one kill -9 while
// Slurm jobs run. After the restarts the sweep completes, each point submitted exactly once.
TEST_F(SlurmLive, SlurmKill9MidSweepRestartRunsEachPointOnce) {
    const json reference = local_rows();
    TempDir dir;
    const std::string shared = dir.str("shared");
    std::string id;
    {
        ServerProcess crashing(dir.str(), slurm_args(shared), demcal::test::real_runner(),
                               {{"DEMCAL_TEST_EXIT_AFTER_SBATCH", "3"}});
        auto c = crashing.client();
        id = post(c, "sweep", sweep_body);
        const auto deadline = Clock::now() + std::chrono::seconds(60);
        while (Clock::now() < deadline && submitted_names(shared + "/slurm/submissions.log").size() < 3)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the hook exits right after logging
    }
    {
        ServerProcess second(dir.str(), slurm_args(shared), demcal::test::real_runner());
        auto c = second.client();
        const auto deadline = Clock::now() + std::chrono::seconds(60);
        while (Clock::now() < deadline && count_children(c, id, "successful") < 4)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ASSERT_LT(count_children(c, id, "successful"), 7) << "too late to crash mid-sweep";
        second.kill9();
    }
    ServerProcess third(dir.str(), slurm_args(shared), demcal::test::real_runner());
    auto c = third.client();
    const json s = wait_final(c, id, std::chrono::seconds(120));
    ASSERT_EQ(s["status"], "successful") << s.dump();
    EXPECT_EQ(get_json(c, "/jobs/" + id + "/results")["rows"], reference);

    // No duplicate sbatch: 7 children, each name (job id + attempt 1) submitted and run once.
    const auto submitted = submitted_names(shared + "/slurm/submissions.log");
    EXPECT_EQ(submitted.size(), 7u);
    for (const auto& [name, n] : submitted) {
        EXPECT_EQ(n, 1) << "submitted " << n << " times: " << name;
        EXPECT_EQ(name.substr(name.size() - 2), ".1") << "a second attempt: " << name;
    }
    const auto ran = finished_names(cluster_.jobcomp());
    EXPECT_EQ(ran.size(), 7u);
    for (const auto& [name, n] : ran) EXPECT_EQ(n, 1) << name << " ran " << n << " times";
    // Both recovery paths were taken: the unrecorded sbatch found by name, running jobs adopted.
    std::ifstream log(dir.str("server.log"));
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("found its unrecorded sbatch"), std::string::npos);
    EXPECT_NE(text.find("adopting Slurm run"), std::string::npos);
}

TEST_F(SlurmLive, SlurmTimeLimitFailsWithTheReason) {
    TempDir dir;
    ServerProcess server(dir.str(), slurm_args(dir.str("shared"), {"--slurm-time", "1"}), demcal::test::fake_runner());
    auto c = server.client();
    // fake_runner sleeps steps/10 ms: 10^6 steps outlast the 1-minute limit many times over.
    const std::string id = post(c, "custom", demcal::test::execute_body(1000000));
    const json s = wait_final(c, id, std::chrono::seconds(150));
    ASSERT_EQ(s["status"], "failed") << s.dump();
    EXPECT_NE(s["message"].get<std::string>().find("TIMEOUT"), std::string::npos) << s["message"];
    EXPECT_NE(s["message"].get<std::string>().find("time limit"), std::string::npos) << s["message"];
    EXPECT_TRUE(cluster_.active_jobs().empty());
}

// An infrastructure failure (the node goes down under a running job: NODE_FAIL) is requeued
// within --max-attempts and the run completes on the next attempt.
TEST_F(SlurmLive, SlurmNodeFailureIsRequeuedWithinMaxAttempts) {
    TempDir dir;
    ServerProcess server(dir.str(), slurm_args(dir.str("shared"), {"--max-attempts", "2"}), demcal::test::fake_runner());
    auto c = server.client();
    // 2000 steps, not 600: the node must go down while the run is still on it; the shorter run
    // could finish first on a loaded machine (seen once: attempt 1 succeeded before scontrol took
    // the node down).
    const std::string id = post(c, "custom", demcal::test::execute_body(2000));
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < deadline &&
           demcal::test::shell_output("squeue -h -t running -o %i").find_first_of("0123456789") == std::string::npos)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_FALSE(cluster_.active_jobs().empty());
    int st = 0;
    const std::string down = demcal::test::shell_output("scontrol update nodename=localhost state=down reason=demcal-test 2>&1", &st);
    ASSERT_EQ(st, 0) << down;
    const auto requeued_by = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < requeued_by && get_json(c, "/jobs/" + id)["dem:attempt"] == 1)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    // ReturnToService=2 usually brings the node back by itself; resume it in case it did not.
    demcal::test::shell_output("scontrol update nodename=localhost state=resume >/dev/null 2>&1");
    const json s = wait_final(c, id, std::chrono::seconds(120));
    ASSERT_EQ(s["status"], "successful") << s.dump();
    EXPECT_EQ(s["dem:attempt"], 2);
    const auto submitted = submitted_names(dir.str("shared/slurm/submissions.log"));
    EXPECT_EQ(submitted.size(), 2u);
    EXPECT_EQ(submitted.count("demcal." + id + ".1"), 1u);
    EXPECT_EQ(submitted.count("demcal." + id + ".2"), 1u);
    EXPECT_NE(finished_names(cluster_.jobcomp()).count("demcal." + id + ".1"), 0u);
}
