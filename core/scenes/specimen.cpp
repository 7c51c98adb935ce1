// Specimen genesis (P&C 2004 / fistPkg style, physics.md §3).
//
// Design note.
// - Every phase is driven by a local, O(N) measure, so the cost is O(N x diameters across) and
//   does not wait for stress waves to cross a long strip:
//     (1) random sequential placement at 60 % of the final radii (a cell grid, no overlaps);
//     (2) radii grown uniformly to the target porosity over ~60 cycles per diameter across, with
//         frictionless, undamped (dashpot-free) contacts and local damping;
//     (3) the isotropic stress set to confining_stress by scaling all radii uniformly (P&C's
//         method): a bracketed secant on ln(scale) against the mean contact stress of the box;
//     (4) floaters (< min_contacts contacts, vessel walls counted) grown towards their third
//         neighbour and cycled, while servo walls hold each face at confining_stress;
//     (5) the user's model assigned (friction) and bonds installed at gaps <= bond_gap_fraction
//         x mean radius; (6) the vessel removed and the assembly relaxed.
//   Rejected: servo walls for the whole compaction (a wall slow enough to be quasi-static at
//   0.1 MPa, v << sigma0 / (rho c) ~ 1 mm/s, needs ~1e6 cycles to travel a tenth of a diameter),
//   and wall stresses as the measure of (3) (they need many wave crossings of the box to settle).
// - Packing contacts use absolute normal forces (lin_mode 0) and no dashpots, so changing radii
//   and rebuilding the contact list never leaves stale force states.
// - The cache (memory and files) lives in specimen_cache.{h,cpp}; a build holds a
//   SpecimenCacheLock on <file>.lock, so runs sharing the directory (Slurm jobs on several nodes
//   included) never build the same specimen twice at once.

#include "core/scenes/specimen.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <list>
#include <numeric>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <atomic>
#include <cstdio>
#include <utility>

#include "core/error.h"
#include "core/scenes/morton_order.h"
#include "core/validation.h"
#include "core/scenes/placement_grid.h"
#include "core/scenes/genesis_scene.h"
#include "core/scenes/scene_custom.h"
#include "core/scenes/specimen_cache.h"

namespace demcal {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double initial_scale = 0.6;         // placement radii / final radii
constexpr std::size_t renumber_min_disks = 16384;  // see Genesis::placement_order

using check::num;
using check::positive;
using check::require;

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double mean_disk_area(double d_min, double d_max) {
    // D uniform in [a, b]: E[D^2] = (a^2 + a b + b^2) / 3
    return 0.25 * pi * (d_min * d_min + d_min * d_max + d_max * d_max) / 3.0;
}

// Throttled progress: at most ~4 reports a second.
class Progress {
public:
    explicit Progress(const RunContext& ctx) : ctx_(ctx) {}
    void operator()(double fraction, const std::string& msg) {
        if (!ctx_.progress) return;
        const auto now = std::chrono::steady_clock::now();
        if (reported_ && now - last_ < std::chrono::milliseconds(250)) return;
        reported_ = true;
        last_ = now;
        ctx_.report(std::clamp(fraction, 0.0, 1.0), msg);
    }

private:
    const RunContext& ctx_;
    std::chrono::steady_clock::time_point last_{};
    bool reported_ = false;
};

// Mean unbalanced force over mean contact force: PFC's "mechanical ratio" (0 = equilibrium).
double force_ratio(const World& w) {
    const Bodies& b = w.bodies();
    double fu = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) fu += std::hypot(b.fx[i], b.fy[i]);
    double fc = 0.0;
    std::size_t m = 0;
    auto add = [&](const ContactState& st) {
        const double f = std::abs(st.fn + st.fdn + st.pb_fn) + std::abs(st.fs + st.fds + st.pb_fs);
        if (f > 0.0) {
            fc += f;
            ++m;
        }
    };
    for (std::size_t k = 0; k < w.contacts().size(); ++k) add(w.contacts().state(k));
    for (const ContactState& st : w.wall_contacts().state) add(st);
    if (m == 0 || b.size() == 0) return 0.0;
    return (fu / static_cast<double>(b.size())) / (fc / static_cast<double>(m));
}

