// demcal-server as a real process on a loopback port. Most tests use fake_runner (same protocol
// as demcal-run, behaviour chosen by "steps") so they test the server, not the engine; the
// RealRunner tests run the actual demcal-run on the `custom` scene.
//
// Everything is loopback only and bounded in time and count.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tests/server/server_process.h"

using demcal::test::execute_body;
using demcal::test::ServerProcess;
using demcal::test::TempDir;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

json post_job(demcal::client::HttpClient& c, long long steps, std::string* location = nullptr) {
    auto r = c.request("POST", "/processes/custom/execution", execute_body(steps));
    EXPECT_EQ(r.status, 201) << r.body;
    if (location) *location = r.header("location");
    return json::parse(r.body);
}

json get_status(demcal::client::HttpClient& c, const std::string& id) {
    auto r = c.get("/jobs/" + id);
    EXPECT_EQ(r.status, 200) << r.body;
    return json::parse(r.body);
}

// Polls until the job's status is one of `want` (or a final one); returns the last statusInfo.
json wait_status(demcal::client::HttpClient& c, const std::string& id, std::set<std::string> want,
                 std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    json s;
    while (Clock::now() < deadline) {
        s = get_status(c, id);
        if (want.count(s["status"])) return s;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return s;
}

std::vector<std::string> read_lines(const std::string& path) {
    std::ifstream f(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(f, l);) out.push_back(l);
    return out;
}

int count_prefix(const std::vector<std::string>& lines, const std::string& prefix) {
    int n = 0;
    for (const auto& l : lines) n += l.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
}

// A raw loopback TCP connection for what HttpClient cannot do (slowloris, lying headers).
struct RawSocket {
    int fd = -1;
    explicit RawSocket(int port) {
        fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
        timeval tv{5, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    }
    ~RawSocket() { ::close(fd); }
    bool send(const std::string& s) { return ::send(fd, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size()); }
    // Reads until the peer closes or the timeout; returns what arrived.
    std::string read_all() {
        std::string out;
        char buf[4096];
        ssize_t n;
        while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
        return out;
    }
};

int status_of_raw(const std::string& response) {
    if (response.rfind("HTTP/1.1 ", 0) != 0) return 0;
    return std::stoi(response.substr(9, 3));
}

}  // namespace

TEST(ServerLive, SubmitPollResult) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "2"});
    auto c = server.client();
    std::string location;
    json created = post_job(c, 3000, &location);  // 300 ms
    const std::string id = created["jobID"];
    EXPECT_EQ(location, "/jobs/" + id);
    EXPECT_EQ(created["status"], "accepted");
    json s = wait_status(c, id, {"running"}, std::chrono::seconds(5));
    json fin = wait_status(c, id, {"successful", "failed", "dismissed"}, std::chrono::seconds(10));
    ASSERT_EQ(fin["status"], "successful") << fin.dump();
    EXPECT_EQ(fin["progress"], 100);
    EXPECT_TRUE(fin.contains("started"));
    EXPECT_TRUE(fin.contains("finished"));
    auto r = c.get("/jobs/" + id + "/results");
    ASSERT_EQ(r.status, 200);
    json result = json::parse(r.body);
    EXPECT_EQ(result["fake"], true);
    EXPECT_EQ(result["steps"], 3000);
}

TEST(ServerLive, FailuresAndCrashesFailOnlyTheirJob) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "2"});
    auto c = server.client();
    const std::string fail = post_job(c, 1001)["jobID"];    // run failed, exit 1
    const std::string crash = post_job(c, 1002)["jobID"];   // abort()
    const std::string invalid = post_job(c, 1003)["jobID"]; // exit 2
    const std::string ok = post_job(c, 1000)["jobID"];
    auto f = wait_status(c, fail, {"successful", "failed"}, std::chrono::seconds(10));
    EXPECT_EQ(f["status"], "failed");
    EXPECT_EQ(f["message"], "run failed: fake failure");
    auto a = wait_status(c, crash, {"successful", "failed"}, std::chrono::seconds(10));
    EXPECT_EQ(a["status"], "failed");
    EXPECT_NE(a["message"].get<std::string>().find("SIGABRT"), std::string::npos) << a.dump();
    auto i = wait_status(c, invalid, {"successful", "failed"}, std::chrono::seconds(10));
    EXPECT_EQ(i["status"], "failed");
    EXPECT_EQ(c.get("/jobs/" + invalid + "/results").status, 422);
    EXPECT_EQ(c.get("/jobs/" + fail + "/results").status, 500);
    EXPECT_EQ(wait_status(c, ok, {"successful", "failed"}, std::chrono::seconds(10))["status"], "successful");
    EXPECT_EQ(c.get("/healthz").status, 200);
}

