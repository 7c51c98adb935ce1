// bench_table32: the paper's Table 3.2 reproduced by calibrate_static on the paper's specimen
// (50 mm x 125 mm, ~1720 disks), from Table 3.1's micro-parameters: targets UCS 68.6 MPa,
// E 67.8 GPa, nu 0.25, internal friction angle 30 deg (biaxial at 1, 5, 10 MPa).
// Prints every trial, the micro-parameters found, the achieved values, the run count and the wall
// time, then one JSON line (the calibrate_static result). Run once: it takes minutes.
//
//   bench_table32 [--strain-rate R] [--max-runs N] [--threads T] [--fidelity paper|standard|fast]
//                 [--free emod,kratio,pb_ten,pb_coh,fric]   (the free set; default calibrate_static's)
//
// --strain-rate defaults to the paper's 0.05 1/s; 1.0 changes the fast specimen's UCS and E by
// < 0.1 % (tests/core/test_static.cpp) at a twentieth of the cost.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "io/job.h"
#include "io/scene_registry.h"

int main(int argc, char** argv) {
    double rate = 0.05;
    int max_runs = 10, threads = 2;
    std::string fidelity = "paper", free;
    CLI::App app{"bench_table32: the paper's Table 3.2 reproduced by calibrate_static"};
    app.add_option("--strain-rate", rate, "platen strain rate [1/s]")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--max-runs", max_runs, "trials at most")->capture_default_str()->check(CLI::Range(1, 1000));
    app.add_option("--threads", threads, "worker threads")->capture_default_str()->check(CLI::Range(1, 1024));
    app.add_option("--fidelity", fidelity, "specimen preset")->capture_default_str()->check(CLI::IsMember({"paper", "standard", "fast"}));
    app.add_option("--free", free, "the free parameters, comma-separated (default: calibrate_static's)");
    CLI11_PARSE(app, argc, argv);
    const nlohmann::json params = {
        {"fidelity", fidelity},
        {"strain_rate", rate},
        {"targets", {{"ucs_pa", 68.6e6}, {"youngs_pa", 67.8e9}, {"poisson", 0.25}, {"friction_angle_deg", 30.0}}},
        {"max_runs", max_runs}};
    nlohmann::json params_free = params;
    if (!free.empty()) {
        nlohmann::json names = nlohmann::json::array();
        for (std::size_t a = 0, b; a <= free.size(); a = b + 1) {
            b = free.find(',', a);
            if (b == std::string::npos) b = free.size();
            names.push_back(free.substr(a, b - a));
        }
        params_free["free"] = names;
    }
    demcal::RunContext ctx;
    ctx.threads = threads;  // the children of one trial (ucs, biaxial) run side by side
    ctx.log = [](demcal::LogLevel, std::string_view m) { std::cerr << m << '\n'; };
    const auto t0 = std::chrono::steady_clock::now();
    demcal::io::Job job{"calibrate_static", params_free};
    const nlohmann::json r = demcal::io::run_job(job, ctx);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("Table 3.2 by calibrate_static (%s specimen, strain rate %g 1/s, free %s)\n", fidelity.c_str(), rate,
                free.empty() ? "default" : free.c_str());
    int trial = 0;
    for (const auto& h : r["history"]) std::printf("  trial %d: %s -> %s\n", trial++, h["parameters"].dump().c_str(), h["measured"].dump().c_str());
    std::printf("status: %s (%s)\n", r["status"].get<std::string>().c_str(), r["reason"].get<std::string>().c_str());
    std::printf("micro-parameters: %s\n", r["free_parameters"].dump().c_str());
    for (const auto& [k, v] : r["targets"].items())
        std::printf("  %-20s target %-12.6g achieved %.6g\n", k.c_str(), v["value"].get<double>(),
                    r["achieved"].value(k, 0.0));
    std::printf("trials %d, child runs %d, wall time %.1f s\n", r["iterations"].get<int>(), r["children"].get<int>(), wall);
    nlohmann::json line = r;
    line["bench_wall_time_s"] = wall;
    std::printf("%s\n", line.dump().c_str());
    return 0;
}
