// Engine throughput on the real work (issue 12): particle-steps, bond and contact updates per
// second, bytes of state per disk and peak RSS, at 10 k / 100 k / 1 M disks on 1 and 2 threads,
// for three scenes:
//   bonded_lattice  (a) a hex lattice of equal disks, every touching pair bonded (linearpbond,
//                   the linear contacts acting in parallel, PFC's specimen state), beta_n =
//                   beta_s = 0.05, a velocity pulse entering at the left edge, fixed timestep;
//   relax_packing   (c) an unbonded dense frictional hex packing relaxing from 0.1-0.5 % overlaps
//                   (contacts open, the neighbour list is rebuilt);
//   loose_lattice_2pct_bonded  the benchmark of issue 7: radii scattered over 10 %, bonds only
//                   where the gap is <= 1 % of the pitch (about 2 % of the neighbour pairs), so
//                   it mostly measures an idle neighbour list. Kept for comparison with the old
//                   figures.
// Then the "busy machine" case: scene (a) at 10 k and 100 k disks on 1 and 2 threads while a
// spinning thread keeps one core busy (issue 12, item 3).
// Each case runs in a forked child so that its peak RSS is its own.
// "CPU ns" is the process CPU time per particle-step (all threads): on a shared machine it moves
// far less with the other load than the wall-clock rate does.
//
// (c) runs at 10 k and 100 k, the old lattice at 100 k only.
// Best of `repeats`: the VM's speed drifts by up to a third within minutes (LAMMPS's own figure
// for the same input read 6.0, 9.4 and 6.4e6 p-steps/s in three runs a minute apart), so each
// case runs `repeats` times in turn and the fastest run is kept; "slowest" prints the spread.
// Usage: bench_engine [max_disks (default 1000000)] [work per case, particle-steps (default 1e8)]
//                     [only this scene, e.g. bonded_lattice (for profiling), or "all"]
//                     [repeats (default 3)]

#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/engine/world.h"
#include "runner/omp_wait_policy.h"

using namespace demcal;

namespace {

constexpr double pitch = 2e-3;  // [m] lattice spacing
constexpr double rho = 2500.0;  // [kg/m^3]

enum class Scene { bonded_lattice, relax_packing, loose_lattice };

const char* name(Scene s) {
    switch (s) {
        case Scene::bonded_lattice:
            return "bonded_lattice";
        case Scene::relax_packing:
            return "relax_packing";
        case Scene::loose_lattice:
            return "loose_lattice_2pct_bonded";
    }
    return "?";
}

// Lattice site k of a hex lattice `side` disks wide.
Vec2 site(std::size_t k, std::size_t side) {
    const std::size_t i = k % side, j = k / side;
    return {pitch * (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2)),
            pitch * std::sqrt(3.0) / 2.0 * static_cast<double>(j)};
}

// (a): every neighbour touches (R = pitch / 2) and is bonded; a 1 - cos velocity pulse drives the
// left column. The automatic timestep of the bonded lattice is then frozen.
World bonded_lattice(std::size_t n) {
    WorldSettings s;
    s.model.kind = ContactModelKind::linearpbond;
    s.model.linear.dp_nratio = 0.05;
    s.model.linear.dp_sratio = 0.05;
    World w(s);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    w.bodies().reserve(n);
    VelocityDriver pulse;
    pulse.dof = dof_x;
    pulse.fn.kind = TimeFunction::Kind::one_minus_cos_pulse;
    pulse.fn.amplitude = 0.05;  // [m/s] well below any bond strength
    pulse.fn.frequency = 20e3;  // [Hz] a wavelength of ~0.3 m at ~6 km/s
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p = site(k, side);
        const auto id = w.bodies().add(p.x, p.y, 0.5 * pitch, rho);
        if (k % side == 0) pulse.bodies.push_back(id);
    }
    w.velocity_drivers().push_back(pulse);
    w.refresh();
    w.install_bonds(1e-3 * pitch, 1);
    w.settings().timestep = w.timestep();
    w.refresh();
    return w;
}