TEST(ServerLive, CancelRunningJobWithinOneSecond) {
    TempDir dir;
    const std::string log = dir.str("runs.log");
    ServerProcess server(dir.str(), {"--workers", "1"}, demcal::test::fake_runner(), {{"DEMCAL_FAKE_LOG", log}});
    auto c = server.client();
    const std::string id = post_job(c, 600000)["jobID"];  // 60 s
    ASSERT_EQ(wait_status(c, id, {"running"}, std::chrono::seconds(5))["status"], "running");
    const std::string queued = post_job(c, 1000)["jobID"];
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto t0 = Clock::now();
    auto d = c.request("DELETE", "/jobs/" + id);
    ASSERT_EQ(d.status, 200);
    EXPECT_EQ(json::parse(d.body)["status"], "dismissed");
    // The runner got SIGTERM: it logs "term <id>.json" before exiting.
    while (count_prefix(read_lines(log), "term " + id) == 0 && Clock::now() - t0 < std::chrono::seconds(3))
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double stop_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_LT(stop_s, 1.0) << "the runner was not signalled within 1 s";
    // The freed worker slot picks up the next job.
    auto next = wait_status(c, queued, {"running", "successful"}, std::chrono::seconds(3));
    const double next_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_LT(next_s, 1.5);
    EXPECT_EQ(get_status(c, id)["status"], "dismissed");
    std::printf("[ figures ] dismiss -> runner signalled %.3f s, next job started %.3f s\n", stop_s, next_s);
    // Dismissing a queued job never runs it.
    const std::string never = post_job(c, 600000)["jobID"];
    const std::string never2 = post_job(c, 600000)["jobID"];
    EXPECT_EQ(json::parse(c.request("DELETE", "/jobs/" + never2).body)["status"], "dismissed");
    c.request("DELETE", "/jobs/" + never);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(count_prefix(read_lines(log), "start " + never2), 0);
}

TEST(ServerLive, ConcurrentSubmittersEachJobRunsOnce) {
    TempDir dir;
    const std::string log = dir.str("runs.log");
    ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::fake_runner(), {{"DEMCAL_FAKE_LOG", log}});
    constexpr int submitters = 8;
    constexpr int per_thread = 50;
    std::mutex m;
    std::vector<std::string> ids;
    std::atomic<int> errors{0};
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (int t = 0; t < submitters; ++t) {
        threads.emplace_back([&] {
            auto c = server.client();
            for (int i = 0; i < per_thread; ++i) {
                auto r = c.request("POST", "/processes/custom/execution", execute_body(10));
                if (r.status != 201) {
                    ++errors;
                    continue;
                }
                std::lock_guard lock(m);
                ids.push_back(json::parse(r.body)["jobID"]);
            }
        });
    }
    for (auto& t : threads) t.join();
    const double submit_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(errors.load(), 0);
    ASSERT_EQ(ids.size(), static_cast<std::size_t>(submitters * per_thread));
    EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());

    auto c = server.client();
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    int done = 0;
    while (Clock::now() < deadline) {
        auto r = json::parse(c.get("/jobs?status=successful,failed,dismissed&limit=1000").body);
        done = static_cast<int>(r["jobs"].size());
        if (done == static_cast<int>(ids.size())) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    const double all_s = std::chrono::duration<double>(Clock::now() - t0).count();
    ASSERT_EQ(done, static_cast<int>(ids.size()));
    auto all = json::parse(c.get("/jobs?limit=1000").body)["jobs"];
    for (const auto& j : all) {
        EXPECT_EQ(j["status"], "successful");
        EXPECT_EQ(j["dem:attempt"], 1);
    }
    const auto lines = read_lines(log);
    std::map<std::string, int> starts;
    for (const auto& l : lines)
        if (l.rfind("start ", 0) == 0) ++starts[l.substr(6)];
    EXPECT_EQ(starts.size(), ids.size());
    for (const auto& [name, n] : starts) EXPECT_EQ(n, 1) << name;
    std::printf("[ figures ] 400 submissions in %.2f s; all 400 runs done in %.2f s\n", submit_s, all_s);
}

