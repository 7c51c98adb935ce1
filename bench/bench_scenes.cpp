// Scene timings and the fidelity table (issue 7, items 2 and 3): for each scene and setting, the
// wall time, the particle-steps and the deviation of the key outputs from the most accurate
// setting this machine affords (named in the output). Runs through the same JSON layer as
// demcal-run and the server.
//
// Usage: bench_scenes [wave|ucs|sweep|all]   (text table, then one JSON line)

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/scene_registry.h"

using nlohmann::json;

namespace {

struct Case {
    std::string scene, label;
    json params;
    int threads = 2;
};

struct Outcome {
    Case c;
    json result;
    double wall_s = 0.0;
};

Outcome run(const Case& c) {
    demcal::RunContext ctx;
    ctx.threads = c.threads;
    const auto t0 = std::chrono::steady_clock::now();
    json r = demcal::io::run_scene(c.scene, c.params, ctx);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "  done: %s %s (%.1f s)\n", c.scene.c_str(), c.label.c_str(), s);
    return {c, r, s};
}

double num(const json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

double dev(double v, double ref) { return std::isfinite(v) && std::isfinite(ref) && ref != 0.0 ? 100.0 * (v - ref) / std::abs(ref) : NAN; }

json wave_table() {
    // Reference: the standard strip at half the particle size (the finest this machine runs in
    // a few minutes). Knobs: geometry/particle size (fidelity), timestep safety, sampling.
    const json common = {{"dp_nratio", 0.5}, {"dp_sratio", 0.5}, {"histories", false}};
    auto with = [&](json extra) { json p = common; for (auto& [k, v] : extra.items()) p[k] = v; return p; };
    std::vector<Case> cases = {
        {"wave", "reference: standard strip, D 15-25 mm", with({{"fidelity", "standard"}, {"d_min", 0.015}, {"d_max", 0.025}})},
        {"wave", "fast (strip, D 60-100 mm)", with({{"fidelity", "fast"}})},
        {"wave", "standard (strip, D 30-50 mm)", with({{"fidelity", "standard"}})},
        {"wave", "standard, timestep_safety 0.4", with({{"fidelity", "standard"}, {"timestep_safety", 0.4}})},
        {"wave", "standard, strip 0.25 m wide", with({{"fidelity", "standard"}, {"width", 0.25}})},
        {"wave", "standard, 1 thread", with({{"fidelity", "standard"}}), 1},
        {"wave", "paper (block 8 m x 6 m, D 60-100 mm)", with({{"fidelity", "paper"}})},
    };
    std::vector<Outcome> out;
    for (const auto& c : cases) out.push_back(run(c));
    const json& ref = out.front().result;
    std::printf("\nwave (dp_nratio 0.5, dp_sratio 0.5, 100 Hz); deviation from the reference in %%\n");
    std::printf("(run s: the wave runs, probe included; gen s: the packing's genesis, 0 when another case made it)\n");
    std::printf("%-40s %8s %10s %8s %8s %10s %8s %10s %8s %10s %8s\n", "setting", "disks", "p-steps", "run s",
                "gen s", "eta_peak", "dev", "eta_energy", "dev", "cp m/s", "dev");
    json rows = json::array();
    for (const auto& o : out) {
        const json& r = o.result;
        const double ps = num(r, "particles") * num(r, "steps");
        const double gen = num(r, "genesis_wall_time_s");
        std::printf("%-40s %8.0f %10.3e %8.1f %8.1f %10.3e %8.1f %10.3e %8.1f %10.0f %8.2f\n", o.c.label.c_str(),
                    num(r, "particles"), ps, o.wall_s - gen, gen, num(r, "eta_peak_mean"), dev(num(r, "eta_peak_mean"), num(ref, "eta_peak_mean")),
                    num(r, "eta_energy_mean"), dev(num(r, "eta_energy_mean"), num(ref, "eta_energy_mean")),
                    num(r, "cp_m_s"), dev(num(r, "cp_m_s"), num(ref, "cp_m_s")));
        rows.push_back({{"setting", o.c.label}, {"disks", num(r, "particles")}, {"particle_steps", ps}, {"run_s", o.wall_s - gen},
                        {"genesis_s", gen},
                        {"eta_peak", num(r, "eta_peak_mean")}, {"eta_energy", num(r, "eta_energy_mean")}, {"cp_m_s", num(r, "cp_m_s")}});
    }
    return rows;
}

json ucs_table() {
    // Reference: the paper's specimen at half the paper's strain rate (more quasi-static).
    std::vector<Case> cases = {
        {"ucs", "reference: paper specimen, strain rate 0.025/s", {{"fidelity", "paper"}, {"strain_rate", 0.025}}},
        {"ucs", "paper (50 x 125 mm, 0.05/s), 2 threads", {{"fidelity", "paper"}}},
        {"ucs", "paper, 1 thread", {{"fidelity", "paper"}}, 1},
        {"ucs", "paper, density_scale 100", {{"fidelity", "paper"}, {"density_scale", 100.0}}},
        {"ucs", "fast (20 x 50 mm)", {{"fidelity", "fast"}}},
    };
    std::vector<Outcome> out;
    for (const auto& c : cases) out.push_back(run(c));
    const json& ref = out.front().result;
    std::printf("\nucs; deviation from the reference in %%\n");
    std::printf("%-44s %8s %10s %8s %8s %9s %7s %9s %7s %7s %7s\n", "setting", "disks", "p-steps", "run s", "gen s",
                "UCS MPa", "dev", "E GPa", "dev", "nu", "dev");
    json rows = json::array();
    for (const auto& o : out) {
        const json& r = o.result;
        const double disks = r.contains("specimen") ? num(r["specimen"], "particles") : NAN;
        const double ps = disks * num(r, "steps");
        const double gen = num(r, "genesis_wall_time_s");
        std::printf("%-44s %8.0f %10.3e %8.1f %8.1f %9.2f %7.1f %9.2f %7.1f %7.3f %7.1f\n", o.c.label.c_str(), disks, ps,
                    o.wall_s - gen, gen,
                    num(r, "ucs_pa") / 1e6, dev(num(r, "ucs_pa"), num(ref, "ucs_pa")), num(r, "youngs_pa") / 1e9,
                    dev(num(r, "youngs_pa"), num(ref, "youngs_pa")), num(r, "poisson"), dev(num(r, "poisson"), num(ref, "poisson")));
        rows.push_back({{"setting", o.c.label}, {"disks", disks}, {"particle_steps", ps}, {"run_s", o.wall_s - gen},
                        {"genesis_s", gen},
                        {"ucs_pa", num(r, "ucs_pa")}, {"youngs_pa", num(r, "youngs_pa")}, {"poisson", num(r, "poisson")}});
    }
    return rows;
}

json sweep_table() {
    json p = {{"fidelity", "fast"}, {"dp_sratio", 0.5}, {"dp_nratio_values", {{"start", 0.05}, {"stop", 0.95}, {"step", 0.05}}}};
    std::printf("\nsweep of 20 points (+ beta_n = 0) at fast fidelity\n%-12s %8s\n", "workers", "wall s");
    json rows = json::array();
    for (int workers : {1, 2}) {
        // A fresh specimen cache per case would add a genesis; both use the same cached specimen.
        const Outcome o = run({"sweep", std::to_string(workers), p, workers});
        std::printf("%-12d %8.1f\n", workers, o.wall_s);
        rows.push_back({{"workers", workers}, {"wall_s", o.wall_s}});
    }
    return rows;
}

}  // namespace

int main(int argc, char** argv) {
    std::string what = "all";
    CLI::App app{"bench_scenes: scene timings and the fidelity tables"};
    app.add_option("what", what, "which table")->capture_default_str()->check(CLI::IsMember({"wave", "ucs", "sweep", "all"}));
    CLI11_PARSE(app, argc, argv);
    json all = {{"bench", "scenes"}};
    if (what == "wave" || what == "all") all["wave"] = wave_table();
    if (what == "ucs" || what == "all") all["ucs"] = ucs_table();
    if (what == "sweep" || what == "all") all["sweep"] = sweep_table();
    std::printf("%s\n", all.dump().c_str());
    return 0;
}