class Genesis {
public:
    Genesis(const SpecimenDef& def, const RunContext& ctx)
        : def_(def), ctx_(ctx), progress_(ctx), world_(packing_settings(def)) {
        world_.set_stage("genesis");  // names the stage in a blow-up's message
    }

    Specimen run();

private:
    static WorldSettings packing_settings(const SpecimenDef& def) {
        WorldSettings s;
        s.model = def.model;
        s.model.linear.fric = 0.0;  // frictionless packing (P&C); friction assigned at bonding
        s.model.linear.dp_nratio = s.model.linear.dp_sratio = 0.0;
        s.model.linear.lin_mode = 0;  // absolute: radius changes never leave stale forces
        if (def.periodic_x) s.periodic_x = std::make_pair(0.0, def.width);
        // Growing radii does work the energy ledger does not book, so the engine's blow-up guard
        // would fire; check_finite() keeps the NaN guard.
        s.guard_interval = 0;
        return s;
    }

    void place();
    void draw_radii(std::mt19937_64& rng);
    void scatter_disks(std::mt19937_64& rng);
    std::vector<std::uint32_t> placement_order(const std::vector<double>& px, const std::vector<double>& py) const;
    void add_vessel();
    void grow();
    void set_stress(double budget_factor, double f0, double f1);
    struct Tiles {
        std::size_t nx = 1, ny = 1;
        double w = 0.0, h = 0.0;  // [m]
        std::size_t of(double x, double y) const;
    };
    Tiles tiles() const;
    std::vector<double> tile_stresses(const Tiles& t) const;
    double porosity() const;
    void eliminate_floaters();
    void bond_and_release(Specimen& out);

    // Cycles until the force ratio drops below tol or the budget runs out; returns the cycles.
    std::uint64_t settle(double tol, std::uint64_t budget, double f0, double f1, const char* phase);
    void check_finite() const;
    std::vector<int> floaters() const;
    std::vector<int> contact_counts() const;
    double contact_tolerance() const;
    double stress() const { return mean_contact_stress(world_, area_); }
    void log(const std::string& s) const { ctx_.info("genesis: " + s); }

    const SpecimenDef& def_;
    const RunContext& ctx_;
    Progress progress_;
    World world_;
    std::vector<double> target_radius_;  // [m] radii at the target porosity
    double area_ = 0.0;                  // [m^2] box area
    double d_mean_ = 0.0;                // [m]
    double n_across_ = 0.0;              // [-] mean diameters across the larger box side
    // [-] the box size the cycle budgets scale with: n_across_, capped. Growth and the tile servo
    // are local (a disk moves a fraction of a diameter, a tile is ~15 diameters), so past ~100
    // diameters across the box size no longer sets how many cycles they need; uncapped, the
    // budgets grew with sqrt(N) and genesis with N^1.5 (31 000 disks took over 30 minutes).
    double n_budget_ = 0.0;
    double grain_density_ = 0.0;         // [kg/m^3]
    std::size_t floaters_at_bonding_ = 0;
};

std::uint64_t Genesis::settle(double tol, std::uint64_t budget, double f0, double f1, const char* phase) {
    const std::uint64_t chunk = 50;
    std::uint64_t done = 0;
    while (done < budget) {
        world_.run(chunk, ctx_);
        done += chunk;
        check_finite();
        if (force_ratio(world_) < tol) break;
        progress_(f0 + (f1 - f0) * static_cast<double>(done) / static_cast<double>(budget),
                  std::string("genesis: ") + phase);
    }
    return done;
}

void Genesis::check_finite() const {
    const Bodies& b = world_.bodies();
    double sum = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) sum += b.x[i] + b.y[i] + b.vx[i] + b.vy[i] + b.omega[i];
    if (!std::isfinite(sum))
        throw RunError("genesis: non-finite positions or velocities at cycle " + std::to_string(world_.step_count()) +
                       "; lower timestep_safety or check the contact moduli");
}