TEST(ServerLive, Kill9MidRunThenRestartLosesNothing) {
    TempDir dir;
    const std::string log = dir.str("runs.log");
    std::vector<std::string> ids;
    std::set<std::string> were_running;
    {
        ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::fake_runner(), {{"DEMCAL_FAKE_LOG", log}});
        auto c = server.client();
        const std::string quick = post_job(c, 500)["jobID"];  // finishes before the crash
        ASSERT_EQ(wait_status(c, quick, {"successful"}, std::chrono::seconds(5))["status"], "successful");
        for (int i = 0; i < 4; ++i) ids.push_back(post_job(c, 15000)["jobID"]);  // 1.5 s each
        const auto deadline = Clock::now() + std::chrono::seconds(5);
        while (were_running.size() < 2 && Clock::now() < deadline) {
            for (const auto& id : ids)
                if (get_status(c, id)["status"] == "running") were_running.insert(id);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        ASSERT_EQ(were_running.size(), 2u);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-run
        server.kill9();
        ids.push_back(quick);
    }
    {
        sqlite3* db = nullptr;
        ASSERT_EQ(sqlite3_open(dir.str("jobs.db").c_str(), &db), SQLITE_OK);
        sqlite3_stmt* st = nullptr;
        sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr);
        ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
        EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "ok");
        sqlite3_finalize(st);
        sqlite3_close(db);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const int runs_before_restart = count_prefix(read_lines(log), "start ");
    ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::fake_runner(), {{"DEMCAL_FAKE_LOG", log}});
    auto c = server.client();
    for (const auto& id : ids) {
        auto s = wait_status(c, id, {"successful", "failed", "dismissed"}, std::chrono::seconds(20));
        EXPECT_EQ(s["status"], "successful") << s.dump();
        if (were_running.count(id)) EXPECT_EQ(s["dem:attempt"], 2) << "attempt count kept across restart";
        else EXPECT_EQ(s["dem:attempt"], 1);
    }
    // The killed runs died with the server (PR_SET_PDEATHSIG): none finished after the crash.
    const auto lines = read_lines(log);
    EXPECT_EQ(count_prefix(lines, "start "), runs_before_restart + 4);
    EXPECT_EQ(count_prefix(lines, "done "), 5);
    auto jobs = json::parse(c.get("/jobs?limit=100").body)["jobs"];
    EXPECT_EQ(jobs.size(), 5u);
}

TEST(ServerLive, MalformedInputsGetProblems) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1", "--max-cost", "1000", "--max-body", "65536", "--token", "tok"});
    auto c = server.client("tok");
    auto expect_problem = [](const demcal::client::HttpResponse& r, int status, const char* what) -> json {
        EXPECT_EQ(r.status, status) << what << ": " << r.body;
        EXPECT_EQ(r.header("content-type"), "application/problem+json") << what;
        json p = json::parse(r.body, nullptr, false);
        if (p.is_discarded()) {
            ADD_FAILURE() << what << ": not JSON";
            return json::object();
        }
        EXPECT_EQ(p["status"], status) << what;
        EXPECT_TRUE(p["title"].is_string() && p["detail"].is_string() && p["type"].is_string()) << what;
        return p;
    };
    const std::string exec = "/processes/custom/execution";
    auto p400 = expect_problem(c.request("POST", exec, "{\"inputs\": {"), 400, "truncated JSON");
    EXPECT_TRUE(p400["errors"].is_array());
    expect_problem(c.request("POST", exec, "{} trailing"), 400, "trailing garbage");
    expect_problem(c.request("POST", exec, std::string(60000, '[')), 400, "deep nesting");
    expect_problem(c.request("POST", exec, "{}", "text/plain"), 415, "content type");
    auto p422 = expect_problem(c.request("POST", exec, execute_body(2000)), 422, "over the job-size cap");
    EXPECT_EQ(p422["errors"][0]["pointer"], "/inputs");
    auto v422 = expect_problem(c.request("POST", exec, R"({"inputs":{"disks":"two"}})"), 422, "invalid value");
    EXPECT_EQ(v422["errors"][0]["pointer"].get<std::string>().rfind("/inputs/", 0), 0u);
    expect_problem(c.get("/no/such/path"), 404, "unknown path");
    expect_problem(c.get("/processes/nope"), 404, "unknown process");
    expect_problem(c.get("/jobs/00000000-0000-4000-8000-000000000000"), 404, "unknown job");
    auto p405 = c.request("PATCH", "/jobs");
    expect_problem(p405, 405, "wrong method");
    EXPECT_EQ(p405.header("allow"), "GET");
    expect_problem(server.client().get("/jobs"), 401, "no token");
    expect_problem(server.client("nope").get("/jobs"), 401, "wrong token");
    EXPECT_EQ(server.client().get("/healthz").status, 200);
    expect_problem(c.request("POST", exec, std::string(70000, ' ')), 413, "body over --max-body");
    {
        // Content-Length alone is enough: refused before any body byte is sent.
        RawSocket s(server.port());
        const auto t0 = Clock::now();
        s.send("POST " + exec + " HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer tok\r\n"
               "Content-Type: application/json\r\nContent-Length: 2000000000\r\n\r\n");
        const std::string resp = s.read_all();
        EXPECT_EQ(status_of_raw(resp), 413) << resp;
        EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
        EXPECT_NE(resp.find("application/problem+json"), std::string::npos);
    }
    {
        RawSocket s(server.port());
        s.send("GET /jobs HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(10000, 'a') + "\r\n\r\n");
        EXPECT_EQ(status_of_raw(s.read_all()), 431);
    }
    {
        RawSocket s(server.port());
        s.send("NOT HTTP AT ALL\r\n\r\n");
        EXPECT_EQ(status_of_raw(s.read_all()), 400);
    }
    EXPECT_EQ(c.get("/healthz").status, 200);
}

