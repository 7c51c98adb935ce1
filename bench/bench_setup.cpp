// Set-up cost of a large `custom` job (issue 12, "set-up that scales"): from the job's JSON text
// to a World ready to step — parse (with the depth cap), validate, map to a CustomDef, build the
// world and install the bonds — for 10 k, 100 k and 1 M disks of a hex lattice with every
// touching pair bonded, against the time of a 1000-step run of the same world (measured over 100
// steps and scaled: the step cost is steady once the world is built).
//
// Usage: bench_setup [max_disks (default 1000000)]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/scenes/scene_custom.h"
#include "io/custom_json.h"
#include "io/job.h"
#include "io/scene_registry.h"
#include "runner/omp_wait_policy.h"

using namespace demcal;

namespace {

// The job text: a hex lattice of touching equal disks, bonds "touching".
std::string lattice_job(std::size_t n) {
    const double pitch = 2e-3;  // [m]
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    std::string s =
        R"({"scene":"custom","params":{"model":"linearpbond","bonds":"touching","bond_gap":1e-6,)"
        R"("contact":{"dp_nratio":0.05,"dp_sratio":0.05},"steps":1000,"disks":[)";
    char buf[128];
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = k % side, j = k / side;
        std::snprintf(buf, sizeof buf, "%s{\"x\":%.9g,\"y\":%.9g,\"radius\":%.9g}", k ? "," : "",
                      pitch * (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2)),
                      pitch * std::sqrt(3.0) / 2.0 * static_cast<double>(j), 0.5 * pitch);
        s += buf;
    }
    return s + "]}}";
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t max_disks = 1000000;
    CLI::App app{"bench_setup: set-up cost of a large custom job"};
    app.add_option("max_disks", max_disks, "largest lattice [disks]")->capture_default_str()->check(CLI::Range(1, 100000000));
    CLI11_PARSE(app, argc, argv);
    use_passive_omp_wait(argv);
    std::printf("%8s %10s %8s %8s %8s %10s %10s %12s %12s\n", "disks", "MB of JSON", "parse s",
                "map s", "build s", "set-up s", "us/disk", "1000 steps s", "set-up/run");
    std::string json = "{\"bench\":\"setup\",\"cases\":[";
    std::vector<double> per_disk;
    double ratio_1m = 0.0;
    for (std::size_t n : {std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
        if (n > max_disks) continue;
        const std::string text = lattice_job(n);
        auto t0 = std::chrono::steady_clock::now();
        const io::Job job = io::parse_job(text);
        const double parse_s = since(t0);
        t0 = std::chrono::steady_clock::now();
        const auto errors = io::validate(job.scene, job.params);
        if (!errors.empty()) {
            std::printf("invalid job: %s %s\n", errors.front().pointer.c_str(),
                        errors.front().message.c_str());
            return 1;
        }
        const CustomDef def = io::custom_def_from_json(job.params);
        validate(def);
        const double map_s = since(t0);
        t0 = std::chrono::steady_clock::now();
        World w = build_world(def);
        const double build_s = since(t0);
        const double setup_s = parse_s + map_s + build_s;
        RunContext ctx;
        ctx.threads = 1;
        t0 = std::chrono::steady_clock::now();
        w.run(100, ctx);
        const double run_s = 10.0 * since(t0);
        const double us = 1e6 * setup_s / static_cast<double>(n);
        per_disk.push_back(us);
        if (n == 1000000) ratio_1m = setup_s / run_s;
        std::printf("%8zu %10.1f %8.3f %8.3f %8.3f %10.3f %10.2f %12.2f %12.3f  (%zu bonds)\n", n,
                    1e-6 * static_cast<double>(text.size()), parse_s, map_s, build_s, setup_s, us,
                    run_s, setup_s / run_s, w.bond_counts().intact);
        std::fflush(stdout);
        char buf[320];
        std::snprintf(
            buf, sizeof buf,
            "%s{\"disks\":%zu,\"json_bytes\":%zu,\"parse_s\":%.4g,\"map_s\":%.4g,\"build_s\":%.4g,"
            "\"setup_s\":%.4g,\"run_1000_steps_s\":%.4g}",
            n == 10000 ? "" : ",", n, text.size(), parse_s, map_s, build_s, setup_s, run_s);
        json += buf;
    }
    std::printf("%s]}\n", json.c_str());
    if (per_disk.size() == 3) {
        const double spread = std::max({per_disk[0], per_disk[1], per_disk[2]}) /
                              std::min({per_disk[0], per_disk[1], per_disk[2]});
        std::printf(
            "target set-up linear: max/min time per disk (10k..1M) <= 1.5  measured %.2f  %s\n",
            spread, spread <= 1.5 ? "met" : "MISSED");
        std::printf("target set-up of 1M disks / 1000-step run <= 0.10  measured %.3f  %s\n",
                    ratio_1m, ratio_1m <= 0.10 ? "met" : "MISSED");
    }
    return 0;
}