// Genesis stage 1, placement (P&C step 1): draw the radii, scatter the disks at reduced size
// without overlaps, close them in the vessel. The stages share one generator, in this order.
void Genesis::place() {
    std::mt19937_64 rng(def_.seed);
    draw_radii(rng);
    scatter_disks(rng);
    add_vessel();
}

// The target radii: uniform diameters in [d_min, d_max], scaled to the exact target porosity.
void Genesis::draw_radii(std::mt19937_64& rng) {
    area_ = def_.width * def_.height;
    grain_density_ = def_.density_is_bulk ? def_.density / (1.0 - def_.porosity) : def_.density;
    const std::size_t n = estimate_particle_count(def_);
    target_radius_.resize(n);
    double solid = 0.0;
    for (auto& r : target_radius_) {
        r = 0.5 * (def_.d_min + (def_.d_max - def_.d_min) * uniform01(rng));
        solid += pi * r * r;
    }
    const double s = std::sqrt((1.0 - def_.porosity) * area_ / solid);
    double dsum = 0.0;
    for (auto& r : target_radius_) {
        r *= s;
        dsum += 2.0 * r;
    }
    d_mean_ = dsum / static_cast<double>(n);
    n_across_ = std::max(def_.width, def_.height) / d_mean_;
    n_budget_ = std::min(n_across_, 100.0);
}

// Random sequential addition at initial_scale of the target radii: up to 500 tries per disk for
// a spot that overlaps no disk placed before; a disk that finds none is left overlapping (growth
// pushes it out). The disks then enter the world in placement_order().
void Genesis::scatter_disks(std::mt19937_64& rng) {
    const double w = def_.width, h = def_.height;
    const std::size_t n = target_radius_.size();
    const double rmax = *std::max_element(target_radius_.begin(), target_radius_.end()) * initial_scale;
    PlacementGrid grid(w, h, 2.0 * rmax, def_.periodic_x, n);
    std::vector<double> px(n), py(n);
    std::size_t forced = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = target_radius_[i] * initial_scale;
        double x = 0.0, y = 0.0;
        bool ok = false;
        for (int attempt = 0; attempt < 500 && !ok; ++attempt) {
            x = def_.periodic_x ? w * uniform01(rng) : r + (w - 2.0 * r) * uniform01(rng);
            y = r + (h - 2.0 * r) * uniform01(rng);
            ok = grid.fits(x, y, r);
        }
        if (!ok) ++forced;
        grid.add(x, y, r);
        px[i] = x;
        py[i] = y;
    }
    if (forced > 0) log(std::to_string(forced) + " disks placed with overlaps");

    const std::vector<std::uint32_t> order = placement_order(px, py);
    std::vector<double> radius(n);
    Bodies& b = world_.bodies();
    b.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t i = order[k];
        radius[k] = target_radius_[i];
        const auto id = b.add(px[i], py[i], target_radius_[i] * initial_scale, grain_density_);
        b.local_damping[id] = def_.local_damping;
    }
    target_radius_ = std::move(radius);
}

// The order in which the placed disks become bodies. Up to renumber_min_disks, the order of
// placement: every specimen earlier versions generated is reproduced bit for bit. Above it, the
// order of a Morton curve over cells of one mean diameter, so that a disk's contact partners are
// near it in memory: placed at random, the partners of a 100 000-disk packing (tens of MB of
// body and contact state) are cache misses, and genesis could not finish 100 000 disks in
// 40 minutes. (A renumbering reorders every body's sum of contact forces, so it changes the bits
// of a specimen, not its statistics; below the threshold the state fits the cache anyway.)
std::vector<std::uint32_t> Genesis::placement_order(const std::vector<double>& px,
                                                    const std::vector<double>& py) const {
    if (px.size() > renumber_min_disks) return morton_order(px, py, d_mean_);
    std::vector<std::uint32_t> order(px.size());
    std::iota(order.begin(), order.end(), 0u);
    return order;
}