TEST(ServerLive, SlowlorisDoesNotDelayOthers) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1", "--header-timeout-ms", "2500"});
    std::atomic<bool> stop{false};
    std::atomic<int> closed{0};
    std::vector<std::thread> lorises;
    for (int i = 0; i < 5; ++i) {
        lorises.emplace_back([&] {
            RawSocket s(server.port());
            const std::string req = "GET /jobs HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(100, 'z');
            for (std::size_t k = 0; k < req.size() && !stop.load(); ++k) {
                if (!s.send(req.substr(k, 1))) {
                    ++closed;
                    return;
                }
                std::this_thread::sleep_for(std::chrono::seconds(1));
            }
        });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto c = server.client();
    double worst_ms = 0;
    const auto t0 = Clock::now();
    int requests = 0;
    while (Clock::now() - t0 < std::chrono::seconds(4)) {
        const auto s0 = Clock::now();
        EXPECT_EQ(c.get("/jobs?limit=5").status, 200);
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - s0).count());
        ++requests;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // By now (4.3 s) the server has closed every slow connection at its 2.5 s header deadline;
    // the next byte sent fails.
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    stop = true;
    for (auto& t : lorises) t.join();
    EXPECT_LT(worst_ms, 500.0);
    EXPECT_EQ(closed.load(), 5) << "slow connections were not cut at the header deadline";
    std::printf("[ figures ] %d requests beside 5 slowloris clients, worst latency %.1f ms\n", requests, worst_ms);
}

TEST(ServerLive, SigtermRequeuesRunningJobsAndExitsCleanly) {
    TempDir dir;
    std::string id;
    {
        ServerProcess server(dir.str(), {"--workers", "1"});
        auto c = server.client();
        id = post_job(c, 600000)["jobID"];
        ASSERT_EQ(wait_status(c, id, {"running"}, std::chrono::seconds(5))["status"], "running");
        const auto t0 = Clock::now();
        const int st = server.stop(SIGTERM);
        EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << st;
        EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
    }
    // The job is back in the queue (attempt 1 kept), and a restart picks it up again.
    ServerProcess server(dir.str(), {"--workers", "1"});
    auto c = server.client();
    auto s = wait_status(c, id, {"running"}, std::chrono::seconds(5));
    EXPECT_EQ(s["status"], "running");
    EXPECT_EQ(s["dem:attempt"], 2);
    c.request("DELETE", "/jobs/" + id);
}

// --- The real engine: these need io/ and core/ to implement the `custom` scene. ---

TEST(RealRunner, CustomSceneSubmitPollResult) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1"}, demcal::test::real_runner());
    auto c = server.client();
    const std::string id = post_job(c, 2000)["jobID"];
    auto s = wait_status(c, id, {"successful", "failed", "dismissed"}, std::chrono::seconds(60));
    ASSERT_EQ(s["status"], "successful") << s.dump();
    auto r = c.get("/jobs/" + id + "/results");
    ASSERT_EQ(r.status, 200);
    json result = json::parse(r.body);
    EXPECT_TRUE(result.contains("provenance")) << r.body.substr(0, 300);
}

