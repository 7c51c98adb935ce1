// Scene (b) of issue 12: the paper's specimen from genesis under UCS loading. Wall time, particle-
// steps and bond updates per second and peak RSS of the default (paper) UCS run on 2 threads,
// then the speed-for-accuracy knobs (density scaling, a larger strain rate) with their deviation in
// UCS, E and nu from the paper defaults. Genesis runs once (later runs reuse the in-memory cached
// specimen); its time is printed separately.
//
// Usage: bench_ucs [fidelity: paper|standard|fast (default paper)] [seed (default 1)]

#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/scenes/scene_ucs.h"
#include "runner/omp_wait_policy.h"

using namespace demcal;

namespace {

struct Case {
    const char* label;
    int threads;
    double density_scale;
    double strain_rate_factor;  // [-] x the preset's strain rate
};

double peak_rss_mib() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

double dev(double v, double ref) { return ref != 0.0 ? 100.0 * (v - ref) / std::abs(ref) : NAN; }

}  // namespace

int main(int argc, char** argv) {
    std::string f = "paper";
    std::uint64_t seed = 0;
    CLI::App app{"bench_ucs: the UCS rig's cost with and without density scaling and a larger strain rate"};
    app.add_option("fidelity", f, "specimen preset")->capture_default_str()->check(CLI::IsMember({"paper", "standard", "fast"}));
    auto* seed_opt = app.add_option("seed", seed, "specimen seed (default: the preset's)");
    CLI11_PARSE(app, argc, argv);
    use_passive_omp_wait(argv);
    const SpecimenFidelity fid = f == "fast"       ? SpecimenFidelity::fast
                                 : f == "standard" ? SpecimenFidelity::standard
                                                   : SpecimenFidelity::paper;
    const std::vector<Case> cases = {
        {"defaults, 2 threads", 2, 1.0, 1.0},
        {"density_scale 100", 2, 100.0, 1.0},
        {"strain rate x2", 2, 1.0, 2.0},
    };
    std::printf("%-22s %3s %7s %8s %8s %7s %10s %10s %7s %8s %6s %7s %6s %6s %6s\n", "case", "thr",
                "disks", "steps", "wall s", "gen s", "p-steps/s", "bonds/s", "RSS MiB", "UCS MPa",
                "dev%", "E GPa", "dev%", "nu", "dev%");
    std::string json = "{\"bench\":\"ucs\",\"fidelity\":\"" + f + "\",\"cases\":[";
    UcsResult ref;
    double wall_2thr = 0.0;
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        UcsDef d = ucs_preset(fid);
        if (*seed_opt) d.specimen.seed = seed;
        d.density_scale = c.density_scale;
        d.strain_rate *= c.strain_rate_factor;
        RunContext ctx;
        ctx.threads = c.threads;
        const auto t0 = std::chrono::steady_clock::now();
        const UcsResult r = run_ucs(d, ctx);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (k == 0) {
            ref = r;
            wall_2thr = s - r.genesis_wall_s;
        }
        const double run_s = s - r.genesis_wall_s;
        const double steps = static_cast<double>(r.steps);
        const double ps = static_cast<double>(r.specimen.particles) * steps / run_s;
        // bonds intact at the start: those at the end plus the cracks
        const double bonds = static_cast<double>(r.specimen.bonds);
        std::printf(
            "%-22s %3d %7zu %8.0f %8.2f %7.2f %10.3e %10.3e %7.1f %8.2f %6.1f %7.2f %6.1f %6.3f "
            "%6.1f\n",
            c.label, c.threads, r.specimen.particles, steps, run_s, r.genesis_wall_s, ps,
            bonds * steps / run_s, peak_rss_mib(), r.ucs_pa * 1e-6, dev(r.ucs_pa, ref.ucs_pa),
            r.youngs_pa * 1e-9, dev(r.youngs_pa, ref.youngs_pa), r.poisson,
            dev(r.poisson, ref.poisson));
        std::fflush(stdout);
        char buf[640];
        std::snprintf(
            buf, sizeof buf,
            "%s{\"case\":\"%s\",\"threads\":%d,\"density_scale\":%g,\"strain_rate\":%g,\"disks\":%"
            "zu,"
            "\"steps\":%.0f,\"run_s\":%.3f,\"genesis_s\":%.3f,\"particle_steps_per_s\":%.4e,"
            "\"peak_rss_mib\":%.1f,\"ucs_pa\":%.6g,\"youngs_pa\":%.6g,\"poisson\":%.4f,\"peak_"
            "strain\":%.4g}",
            k == 0 ? "" : ",", c.label, c.threads, d.density_scale, d.strain_rate,
            r.specimen.particles, steps, run_s, r.genesis_wall_s, ps, peak_rss_mib(), r.ucs_pa,
            r.youngs_pa, r.poisson, r.peak_strain);
        json += buf;
    }
    std::printf("%s]}\n", json.c_str());
    std::printf("paper Table 3.2: UCS 68.6 MPa, E 67.8 GPa, nu 0.25\n");
    std::printf("target ucs %s defaults, 2 threads, loading wall [s] <= 30  measured %.1f  %s\n",
                f.c_str(), wall_2thr, wall_2thr <= 30.0 ? "met" : "MISSED");
    return 0;
}