// The vessel: frictionless walls of the particles' modulus; servo fields set in phase 4.
void Genesis::add_vessel() {
    const double w = def_.width, h = def_.height;
    WallMaterial m;
    m.emod = def_.model.linear.emod;
    m.fric = 0.0;
    auto add_wall = [&](Vec2 p0, Vec2 p1, Vec2 axis) {
        Wall wall;
        wall.p0 = p0;
        wall.p1 = p1;
        wall.material = m;
        wall.servo_axis = axis;
        world_.walls().push_back(wall);
    };
    add_wall({0.0, 0.0}, {w, 0.0}, {0.0, 1.0});
    add_wall({0.0, h}, {w, h}, {0.0, -1.0});
    if (!def_.periodic_x) {
        add_wall({0.0, 0.0}, {0.0, h}, {1.0, 0.0});
        add_wall({w, 0.0}, {w, h}, {-1.0, 0.0});
    }
    world_.refresh();
}

void Genesis::grow() {
    // Uniform growth from initial_scale to 1 over `cycles`, applied every `every` cycles.
    const auto cycles = static_cast<std::uint64_t>(60.0 * n_budget_ + 2000.0);
    const std::uint64_t every = 10;
    const std::uint64_t increments = cycles / every;
    Bodies& b = world_.bodies();
    for (std::uint64_t k = 1; k <= increments; ++k) {
        const double f = initial_scale * std::pow(1.0 / initial_scale, static_cast<double>(k) /
                                                                       static_cast<double>(increments));
        for (std::uint32_t i = 0; i < b.size(); ++i) b.set_radius(i, target_radius_[i] * f);
        world_.refresh();
        world_.run(every, ctx_);
        if (k % 16 == 0) check_finite();
        progress_(0.02 + 0.33 * static_cast<double>(k) / static_cast<double>(increments), "genesis: growing radii");
    }
    const auto budget = static_cast<std::uint64_t>(40.0 * n_budget_ + 1000.0);
    settle(1e-2, budget, 0.35, 0.4, "settling at the target porosity");
    log("grown to the target porosity: mean contact stress " + num(stress()) + " Pa");
}

// Tiles of about 15 mean diameters: the servo's unit. A box-wide mean lets some regions jam
// while others stay loose, since stress needs many cycles to even out over a long or wide box.
Genesis::Tiles Genesis::tiles() const {
    Tiles t;
    t.nx = static_cast<std::size_t>(std::max(1.0, std::floor(def_.width / (15.0 * d_mean_))));
    t.ny = static_cast<std::size_t>(std::max(1.0, std::floor(def_.height / (15.0 * d_mean_))));
    t.w = def_.width / static_cast<double>(t.nx);
    t.h = def_.height / static_cast<double>(t.ny);
    return t;
}

std::size_t Genesis::Tiles::of(double x, double y) const {
    const auto i = static_cast<std::size_t>(std::clamp(x / w, 0.0, static_cast<double>(nx) - 1.0));
    const auto j = static_cast<std::size_t>(std::clamp(y / h, 0.0, static_cast<double>(ny) - 1.0));
    return j * nx + i;
}

std::vector<double> Genesis::tile_stresses(const Tiles& t) const {
    // Mean contact stress per tile: contacts binned by their midpoint.
    std::vector<double> sum(t.nx * t.ny, 0.0);
    const ContactStore& c = world_.contacts();
    const Bodies& b = world_.bodies();
    for (std::size_t k = 0; k < c.size(); ++k) {
        const double fn = c.fn[k] + c.fdn[k] + c.pb_fn[k];  // the arrays: state(k) copies all 15
        if (fn == 0.0) continue;
        const auto i = key_first(c.key[k]), j = key_second(c.key[k]);
        const Vec2 l = world_.separation(i, j);
        double xm = b.x[i] + 0.5 * l.x;
        if (def_.periodic_x) xm -= def_.width * std::floor(xm / def_.width);
        sum[t.of(xm, b.y[i] + 0.5 * l.y)] += fn * l.norm();
    }
    const double tile_area = area_ / static_cast<double>(t.nx * t.ny);
    for (double& v : sum) v /= 2.0 * tile_area;
    return sum;
}

