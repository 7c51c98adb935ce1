// bench_slurm: the Slurm executor's overhead per job on a private single-node Slurm (the test
// fixture's cluster: tests/server/slurm_cluster.h). Submits N tiny `custom` runs one after the
// other (each on an idle node) through demcal-server --executor slurm and reports
//   submission -> start: sbatch returned .. the batch script's first line ran (server log), and
//   POST -> successful: the whole round trip a client sees (includes the poll interval).
// Prints text, then one JSON line. Needs root and slurm-wlm + munge (deploy/install-deps.sh).
// Usage: bench_slurm [runs=10]

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/server_process.h"
#include "tests/server/slurm_cluster.h"

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Summary {
    double mean = 0, min = 0, max = 0;
};
Summary summarise(std::vector<double> v) {
    if (v.empty()) return {};
    return {std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()),
            *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 10;
    CLI::App app{"bench_slurm: the Slurm executor's overhead per job (needs root, slurm-wlm, munge)"};
    app.add_option("runs", runs, "jobs submitted one after the other")->capture_default_str()->check(CLI::Range(1, 10000));
    CLI11_PARSE(app, argc, argv);
    demcal::test::SlurmCluster cluster;
    if (const std::string why = cluster.start(); !why.empty()) {
        std::fprintf(stderr, "bench_slurm: Slurm daemons cannot start: %s\n", why.c_str());
        return 1;
    }
    demcal::test::TempDir dir;
    const int poll_ms = 250;
    demcal::test::ServerProcess server(
        dir.str(), {"--executor", "slurm", "--shared-dir", dir.str("shared"), "--slurm-poll-ms", std::to_string(poll_ms)},
        demcal::test::real_runner());
    auto c = server.client();
    std::vector<double> round_trip;  // [s]
    for (int k = 0; k < runs; ++k) {
        const auto t0 = Clock::now();
        auto r = c.request("POST", "/processes/custom/execution", demcal::test::execute_body(100));
        const std::string id = json::parse(r.body).value("jobID", "");
        std::string status;
        while (status != "successful" && status != "failed" && Clock::now() - t0 < std::chrono::seconds(60)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            status = json::parse(c.get("/jobs/" + id).body).value("status", "");
        }
        if (status != "successful") {
            std::fprintf(stderr, "bench_slurm: run %d ended %s\n", k, status.c_str());
            return 1;
        }
        round_trip.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    std::vector<double> start_delay;  // [s]
    std::ifstream log(dir.str("server.log"));
    const std::regex started(R"(started ([0-9.]+) s after sbatch)");
    for (std::string line; std::getline(log, line);)
        if (std::smatch m; std::regex_search(line, m, started)) start_delay.push_back(std::stod(m[1]));
    const Summary s = summarise(start_delay), e = summarise(round_trip);
    std::printf("Slurm executor, single node (2 CPUs), %d sequential runs, poll %d ms\n", runs, poll_ms);
    std::printf("  submission -> start   mean %.2f s  min %.2f s  max %.2f s\n", s.mean, s.min, s.max);
    std::printf("  POST -> successful    mean %.2f s  min %.2f s  max %.2f s\n", e.mean, e.min, e.max);
    std::printf("%s\n", json{{"bench", "slurm"}, {"runs", runs}, {"poll_ms", poll_ms},
                             {"submit_to_start_s", {{"mean", s.mean}, {"min", s.min}, {"max", s.max}}},
                             {"post_to_successful_s", {{"mean", e.mean}, {"min", e.min}, {"max", e.max}}}}
                            .dump()
                            .c_str());
    return 0;
}
