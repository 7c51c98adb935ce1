// Genesis cost against disk count (issue 12, "genesis that scales"): the wave block's packing
// (D 30-50 mm, 4:3 box, the paper's model, 0.1 MPa) at 10 k, 31 k (the 8 m x 6 m block) and
// 100 k disks (1 M with a larger max_disks), on 2 threads: wall and CPU time, cycles, particle-
// steps per second, floaters and porosity, with the targets' verdicts.
//
// Usage: bench_genesis [max_disks (default 100000)] [threads (default 2)]

#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/scenes/specimen.h"
#include "runner/omp_wait_policy.h"

using namespace demcal;

namespace {

double cpu_seconds() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// A 4:3 box holding about n disks of D in [30, 50] mm at porosity 0.16.
SpecimenDef block(std::size_t n) {
    SpecimenDef d;
    d.d_min = 0.03;
    d.d_max = 0.05;
    const double mean_area =
        0.25 * 3.14159265358979 * (d.d_min * d.d_min + d.d_min * d.d_max + d.d_max * d.d_max) / 3.0;
    const double area = static_cast<double>(n) * mean_area / (1.0 - d.porosity);
    d.width = std::sqrt(area * 4.0 / 3.0);
    d.height = std::sqrt(area * 3.0 / 4.0);
    return d;
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t max_disks = 100000;
    int threads = 2;
    CLI::App app{"bench_genesis: genesis cost against disk count"};
    app.add_option("max_disks", max_disks, "largest block [disks]")->capture_default_str()->check(CLI::Range(1, 100000000));
    app.add_option("threads", threads, "OpenMP threads")->capture_default_str()->check(CLI::Range(1, 1024));
    CLI11_PARSE(app, argc, argv);
    use_passive_omp_wait(argv);
    std::printf("%8s %13s %8s %8s %8s %10s %9s %9s %8s\n", "disks", "box m", "wall s", "CPU s",
                "cycles", "p-steps/s", "floaters", "porosity", "us/disk");
    std::string json =
        "{\"bench\":\"genesis\",\"threads\":" + std::to_string(threads) + ",\"cases\":[";
    std::vector<std::pair<std::size_t, double>> walls;
    for (std::size_t n :
         {std::size_t{10000}, std::size_t{31400}, std::size_t{100000}, std::size_t{1000000}}) {
        if (n > max_disks) continue;
        const SpecimenDef d = block(n);
        RunContext ctx;
        ctx.threads = threads;
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        const Specimen s = generate_specimen(d, ctx);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu = cpu_seconds() - c0;
        const double disks = static_cast<double>(s.stats.particles);
        const double ps = disks * static_cast<double>(s.stats.steps) / wall;
        walls.emplace_back(s.stats.particles, wall);
        std::printf("%8zu %6.2fx%-6.2f %8.1f %8.1f %8llu %10.3e %9zu %9.4f %8.1f\n",
                    s.stats.particles, d.width, d.height, wall, cpu,
                    static_cast<unsigned long long>(s.stats.steps), ps, s.stats.floaters,
                    s.stats.porosity, 1e6 * wall / disks);
        std::fflush(stdout);
        char buf[320];
        std::snprintf(
            buf, sizeof buf,
            "%s{\"disks\":%zu,\"width_m\":%.3f,\"height_m\":%.3f,\"wall_s\":%.2f,\"cpu_s\":%.2f,"
            "\"cycles\":%llu,\"floaters\":%zu,\"porosity\":%.5f}",
            walls.size() == 1 ? "" : ",", s.stats.particles, d.width, d.height, wall, cpu,
            static_cast<unsigned long long>(s.stats.steps), s.stats.floaters, s.stats.porosity);
        json += buf;
    }
    std::printf("%s]}\n", json.c_str());
    for (const auto& [n, wall] : walls) {
        if (n > 25000 && n < 40000)
            std::printf("target genesis %zu disks [s] <= 60  measured %.1f  %s\n", n, wall,
                        wall <= 60.0 ? "met" : "MISSED");
        if (n > 90000 && n < 110000)
            std::printf("target genesis %zu disks [s] <= 240  measured %.1f  %s\n", n, wall,
                        wall <= 240.0 ? "met" : "MISSED");
    }
    if (walls.size() >= 2) {
        const auto& [n0, w0] = walls.front();
        const auto& [n1, w1] = walls.back();
        const double ratio = (w1 / static_cast<double>(n1)) / (w0 / static_cast<double>(n0));
        std::printf("target genesis linear: time per disk %zu / %zu <= 1.5  measured %.2f  %s\n",
                    n1, n0, ratio, ratio <= 1.5 ? "met" : "MISSED");
    }
    return 0;
}