void Genesis::set_stress(double budget_factor, double f0, double f1) {
    // A servo on the radii (P&C): every chunk of cycles each tile's radii are scaled by
    // exp(du), du = -gain (p - target) / K, K = dp/d(ln r) of that tile. Far above the target K
    // is about the affine stiffness (~emod); near jamming the packing answers far softer (the
    // 1 964-disk block: ~400x), and a fixed K made the approach from below take tens of
    // thousands of cycles. So K is measured: the secant (p - p_prev) / du_prev of the tile's
    // last chunk, log-averaged with the previous estimate, when the step was meant to move the
    // stress above its noise (2 % of the target) and did; otherwise the estimate doubles after an
    // overshoot and shrinks by 0.7 while the error stays on one side without falling by 30 %;
    // it is kept in [1e-4, 1] emod. Below 2 % of the
    // target the packing is loose and grows by a fixed small step. Done when every tile is
    // within 10 % five checks running. Each tile of ~15 diameters is servoed on its own stress
    // (tall strips and the paper's block need it).
    const double target = def_.confining_stress;
    const double emod = def_.model.linear.emod;
    const std::uint64_t chunk = 50;
    const Tiles t = tiles();
    const auto budget = static_cast<std::uint64_t>(budget_factor * (100.0 * n_budget_ + 5000.0));
    Bodies& b = world_.bodies();
    int good = 0;
    std::uint64_t done = 0;
    std::vector<double> p = tile_stresses(t);
    std::vector<double> factor(p.size(), 1.0), stiffness(p.size(), 0.2 * emod);
    std::vector<double> p_prev = p, du_prev(p.size(), 0.0);
    for (; done < budget; done += chunk) {
        for (std::size_t k = 0; k < p.size(); ++k) {
            const double dp = p[k] - p_prev[k];
            const double err = p[k] - target, err_prev = p_prev[k] - target;
            if (std::abs(stiffness[k] * du_prev[k]) > 0.02 * target && std::abs(dp) > 0.02 * target &&
                dp / du_prev[k] > 0.0)
                stiffness[k] = std::sqrt(stiffness[k] * dp / du_prev[k]);  // the secant
            else if (err * err_prev < 0.0)
                stiffness[k] *= 2.0;  // overshot: too soft an estimate
            else if (std::abs(err) > 0.05 * target && std::abs(err) > 0.7 * std::abs(err_prev))
                stiffness[k] *= 0.7;  // stuck on one side: too stiff an estimate
            stiffness[k] = std::clamp(stiffness[k], 1e-4 * emod, emod);
            double du = p[k] > 10.0 * target ? -0.5 * (p[k] - target) / emod
                                              : -0.5 * (p[k] - target) / stiffness[k];
            if (p[k] < 0.02 * target) du = 2e-5;
            du = std::clamp(du, -5e-3, 1e-4);
            factor[k] = std::exp(du);
            du_prev[k] = du;
        }
        for (std::uint32_t i = 0; i < b.size(); ++i) b.set_radius(i, b.radius[i] * factor[t.of(b.x[i], b.y[i])]);
        world_.refresh();
        world_.run(chunk, ctx_);
        check_finite();
        p_prev = p;
        p = tile_stresses(t);
        bool ok = true;
        for (double v : p) ok = ok && std::abs(v - target) <= 0.1 * target;
        good = ok ? good + 1 : 0;
        if (good >= 5) break;
        progress_(f0 + (f1 - f0) * static_cast<double>(done) / static_cast<double>(budget),
                  "genesis: setting the isotropic stress");
    }
    log("isotropic stress " + num(stress()) + " Pa (" + std::to_string(p.size()) + " tiles) after " +
        std::to_string(done) + " cycles of radius servo" + (good >= 5 ? "" : " (budget exhausted)") +
        "; porosity " + num(porosity()));
}