// (c): radii 0.1-0.5 % above the half pitch, friction 0.5, dashpots 0.05 and local damping 0.7
// (PFC's relaxation settings): the packing pushes itself apart, contacts open and the list is
// rebuilt every few tens of steps.
World relax_packing(std::size_t n) {
    WorldSettings s;
    s.model.kind = ContactModelKind::linear;
    s.model.linear.fric = 0.5;
    s.model.linear.dp_nratio = 0.05;
    s.model.linear.dp_sratio = 0.05;
    World w(s);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    w.bodies().reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p = site(k, side);
        const auto id = w.bodies().add(p.x, p.y, 0.5 * pitch * (1.001 + 0.004 * u(rng)), rho);
        w.bodies().local_damping[id] = 0.7;
    }
    w.refresh();
    return w;
}

// issue 7's packing: radii in [0.9, 1.0] x the half pitch, small random velocities, bonds where
// the gap is <= 1 % of the pitch.
World loose_lattice(std::size_t n) {
    WorldSettings s;
    s.model.kind = ContactModelKind::linearpbond;
    s.model.linear.dp_nratio = 0.2;
    s.model.linear.dp_sratio = 0.2;
    s.model.linear.fric = 0.5;
    World w(s);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    w.bodies().reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p = site(k, side);
        const auto id = w.bodies().add(p.x, p.y, 0.5 * pitch * (1.0005 - 0.1 * u(rng)), rho);
        w.bodies().vx[id] = 0.01 * (u(rng) - 0.5);
        w.bodies().vy[id] = 0.01 * (u(rng) - 0.5);
    }
    w.refresh();
    w.install_bonds(0.01 * pitch, 1);
    return w;
}

World build(Scene s, std::size_t n) {
    switch (s) {
        case Scene::bonded_lattice:
            return bonded_lattice(n);
        case Scene::relax_packing:
            return relax_packing(n);
        case Scene::loose_lattice:
            return loose_lattice(n);
    }
    return bonded_lattice(n);
}

struct Figures {
    double build_s = 0.0, run_s = 0.0;
    // [ns] process CPU time per particle-step (all threads; not measured with the busy core,
    // whose spinning thread is in this process). On a shared machine the wall-clock rate
    // measures the other load as much as the engine; the CPU time much less so.
    double cpu_ns_per_particle_step = 0.0;
    double steps = 0.0, particle_steps_per_s = 0.0, contact_updates_per_s = 0.0,
           bond_updates_per_s = 0.0, bytes_per_disk = 0.0, peak_rss_mib = 0.0, rebuilds = 0.0;
    double slowest_particle_steps_per_s = 0.0;  // the slowest of the repeats
};

double peak_rss_mib() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

double process_cpu_s() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Figures measure(Scene scene, std::size_t n, int threads, double work, bool busy_core) {
    Figures f;
    auto t0 = std::chrono::steady_clock::now();
    World w = build(scene, n);
    f.build_s = seconds_since(t0);
    RunContext ctx;
    ctx.threads = threads;
    const auto steps = static_cast<std::uint64_t>(std::max(20.0, work / static_cast<double>(n)));
    w.run(5, ctx);  // warm-up: first rebuild, page faults
    std::atomic<bool> stop{false};
    std::thread hog;
    if (busy_core)
        hog = std::thread([&] {
            volatile double x = 1.0;
            while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
        });
    const std::uint64_t rebuilds0 = w.rebuild_count();
    t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_s();
    w.run(steps, ctx);
    f.run_s = seconds_since(t0);
    const double cpu_s = process_cpu_s() - cpu0;
    stop = true;
    if (hog.joinable()) hog.join();
    const double ns = static_cast<double>(steps);
    f.steps = ns;
    f.particle_steps_per_s = static_cast<double>(n) * ns / f.run_s;
    if (!busy_core) f.cpu_ns_per_particle_step = 1e9 * cpu_s / (static_cast<double>(n) * ns);
    f.contact_updates_per_s = static_cast<double>(w.contacts().size()) * ns / f.run_s;
    f.bond_updates_per_s = static_cast<double>(w.bond_counts().intact) * ns / f.run_s;
    f.bytes_per_disk = static_cast<double>(w.memory_bytes()) / static_cast<double>(n);
    f.peak_rss_mib = peak_rss_mib();
    f.rebuilds = static_cast<double>(w.rebuild_count() - rebuilds0);
    return f;
}