TEST(RealRunner, CancelLongCustomRunWithinOneSecond) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1"}, demcal::test::real_runner());
    auto c = server.client();
    // The largest run the custom scene accepts: long enough (seconds) to be cancelled mid-way.
    auto created = c.request("POST", "/processes/custom/execution", execute_body(100000000, 1000000));
    ASSERT_EQ(created.status, 201) << created.body;
    const std::string id = json::parse(created.body)["jobID"];
    ASSERT_EQ(wait_status(c, id, {"running"}, std::chrono::seconds(10))["status"], "running");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const std::string job_file = dir.str("data/jobs/" + id + ".json");
    ASSERT_TRUE(std::filesystem::exists(job_file));
    const auto t0 = Clock::now();
    ASSERT_EQ(c.request("DELETE", "/jobs/" + id).status, 200);
    // The worker removes the job file once its demcal-run has exited.
    while (std::filesystem::exists(job_file) && Clock::now() - t0 < std::chrono::seconds(5))
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_LT(secs, 1.5);
    std::printf("[ figures ] real demcal-run stopped %.3f s after DELETE\n", secs);
}

// Every process kind, submitted over HTTP and run by the real demcal-run at fast fidelity (the
// chain for the wave scenes: seconds, not minutes), ends successful with its own result keys.
TEST(RealRunner, EveryProcessKindRunsToItsResult) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::real_runner());
    auto c = server.client();
    const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> kinds = {
        {"genesis", {R"({"inputs":{"fidelity":"fast"}})", "specimen"}},
        {"ucs", {R"({"inputs":{"fidelity":"fast"}})", "ucs_pa"}},
        {"wave", {R"({"inputs":{"fidelity":"fast","geometry":"chain","dp_nratio":0.3}})", "eta_energy_mean"}},
        {"calibrate", {R"({"inputs":{"fidelity":"fast","geometry":"chain","eta_target":0.001,"max_runs":4}})", "status"}},
    };
    std::vector<std::string> ids;
    for (const auto& [kind, body_key] : kinds) {
        auto r = c.request("POST", "/processes/" + kind + "/execution", body_key.first);
        ASSERT_EQ(r.status, 201) << kind << ": " << r.body;
        ids.push_back(json::parse(r.body)["jobID"]);
    }
    for (std::size_t k = 0; k < kinds.size(); ++k) {
        auto s = wait_status(c, ids[k], {"successful", "failed", "dismissed"}, std::chrono::seconds(300));
        ASSERT_EQ(s["status"], "successful") << kinds[k].first << ": " << s.dump();
        auto r = c.get("/jobs/" + ids[k] + "/results");
        ASSERT_EQ(r.status, 200) << kinds[k].first;
        const json result = json::parse(r.body);
        EXPECT_TRUE(result.contains(kinds[k].second.second)) << kinds[k].first << ": " << r.body.substr(0, 300);
        ASSERT_TRUE(result.contains("provenance")) << kinds[k].first;
        // Issue 15: provenance says which job, where and when, and which cached specimen.
        const json& prov = result["provenance"];
        const std::string& kind = kinds[k].first;
        EXPECT_EQ(prov.value("job_id", ""), ids[k]) << kind;
        EXPECT_FALSE(prov.value("host", "").empty()) << kind;
        EXPECT_LE(prov.value("started", "~"), prov.value("finished", "")) << kind;  // RFC 3339 UTC sorts
        EXPECT_EQ(prov.value("started", "").size(), 24u) << kind;
        if (kind == "genesis" || kind == "ucs") {
            EXPECT_EQ(prov.value("specimen_cache_key", "").rfind("specimen-", 0), 0u) << kind << ": " << prov.dump();
            EXPECT_TRUE(result.contains("specimen_warnings") || kind == "genesis") << kind;
        } else {
            EXPECT_FALSE(prov.contains("specimen_cache_key")) << kind;  // a chain packs no specimen
        }
    }
}