double Genesis::porosity() const {
    double solid = 0.0;
    for (double r : world_.bodies().radius) solid += pi * r * r;
    return 1.0 - solid / area_;
}

double Genesis::contact_tolerance() const {
    double rsum = 0.0;
    for (double r : world_.bodies().radius) rsum += r;
    return def_.bond_gap_fraction * rsum / static_cast<double>(world_.bodies().size());
}

std::vector<int> Genesis::contact_counts() const {
    // Contacts as bonding will see them: ball pairs and walls within the installation gap. At
    // 0.1 MPa the overlaps are ~1e-9 m, so counting only strict overlaps would make the count
    // flicker with every nanometre of motion.
    const double tol = contact_tolerance();
    const Bodies& b = world_.bodies();
    std::vector<int> z(b.size(), 0);
    const ContactStore& c = world_.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
        const auto i = key_first(c.key[k]), j = key_second(c.key[k]);
        if (world_.separation(i, j).norm() - b.radius[i] - b.radius[j] <= tol) {
            ++z[i];
            ++z[j];
        }
    }
    for (const Wall& w : world_.walls())
        for (std::uint32_t i = 0; i < b.size(); ++i)
            if (std::abs((Vec2{b.x[i], b.y[i]} - w.p0).dot(w.servo_axis)) - b.radius[i] <= tol) ++z[i];
    return z;
}

std::vector<int> Genesis::floaters() const {
    const std::vector<int> z = contact_counts();
    std::vector<int> f;
    for (std::size_t i = 0; i < z.size(); ++i)
        if (z[i] < def_.min_contacts) f.push_back(static_cast<int>(i));
    return f;
}

void Genesis::eliminate_floaters() {
    // Each round grows every floater towards its min_contacts-th neighbour surface (ball or wall)
    // so that it ends within the contact tolerance of it, by at most 5 % a round; the radius
    // servo takes the stress back to the target every few rounds and at the end.
    Bodies& b = world_.bodies();
    std::size_t first = 0;
    const auto kth = static_cast<std::size_t>(std::max(1, def_.min_contacts)) - 1;
    const int rounds = 45;
    const int servo_every = 5;
    const std::uint64_t relax_cycles = 200;
    bool servo_pending = false;
    for (int it = 0; it < rounds; ++it) {
        const std::vector<int> f = floaters();
        if (it == 0) first = f.size();
        if (f.empty()) break;
        // Growing floaters must not loosen the rest: stop a runaway (the count doubling), which
        // a box-wide stress servo produced on the paper's 8 m x 6 m block.
        if (f.size() > 2 * first + 10) break;
        const double tol = contact_tolerance();
        std::vector<std::vector<double>> need(b.size());  // radius that would touch each neighbour
        std::vector<char> is_floater(b.size(), 0);
        for (int i : f) is_floater[static_cast<std::size_t>(i)] = 1;
        const ContactStore& cl = world_.contacts();
        for (std::size_t k = 0; k < cl.size(); ++k) {
            const auto i = key_first(cl.key[k]), j = key_second(cl.key[k]);
            if (!is_floater[i] && !is_floater[j]) continue;
            const double dist = world_.separation(i, j).norm();
            if (is_floater[i]) need[i].push_back(dist - b.radius[j]);
            if (is_floater[j]) need[j].push_back(dist - b.radius[i]);
        }
        for (const Wall& w : world_.walls()) {
            for (int i : f) {
                const auto u = static_cast<std::uint32_t>(i);
                const double dist = std::abs((Vec2{b.x[u], b.y[u]} - w.p0).dot(w.servo_axis));
                if (dist - b.radius[u] < 0.2 * b.radius[u]) need[u].push_back(dist);
            }
        }
        for (int i : f) {
            const auto u = static_cast<std::uint32_t>(i);
            const double r = b.radius[u];
            double r_new = r * 1.05;
            if (need[u].size() > kth) {
                std::nth_element(need[u].begin(), need[u].begin() + static_cast<long>(kth), need[u].end());
                r_new = std::clamp(need[u][kth] - 0.25 * tol, r, r * 1.05);
            }
            b.set_radius(u, r_new);
        }
        world_.refresh();
        // A short relaxation lets the grown floaters find their neighbours; the stress servo runs
        // every servo_every rounds and once at the end. (A servo after every round cost 30 x
        // 2 500-3 750 cycles, three quarters of genesis, mostly hovering within noise of 10 %.)
        const double f0 = 0.6 + 0.3 * it / rounds;
        if ((it + 1) % servo_every == 0) {
            set_stress(0.25, f0, f0 + 0.3 / rounds);
            servo_pending = false;
        } else {
            world_.run(relax_cycles, ctx_);
            check_finite();
            servo_pending = true;
            progress_(f0, "genesis: growing floaters");
        }
    }
    if (servo_pending) set_stress(0.25, 0.9, 0.95);
    floaters_at_bonding_ = floaters().size();
    log("floaters: " + std::to_string(first) + " -> " + std::to_string(floaters_at_bonding_) + "; stress " +
        num(stress()) + " Pa, porosity " + num(porosity()));
}