// Runs one case in a child process (its own peak RSS, no OpenMP state inherited).
Figures measure_in_child(Scene scene, std::size_t n, int threads, double work, bool busy_core) {
    int fd[2];
    if (pipe(fd) != 0) std::abort();
    const pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        const Figures f = measure(scene, n, threads, work, busy_core);
        const ssize_t wrote = write(fd[1], &f, sizeof f);
        _exit(wrote == static_cast<ssize_t>(sizeof f) ? 0 : 1);
    }
    close(fd[1]);
    Figures f;
    const ssize_t got = read(fd[0], &f, sizeof f);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (got != static_cast<ssize_t>(sizeof f)) f = Figures{};
    return f;
}

// The fastest of `repeats` runs of one case (each in its own child), with the slowest rate kept.
Figures measure_best(Scene scene, std::size_t n, int threads, double work, bool busy_core, int repeats) {
    Figures best;
    double slowest = 0.0;
    for (int k = 0; k < repeats; ++k) {
        const Figures f = measure_in_child(scene, n, threads, work, busy_core);
        if (k == 0 || f.particle_steps_per_s > best.particle_steps_per_s) best = f;
        if (k == 0 || f.particle_steps_per_s < slowest) slowest = f.particle_steps_per_s;
    }
    best.slowest_particle_steps_per_s = slowest;
    return best;
}

struct Row {
    Scene scene;
    std::size_t n;
    int threads;
    bool busy;
    Figures f;
};

void print(const Row& r) {
    std::printf("%-26s %8zu %3d %4s %7.0f %10.3e %10.3e %10.3e %10.3e %8.0f %9.1f %5.0f %7.2f %7.1f\n",
                name(r.scene), r.n, r.threads, r.busy ? "busy" : "-", r.f.steps,
                r.f.particle_steps_per_s, r.f.slowest_particle_steps_per_s, r.f.bond_updates_per_s,
                r.f.contact_updates_per_s, r.f.bytes_per_disk, r.f.peak_rss_mib, r.f.rebuilds,
                r.f.build_s, r.f.cpu_ns_per_particle_step);
    std::fflush(stdout);
}

std::string json_row(const Row& r) {
    char buf[800];
    std::snprintf(
        buf, sizeof buf,
        "{\"scene\":\"%s\",\"disks\":%zu,\"threads\":%d,\"busy_core\":%s,\"steps\":%.0f,"
        "\"run_s\":%.4g,\"build_s\":%.4g,\"particle_steps_per_s\":%.4e,"
        "\"slowest_particle_steps_per_s\":%.4e,\"bond_updates_per_s\":%.4e,"
        "\"contact_updates_per_s\":%.4e,\"bytes_per_disk\":%.1f,\"peak_rss_mib\":%.1f,\"rebuilds\":"
        "%.0f,\"cpu_ns_per_particle_step\":%.1f}",
        name(r.scene), r.n, r.threads, r.busy ? "true" : "false", r.f.steps, r.f.run_s, r.f.build_s,
        r.f.particle_steps_per_s, r.f.slowest_particle_steps_per_s, r.f.bond_updates_per_s, r.f.contact_updates_per_s,
        r.f.bytes_per_disk, r.f.peak_rss_mib, r.f.rebuilds, r.f.cpu_ns_per_particle_step);
    return buf;
}

const Row* find(const std::vector<Row>& rows, Scene s, std::size_t n, int threads, bool busy) {
    for (const auto& r : rows)
        if (r.scene == s && r.n == n && r.threads == threads && r.busy == busy) return &r;
    return nullptr;
}

void verdict(const char* what, double measured, double target, bool at_least) {
    if (!(measured > 0.0)) {
        std::printf("target %-52s %10.3e  not measured\n", what, target);
        return;
    }
    const bool met = at_least ? measured >= target : measured <= target;
    std::printf("target %-52s %10.3e  measured %10.3e  %s\n", what, target, measured,
                met ? "met" : "MISSED");
}