// A sweep is a parent job whose children run on the same pool.
TEST(RealRunner, SweepRunsChildrenOnThePoolAndDismissReachesThem) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "2"}, demcal::test::real_runner());
    auto c = server.client();

    const std::string body =
        R"({"inputs":{"fidelity":"fast","geometry":"chain","dp_nratio_values":[0.1,0.3],"include_zero":true}})";
    auto r = c.request("POST", "/processes/sweep/execution", body);
    ASSERT_EQ(r.status, 201) << r.body;
    const std::string id = json::parse(r.body)["jobID"];
    auto s = wait_status(c, id, {"successful", "failed", "dismissed"}, std::chrono::seconds(90));
    ASSERT_EQ(s["status"], "successful") << s.dump();
    EXPECT_EQ(s["dem:children"]["done"], s["dem:children"]["total"]);
    EXPECT_GE(s["dem:children"]["total"], 2);
    const json kids = json::parse(c.get("/jobs?parent=" + id).body);
    ASSERT_GE(kids["jobs"].size(), 2u);
    for (const auto& k : kids["jobs"]) {
        EXPECT_EQ(k["dem:parent"], id);
        bool up = false;
        for (const auto& l : k["links"]) up = up || (l["rel"] == "up" && l["href"] == "/jobs/" + id);
        EXPECT_TRUE(up);
    }
    const json result = json::parse(c.get("/jobs/" + id + "/results").body);
    EXPECT_TRUE(result["rows"].is_array()) << result.dump().substr(0, 300);

    // Dismissing a running sweep dismisses its children.
    auto r2 = c.request("POST", "/processes/sweep/execution", body);
    const std::string id2 = json::parse(r2.body)["jobID"];
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < deadline && json::parse(c.get("/jobs?parent=" + id2).body)["jobs"].empty())
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_EQ(c.request("DELETE", "/jobs/" + id2).status, 200);
    for (const auto& k : json::parse(c.get("/jobs?parent=" + id2).body)["jobs"])
        EXPECT_TRUE(k["status"] == "dismissed" || k["status"] == "successful") << k.dump();
}

// Issue 15: a dismissed sweep keeps the rows of the children that finished: its results are the
// partial result marked "cancelled" (200, Demcal-Partial), not a 410.
TEST(ServerLive, DismissedSweepKeepsTheRowsOfItsFinishedChildren) {
    TempDir dir;
    ServerProcess server(dir.str(), {"--workers", "1"}, demcal::test::fake_runner(), {{"DEMCAL_FAKE_WAVE_MS", "250"}});
    auto c = server.client();
    auto r = c.request("POST", "/processes/sweep/execution",
                       R"({"inputs":{"fidelity":"fast","dp_nratio_values":[0.1,0.2,0.3,0.4,0.5,0.6]}})");
    ASSERT_EQ(r.status, 201) << r.body;
    const std::string id = json::parse(r.body)["jobID"];
    // Wait until three children (beta 0, 0.1, 0.2) are done, then dismiss: ~1 s of runs remain.
    json s;
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < deadline) {
        s = get_status(c, id);
        const bool final = s["status"] == "successful" || s["status"] == "failed" || s["status"] == "dismissed";
        if (s["dem:children"]["done"].get<int>() >= 3 || final) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_EQ(s["status"], "running") << s.dump();
    ASSERT_EQ(c.request("DELETE", "/jobs/" + id).status, 200);
    const json after = get_status(c, id);
    EXPECT_EQ(after["status"], "dismissed");
    bool results_link = false;
    for (const auto& l : after["links"]) results_link = results_link || l["href"] == "/jobs/" + id + "/results";
    EXPECT_TRUE(results_link) << after.dump();
    auto res = c.get("/jobs/" + id + "/results");
    ASSERT_EQ(res.status, 200) << res.body;
    EXPECT_EQ(res.header("demcal-partial"), "true");
    const json partial = json::parse(res.body);
    EXPECT_EQ(partial["status"], "cancelled");
    EXPECT_EQ(partial["partial"], true);
    ASSERT_GE(partial["rows"].size(), 3u) << res.body;
    EXPECT_LT(partial["rows"].size(), 7u);
    EXPECT_EQ(partial["rows"][0]["dp_nratio"], 0.0);
    EXPECT_EQ(partial["rows"][2]["dp_nratio"], 0.2);
    EXPECT_EQ(partial["points_total"], 7);
    // A dismissed plain job still answers 410.
    const std::string leaf = post_job(c, 600000)["jobID"];
    ASSERT_EQ(c.request("DELETE", "/jobs/" + leaf).status, 200);
    EXPECT_EQ(c.get("/jobs/" + leaf + "/results").status, 410);
}