void Genesis::bond_and_release(Specimen& out) {
    // Box = the vessel's faces now (the servo moved them slightly).
    const auto& walls = world_.walls();
    out.box_y_min = walls[0].p0.y;
    out.box_y_max = walls[1].p0.y;
    if (def_.periodic_x) {
        out.box_x_min = 0.0;
        out.box_x_max = def_.width;
    } else {
        out.box_x_min = walls[2].p0.x;
        out.box_x_max = walls[3].p0.x;
    }
    area_ = (out.box_x_max - out.box_x_min) * (out.box_y_max - out.box_y_min);

    world_.set_model(def_.model);  // friction (and the user's contact settings) assigned
    const Bodies& b = world_.bodies();
    double rsum = 0.0;
    for (double r : b.radius) rsum += r;
    const double r_mean = rsum / static_cast<double>(b.size());
    if (def_.model.kind == ContactModelKind::linearpbond)
        world_.install_bonds(def_.bond_gap_fraction * r_mean, def_.seed ^ 0x9e3779b97f4a7c15ull);

    world_.walls().clear();
    world_.refresh();
    // Relax until the assembly is at rest: the wave and UCS scenes start from this state, and a
    // specimen still moving would be measured as signal.
    const auto budget = static_cast<std::uint64_t>(120.0 * n_budget_ + 3000.0);
    settle(1e-4, budget, 0.95, 1.0, "relaxing without the vessel");
    // Stored at rest: the residual velocities of the damped relaxation are not part of the state.
    {
        Bodies& bb = world_.bodies();
        std::fill(bb.vx.begin(), bb.vx.end(), 0.0);
        std::fill(bb.vy.begin(), bb.vy.end(), 0.0);
        std::fill(bb.omega.begin(), bb.omega.end(), 0.0);
    }

    double solid = 0.0;
    for (double r : b.radius) solid += pi * r * r;
    const std::vector<int> z = world_.coordination();
    double zsum = 0.0;
    for (int k : z) zsum += k;
    out.stats.particles = b.size();
    out.stats.porosity = 1.0 - solid / area_;
    out.stats.coordination = zsum / static_cast<double>(b.size());
    out.stats.bonds = world_.bond_counts().intact;
    out.stats.floaters = floaters_at_bonding_;
    out.stats.locked_in_stress = stress();
    out.stats.grain_density = grain_density_;
    out.stats.steps = world_.step_count();
    out.bodies = world_.bodies();
    out.contacts = world_.contact_list();
}

Specimen Genesis::run() {
    Specimen out;
    out.def = def_;
    progress_(0.0, "genesis: placing disks");
    place();
    grow();
    set_stress(1.0, 0.4, 0.6);
    eliminate_floaters();
    bond_and_release(out);
    return out;
}

}  // namespace

// ---- public -----------------------------------------------------------------------------------

void clear_specimen_cache() { specimen_memory_cache().clear(); }