void print_targets(const std::vector<Row>& rows) {
    auto ps = [&](std::size_t n, int t, bool busy = false) {
        const Row* r = find(rows, Scene::bonded_lattice, n, t, busy);
        return r ? r->f.particle_steps_per_s : 0.0;
    };
    const Row* r100 = find(rows, Scene::bonded_lattice, 100000, 1, false);
    verdict("(a) 100k, 1 thread [p-steps/s] >=", ps(100000, 1), 2.5e7, true);
    verdict("(a) 100k, 2 threads [p-steps/s] >=", ps(100000, 2), 4.5e7, true);
    for (int t : {1, 2}) {
        const double ratio = ps(100000, t) > 0.0 ? ps(1000000, t) / ps(100000, t) : 0.0;
        verdict(t == 1 ? "(a) 1M / 100k, 1 thread [-] >=" : "(a) 1M / 100k, 2 threads [-] >=",
                ratio, 0.8, true);
    }
    verdict("(a) 100k state per disk [bytes] <=", r100 ? r100->f.bytes_per_disk : 0.0, 400.0,
            false);
    // Busy machine: the 2-thread time against the 1-thread time, both with the other core busy.
    for (std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
        const double t1 = ps(n, 1, true), t2 = ps(n, 2, true);
        verdict(n == 10000 ? "(a) 10k, other core busy: time(2 thr)/time(1 thr) <="
                           : "(a) 100k, other core busy: time(2 thr)/time(1 thr) <=",
                t2 > 0.0 ? t1 / t2 : 0.0, 1.2, false);
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t max_disks = 1000000;
    double work = 1e8;
    std::string only = "all";
    int repeats = 3;
    CLI::App app{"bench_engine: engine throughput on scenes (a), (c) and the old loose lattice"};
    app.add_option("max_disks", max_disks, "largest case [disks]")->capture_default_str()->check(CLI::Range(1, 100000000));
    app.add_option("work", work, "work per case [particle-steps]")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("scene", only, "only this scene")
        ->capture_default_str()
        ->check(CLI::IsMember({"all", "bonded_lattice", "relax_packing", "loose_lattice_2pct_bonded"}));
    app.add_option("repeats", repeats, "runs per case, the fastest kept")->capture_default_str()->check(CLI::Range(1, 1000));
    CLI11_PARSE(app, argc, argv);
    demcal::use_passive_omp_wait(argv);
    if (only == "all") only.clear();
    std::printf("best of %d runs per case (slowest: the slowest of them)\n", repeats);
    std::printf("%-26s %8s %3s %4s %7s %10s %10s %10s %10s %8s %9s %5s %7s %7s\n", "scene", "disks", "thr",
                "load", "steps", "p-steps/s", "slowest", "bonds/s", "contacts/s", "B/disk", "RSS MiB",
                "rebld", "build s", "CPU ns");
    std::vector<Row> rows;
    for (Scene s : {Scene::bonded_lattice, Scene::relax_packing, Scene::loose_lattice}) {
        if (!only.empty() && only != name(s)) continue;
        for (std::size_t n : {std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
            if (n > max_disks) continue;
            // (c) and the old lattice are context for (a): fewer sizes keep make bench short
            if (s == Scene::relax_packing && n > 100000) continue;
            if (s == Scene::loose_lattice && n != 100000) continue;
            for (int threads : {1, 2}) {
                rows.push_back(
                    {s, n, threads, false, measure_best(s, n, threads, work, false, repeats)});
                print(rows.back());
            }
        }
    }
    // The busy machine: a small model (10 k disks, barriers every few tens of microseconds, the
    // case that fell off a cliff) and a large one.
    for (std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
        if (n > max_disks || !(only.empty() || only == name(Scene::bonded_lattice))) continue;
        for (int threads : {1, 2}) {
            rows.push_back({Scene::bonded_lattice, n, threads, true,
                            measure_best(Scene::bonded_lattice, n, threads, 0.5 * work, true, repeats)});
            print(rows.back());
        }
    }
    std::string json = "{\"bench\":\"engine\",\"cases\":[";
    for (std::size_t k = 0; k < rows.size(); ++k) {
        if (k > 0) json += ',';
        json += json_row(rows[k]);
    }
    std::printf("%s]}\n", json.c_str());
    print_targets(rows);
    return 0;
}