void validate(const SpecimenDef& d) {
    positive(d.width, "/width");
    positive(d.height, "/height");
    positive(d.d_min, "/d_min");
    positive(d.d_max, "/d_max");
    require(d.d_max >= d.d_min, "/d_min", "must be <= d_max = " + num(d.d_max), d.d_min);
    require(std::isfinite(d.porosity) && d.porosity >= 0.05 && d.porosity < 0.6, "/porosity",
            "must be in [0.05, 0.6) (2D disk packings jam near 0.16)", d.porosity);
    positive(d.density, "/density");
    positive(d.confining_stress, "/confining_stress");
    require(std::isfinite(d.local_damping) && d.local_damping > 0.0 && d.local_damping < 1.0, "/local_damping",
            "must be in (0, 1) for genesis (quasi-static)", d.local_damping);
    require(std::isfinite(d.bond_gap_fraction) && d.bond_gap_fraction >= 0.0 && d.bond_gap_fraction < 0.1,
            "/bond_gap_fraction", "must be in [0, 0.1) (below the contact margin)", d.bond_gap_fraction);
    require(d.min_contacts >= 0 && d.min_contacts <= 5, "/min_contacts", "must be in [0, 5]", d.min_contacts);
    validate_model(d.model, "");
    require(d.width >= 3.0 * d.d_max, "/width", "must hold at least 3 of the largest disks (d_max = " +
                                                    num(d.d_max) + " m)", d.width);
    require(d.height >= 3.0 * d.d_max, "/height", "must hold at least 3 of the largest disks (d_max = " +
                                                      num(d.d_max) + " m)", d.height);
    const double n = (1.0 - d.porosity) * d.width * d.height / mean_disk_area(d.d_min, d.d_max);
    require(n <= 2e6, "/d_min", "the specimen would hold more than 2e6 disks; use larger disks or a smaller box", n);
}

Specimen generate_specimen(const SpecimenDef& def, const RunContext& ctx, SpecimenSource* source) {
    validate(def);
    auto set_source = [&](SpecimenSource v) { if (source) *source = v; };
    const std::string key = specimen_cache_key(def);
    if (auto hit = specimen_memory_cache().find(key)) {
        ctx.info("genesis: specimen from the memory cache");
        set_source(SpecimenSource::memory_cache);
        return *hit;
    }
    std::string path;
    SpecimenCacheLock lock;
    if (!ctx.cache_dir.empty()) {
        path = specimen_cache_path(ctx.cache_dir, key);
        // Checked again under the lock: a run that waited finds the specimen its peer built.
        for (int pass = 0; pass < 2; ++pass) {
            if (auto s = read_specimen_file(path, key, def)) {
                ctx.info("genesis: specimen from " + path);
                auto shared = std::make_shared<const Specimen>(std::move(*s));
                specimen_memory_cache().insert(key, shared);
                set_source(SpecimenSource::file_cache);
                return *shared;
            }
            if (pass == 0) lock.acquire(path + ".lock");
        }
    }
    Genesis g(def, ctx);
    auto shared = std::make_shared<const Specimen>(g.run());
    if (!path.empty()) write_specimen_file(path, serialize_specimen(*shared, key), ctx);
    specimen_memory_cache().insert(key, shared);
    set_source(SpecimenSource::generated);
    return *shared;
}

World world_from_specimen(const Specimen& s, WorldSettings settings) {
    if (s.def.periodic_x) settings.periodic_x = std::make_pair(s.box_x_min, s.box_x_max);
    const bool same_model = [&] {
        SpecimenDef a = s.def, b = s.def;
        b.model = settings.model;
        return specimen_cache_key(a) == specimen_cache_key(b);
    }();
    ContactModelDef wanted = settings.model;
    settings.model = s.def.model;
    World w(std::move(settings));
    w.bodies() = s.bodies;
    w.refresh();
    w.restore_contacts(s.contacts);
    if (!same_model) w.set_model(wanted);  // re-mixed, bonds and forces kept
    return w;
}

}  // namespace demcal
