#include "core/engine/world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "core/engine/block_forces.h"
#include "core/engine/body_update.h"
#include "core/engine/contact_kernel.h"
#include "core/engine/min_image.h"
#include "core/engine/pair_geometry.h"
#include "core/engine/plausibility.h"
#include "core/error.h"

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

namespace demcal {

namespace {
int omp_thread() {
#ifdef DEMCAL_HAVE_OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}
int omp_team() {
#ifdef DEMCAL_HAVE_OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}

// The kernel's views of a ball-ball contact (contact_kernel.h): locals the loop fills from the
// store's arrays (contact_store.h) and writes back; the bond members only for a bonded one.
struct HotConfig {
    double kn, ks, cn, cs, fric;
    std::uint8_t dp_mode, lin_mode;
    double pb_kn_area = 0.0, pb_ks_area = 0.0, pb_kn_inertia = 0.0, pb_radius = 0.0, pb_area = 0.0,
           pb_inertia = 0.0, pb_ten = 0.0, pb_coh = 0.0, pb_tan_fa = 0.0, pb_mcf = 1.0;
};
struct HotState {
    double fn, fs, fdn, fds, e_dashpot, e_slip;  // the energies: of this step (the store keeps totals)
    BondState bond;
    bool slipping, touching;
    double pb_fn = 0.0, pb_fs = 0.0, pb_m = 0.0, e_break = 0.0;
};
// Below this many contacts the force loop runs on one thread whatever the host asked for: the
// threads' wake-up (passive waiting, runner/omp_wait_policy.h) and the serial stages around the
// loop (switching corrections, walls, ledger) outweigh the split; above it the stage's probe
// (below) decides. Measured idle on 2 cores, 1 vs 2 threads with the loop parallel: the standard
// wave strip (2 619 disks, ~6 000 contacts) 21.5 vs 28.9 s; the bonded lattice of bench_engine
// (only the contacts the pulse opens switch) gains 1.27x at 7 500 contacts and 1.39x at 30 000;
// the paper's UCS (1 646 disks in placement order, 3 932 contacts; issue 12) 42-49 us per force
// stage on 2 threads against 43-47 us on one, so nothing to gain below this. The result is
// bit-identical either way.
constexpr std::size_t parallel_min = 8192;
// The Verlet and local-damping loops do a few flops per body, less than a parallel region's
// start and join for a few thousand disks (perf: a quarter of the 1 646-disk UCS step went to
// libgomp on 2 threads); from this many bodies on they share the force stage's team and its
// probe's verdict. (At 1 024, the 10 k lattice ran 5 % faster idle on 2 threads, but with the
// other core busy 2 threads took 1.12-1.14x the 1-thread time against 1.03.)
constexpr std::size_t parallel_min_bodies = 16384;
}  // namespace

double TimeFunction::value(double time) const {
    const double t = time - delay;
    switch (kind) {
        case Kind::constant:
            return amplitude;
        case Kind::ramp:
            return ramp_time > 0.0 ? amplitude * std::min(1.0, std::max(0.0, t) / ramp_time) : amplitude;
        case Kind::one_minus_cos_pulse:
            if (t < 0.0 || t > 1.0 / frequency) return 0.0;
            return amplitude * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * frequency * t));
    }
    return 0.0;
}

World::World(WorldSettings settings) : settings_(std::move(settings)) {}

Vec2 World::separation(std::uint32_t i, std::uint32_t j) const {
    double dx = bodies_.x[j] - bodies_.x[i];
    if (settings_.periodic_x) {
        const double period = settings_.periodic_x->second - settings_.periodic_x->first;
        dx = min_image(dx, period);
    }
    return {dx, bodies_.y[j] - bodies_.y[i]};
}

double World::inertial_mass(std::uint32_t i) const {
    // A disk whose every DOF is prescribed is, to its contacts, a wall: infinite mass.
    return bodies_.fixed[i] == dof_all ? std::numeric_limits<double>::infinity() : bodies_.mass[i];
}

void World::wrap_periodic(std::uint32_t i) {
    if (!settings_.periodic_x) return;
    const auto [lo, hi] = *settings_.periodic_x;
    const double period = hi - lo;
    double& x = bodies_.x[i];
    if (x < lo || x >= hi) x -= period * std::floor((x - lo) / period);
}

// ---------------------------------------------------------------------------------------------
// configuration

void World::refresh() {
    const std::size_t n = bodies_.size();
    for (const auto& d : velocity_drivers_)
        for (auto b : d.bodies) bodies_.fixed[b] |= d.dof;
    double rsum = 0.0;
    for (std::size_t i = 0; i < n; ++i) rsum += bodies_.radius[i];
    const double rmean = n ? rsum / static_cast<double>(n) : 1.0;
    margin_ = settings_.margin_fraction * rmean;
    for (std::size_t i = 0; i < n; ++i) wrap_periodic(static_cast<std::uint32_t>(i));

    constrained_.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (bodies_.fixed[i] != 0) constrained_.push_back(static_cast<std::uint32_t>(i));
    constrained_fx_prev_.assign(constrained_.size(), 0.0);
    constrained_fy_prev_.assign(constrained_.size(), 0.0);
    constrained_t_prev_.assign(constrained_.size(), 0.0);
    std::size_t driven = 0;
    for (const auto& d : force_drivers_) driven += d.bodies.size();
    force_driver_prev_.assign(2 * driven, 0.0);
    absorber_prev_.assign(2 * absorbers_.size(), 0.0);
    contacts_.model = ModelConstants::of(settings_.model);
    force_sums_cleared_ = false;  // a caller may have set forces since the last step
    rebuild();
    if (steps_ == 0) evaluate_at_rest();
}

void World::evaluate_at_rest() {
    // Forces of the initial configuration (overlaps present at t = 0), so that the first
    // integration and the initial energy ledger see them.
    at_rest_ = true;
    contact_forces(1);
    boundary_forces();
    at_rest_ = false;
    bonds_broke_ = false;
}

void World::clear_contacts() {
    for (std::size_t k = 0; k < contacts_.size(); ++k) accumulate_retired(contacts_, k);
    for (std::size_t k = 0; k < wall_contacts_.size(); ++k) accumulate_retired(wall_contacts_, k);
    contacts_.clear();
    wall_contacts_.clear();
    need_rebuild_ = true;
}

void World::restore_contacts(const PairList& contacts) {
    // The store derives a bond's geometry from its disks' radii (contact_store.h): a saved bond
    // whose geometry is not that one (radii changed after bonding, another model) would silently
    // get other stiffnesses, so it is refused.
    const BondDef& bd = settings_.model.bond;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        if (contacts.state[k].bond != BondState::bonded) continue;
        const auto i = key_first(contacts.key[k]), j = key_second(contacts.key[k]);
        if (i >= bodies_.size() || j >= bodies_.size())
            throw InputError("/contacts", "contact " + std::to_string(k) + " refers to a disk that does not exist");
        const BondGeometry g = bond_geometry(bd.pb_rmul, bd.pb_emod, bd.pb_kratio, bodies_.radius[i], bodies_.radius[j]);
        const ContactConfig& c = contacts.config[k];
        if (g.radius != c.pb_radius || g.kn_area != c.pb_kn_area || g.ks_area != c.pb_ks_area ||
            g.kn_inertia != c.pb_kn_inertia)
            throw InputError("/contacts", "bond " + std::to_string(i) + "-" + std::to_string(j) +
                                              ": its saved geometry is not the one its disks' radii and the "
                                              "model give (radii changed after bonding?)");
    }
    contacts_.model = ModelConstants::of(settings_.model);
    contacts_.assign(contacts);
    rebuild();
    if (steps_ == 0) evaluate_at_rest();
}

template <class List>
void World::accumulate_retired(const List& list, std::size_t k) {
    e_retired_dashpot_ += list.retired_dashpot(k);
    e_retired_slip_ += list.retired_slip(k);
    e_retired_break_ += list.retired_break(k);
}

// In place, so a rebuild needs no second copy of the contact list (its config and state are
// most of the engine's memory). Pass 1 walks the sorted list and the sorted candidates forwards,
// noting the survivors, which are then compacted to the front (the write index never passes the
// read index), and the new keys; pass 2 merges the new keys in from the back (the write index
// never falls below the read index). The result is the same sorted list a merge into a fresh
// buffer gives. The moves are planned first and then carried out array by array
// (List::move_entries): the contact store has 19 arrays, and moving an entry across all of them
// at once touched 44 streams (scene (c) at 10 k disks: the rebuild went from below 1 % of the
// step to 5 % when the store became arrays).
template <class List, class Mix>
void World::merge_candidates(List& list, bool keep_bonded, Mix&& mix) {
    fresh_.clear();
    std::vector<EntryMove> moves;
    std::size_t w = 0, a = 0, c = 0;
    auto keep = [&](std::size_t k) {
        if (w != k) moves.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(w)});
        ++w;
    };
    const std::size_t n_old = list.size();
    while (a < n_old || c < candidates_.size()) {
        if (c == candidates_.size() || (a < n_old && list.key[a] < candidates_[c])) {
            if (keep_bonded && list.bonded(a)) keep(a);
            else accumulate_retired(list, a);
            ++a;
        } else if (a == n_old || candidates_[c] < list.key[a]) {
            fresh_.push_back(candidates_[c++]);
        } else {
            keep(a++);
            ++c;
        }
    }
    list.move_entries(moves, search_threads_);  // ascending: each source is read before it is overwritten
    moves.clear();
    const std::size_t total = w + fresh_.size();
    list.resize(total);
    std::vector<EntryMove> inits;  // (index into fresh_, slot)
    std::size_t o = total, i = w, j = fresh_.size();
    while (j > 0) {
        --o;
        if (i > 0 && list.key[i - 1] > fresh_[j - 1]) {
            --i;
            moves.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(o)});
        } else {
            --j;
            inits.push_back({static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(o)});
        }
    }
    // descending: each source is read before it is overwritten; no move reads a slot a new
    // entry takes (those lie above every later source)
    list.move_entries(moves, search_threads_);
    for (const EntryMove& e : inits) list.init_entry(e.to, fresh_[e.from], mix(fresh_[e.from]));
    // The new keys are few after the first build: its capacity (a key per contact) is released.
    fresh_.clear();
    fresh_.shrink_to_fit();
}

namespace {

// Closest point on segment [a, b] to p.
Vec2 closest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 ab = b - a;
    const double len2 = ab.dot(ab);
    double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    return a + ab * s;
}

// Standard normal deviate (Box-Muller) from a 64-bit engine: portable across standard libraries,
// unlike std::normal_distribution, so a seed gives the same strengths everywhere.
double normal_deviate(std::mt19937_64& rng) {
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Installs a parallel bond on contact c with its strengths drawn from bd (normal deviates from
// rng, clipped at 0).
void bond_contact(ContactStore& contacts, std::size_t c, const BondDef& bd, const std::vector<double>& radius,
                  std::mt19937_64& rng) {
    const double ten = std::max(0.0, bd.pb_ten + bd.pb_ten_sd * normal_deviate(rng));
    const double coh = std::max(0.0, bd.pb_coh + bd.pb_coh_sd * normal_deviate(rng));
    ContactConfig cfg = contacts.config(c, radius);
    ContactState st = contacts.state(c);
    install_bond(bd, radius[key_first(contacts.key[c])], radius[key_second(contacts.key[c])], ten, coh, cfg, st);
    contacts.set(c, cfg, st);
}

}  // namespace

void World::rebuild() {
    const Bodies& b = bodies_;
    grid_.find_pairs(b, margin_, settings_.periodic_x, candidates_, search_threads_);

    // Surviving pairs keep their state, new pairs are mixed, bonded pairs are kept even when
    // they left the margin.
    merge_candidates(contacts_, true, [&](std::uint64_t key) {
        const std::uint32_t i = key_first(key), j = key_second(key);
        return mix_ball_ball(settings_.model, b.radius[i], b.radius[j], inertial_mass(i), inertial_mass(j));
    });

    // Ball-wall candidates (few walls: a direct loop), merged the same way. Most bodies are far
    // from every wall: a squared distance beyond the reach by a relative 1e-9 (far more than its
    // rounding) rules a body out before the exact test (hypot, 3-4 % of a genesis run when it
    // ran on every body), so the list is the one of the exact test alone.
    candidates_.clear();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        for (std::size_t i = 0; i < b.size(); ++i) {
            const Vec2 p{b.x[i], b.y[i]};
            const Vec2 d = closest_on_segment(p, walls_[w].p0, walls_[w].p1) - p;
            const double reach = (b.radius[i] + margin_) * (1.0 + 1e-9);
            if (d.x * d.x + d.y * d.y >= reach * reach) continue;
            if (d.norm() - b.radius[i] < margin_)
                candidates_.push_back(pair_key(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(w)));
        }
    }
    std::sort(candidates_.begin(), candidates_.end());
    merge_candidates(wall_contacts_, false, [&](std::uint64_t key) {
        const std::uint32_t i = key_first(key), w = key_second(key);
        return mix_ball_wall(walls_[w].material, b.radius[i], b.mass[i]);
    });

    std::copy(b.x.begin(), b.x.end(), bodies_.x_ref.begin());
    std::copy(b.y.begin(), b.y.end(), bodies_.y_ref.begin());
    max_disp_since_build_ = 0.0;
    wall_disp_since_build_ = 0.0;
    owner_split_.clear();  // the contact list changed
    ++rebuilds_;
    need_rebuild_ = false;
    compute_timestep();
}

namespace {

// One body's sums over its contacts, for compute_timestep's two estimates.
struct StiffnessSums {
    double kn, ks, krot;              // dashpot-inflated (PFC)
    double kn_raw, ks_raw, krot_raw;  // plain stiffness sums
    double cn, cs, crot;              // dashpot coefficient sums
    // one contact's terms; r2: the body's radius squared
    void add(const ContactConfig& cfg, double r2) {
        kn += cfg.dt_kn;
        ks += cfg.dt_ks;
        krot += cfg.pb_kn_inertia + cfg.dt_ks * r2;
        kn_raw += cfg.kn + cfg.pb_kn_area;
        ks_raw += cfg.ks + cfg.pb_ks_area;
        krot_raw += cfg.pb_kn_inertia + (cfg.ks + cfg.pb_ks_area) * r2;
        cn += cfg.cn;
        cs += cfg.cs;
        crot += cfg.cs * r2;
    }
};

// Estimate (2): the damped oscillator of inertia `mass`, stiffness k and dashpot c.
double oscillator_limit(double mass, double k, double c) {
    if (k <= 0.0) return std::numeric_limits<double>::infinity();
    const double omega = std::sqrt(2.0 * k / mass);
    const double zeta = std::sqrt(2.0) * c / (2.0 * std::sqrt(mass * k));
    return 2.0 / omega * dashpot_timestep_factor(zeta);
}

// The smaller of body i's estimates (1) and (2), from its sums.
double body_timestep_limit(const StiffnessSums& s, const ContactModelDef& model, const Bodies& b, std::uint32_t i) {
    // A body with no candidate contacts yet still gets the limit of one contact with a disk of
    // its own size, so that a contact forming later cannot make the step unstable.
    const ContactConfig self = mix_ball_ball(model, b.radius[i], b.radius[i], b.mass[i], b.mass[i]);
    const double r2 = b.radius[i] * b.radius[i];
    const double ktran = std::max({s.kn, s.ks, self.dt_kn, self.dt_ks});
    const double krot = std::max(s.krot, self.dt_ks * r2);
    double dt_min = std::numeric_limits<double>::infinity();  // a NaN limit is skipped, as by std::min
    dt_min = std::min(dt_min, std::sqrt(b.mass[i] / ktran));
    dt_min = std::min(dt_min, std::sqrt(b.inertia[i] / krot));
    dt_min = std::min(dt_min, oscillator_limit(b.mass[i], s.kn_raw, s.cn));
    dt_min = std::min(dt_min, oscillator_limit(b.mass[i], s.ks_raw, s.cs));
    return std::min(dt_min, oscillator_limit(b.inertia[i], s.krot_raw, s.crot));
}

}  // namespace

void World::compute_timestep() {
    // Two estimates per body, the smaller wins:
    //  (1) PFC's: dt_i = sqrt(m / sum k_eff) with every contact's stiffness inflated by its own
    //      dashpot, k / (sqrt(1+b^2) - b)^2 (physics.md §2, §7);
    //  (2) the body's own damped oscillator: omega = sqrt(2 sum k / m), zeta = sqrt(2) sum c /
    //      (2 sqrt(m sum k)) (the factor 2 bounds the coupled modes, Gershgorin), and
    //      dt_i = (2 / omega) (sqrt(1+zeta^2) - zeta).
    // (1) alone is not conservative when a body has many strongly damped contacts: with six
    // contacts at beta = 0.5 the body-level damping ratio exceeds 1 and the lattice diverged at
    // 0.8 of estimate (1) in our tests. At beta = 0, (2) is sqrt(2) above (1), so (1) governs and
    // PFC's behaviour is unchanged.
    // Which contacts count (bilinear contacts, issue 10): every contact in the list, i.e. every
    // pair closer than the Verlet margin (all that can close before the next rebuild, which
    // recomputes dt) and every bonded pair whatever its gap, with the stiffness it has when
    // closed: linear (dashpot-inflated in (1)) plus bond, in the translational, the rotational
    // and the damped estimate (2). An open contact thus never makes the step unstable on closing.
    // (tests/core/test_switching.cpp checks this against the pair's exact modes.)
    // The per-body sums are scratch of this call (not members: they were 72 B per disk held for
    // a computation that runs only at rebuilds and bond breaks).
    //
    // On a large world (a rebuild's team, as the neighbour search's) each thread takes a range of
    // bodies: it runs through every contact in order and adds the terms of its own bodies, so a
    // body's sums are the same fold in contact order as on one thread, and the minimum is
    // order-free: the same bits. (Serial, this was 4 % of the main thread of a 31 400-disk
    // genesis, which rebuilds every 10 to 50 cycles.)
    const Bodies& b = bodies_;
    const std::size_t n = b.size();
    // default-initialised (not zeroed here): each thread zeroes its own range
    const std::unique_ptr<StiffnessSums[]> sums(new StiffnessSums[n]);
    // bodies [lo, hi): their sums in contact order, then the smallest of their limits
    auto range_limit = [&](std::uint32_t lo, std::uint32_t hi) {
        auto add = [&](std::uint32_t i, const ContactConfig& cfg) { sums[i].add(cfg, b.radius[i] * b.radius[i]); };
        for (std::uint32_t i = lo; i < hi; ++i) sums[i] = StiffnessSums{};
        for (std::size_t c = 0; c < contacts_.size(); ++c) {
            const std::uint32_t i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
            const bool own_i = i >= lo && i < hi, own_j = j >= lo && j < hi;
            if (!own_i && !own_j) continue;
            const ContactConfig cfg = contacts_.config(c, bodies_.radius);
            if (own_i) add(i, cfg);
            if (own_j) add(j, cfg);
        }
        for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
            const std::uint32_t i = key_first(wall_contacts_.key[c]);
            if (i >= lo && i < hi) add(i, wall_contacts_.config[c]);
        }
        double dt_min = std::numeric_limits<double>::infinity();
        for (std::uint32_t i = lo; i < hi; ++i) {
            if (b.fixed[i] == dof_all || b.inv_mass[i] == 0.0) continue;
            dt_min = std::min(dt_min, body_timestep_limit(sums[i], settings_.model, b, i));
        }
        return dt_min;
    };
    const int team = search_threads_ > 1 && n >= NeighborGrid::parallel_search_min ? search_threads_ : 1;
    std::vector<double> limit(static_cast<std::size_t>(team), std::numeric_limits<double>::infinity());
#pragma omp parallel num_threads(team) if (team > 1)
    {
        const auto t = static_cast<std::size_t>(omp_thread()), nt = static_cast<std::size_t>(omp_team());
        // a smaller team than asked leaves the other entries at +inf
        limit[t] = range_limit(static_cast<std::uint32_t>(n * t / nt), static_cast<std::uint32_t>(n * (t + 1) / nt));
    }
    double dt_min = std::numeric_limits<double>::infinity();
    for (const double l : limit) dt_min = std::min(dt_min, l);
    dt_critical_ = std::isfinite(dt_min) ? dt_min : 1.0;
    dt_ = settings_.timestep ? *settings_.timestep : settings_.timestep_safety * dt_critical_;
}

std::size_t World::install_bonds(double gap_max, std::uint64_t seed) {
    if (need_rebuild_) rebuild();
    if (gap_max >= margin_)
        throw InputError("/bond_gap", "installation gap " + std::to_string(gap_max) +
                                          " m must be below the contact margin " +
                                          std::to_string(margin_) + " m");
    std::mt19937_64 rng(seed);
    const BondDef& bd = settings_.model.bond;
    std::size_t installed = 0;
    auto qualifies = [&](std::size_t c) {
        const auto i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
        const double gap = separation(i, j).norm() - bodies_.radius[i] - bodies_.radius[j];
        return gap <= gap_max && !contacts_.bonded(c);
    };
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
        if (!qualifies(c)) continue;
        bond_contact(contacts_, c, bd, bodies_.radius, rng);
        ++installed;
    }
    compute_timestep();
    return installed;
}

bool World::install_bond(std::uint32_t i, std::uint32_t j, std::uint64_t seed) {
    if (i == j) return false;
    if (need_rebuild_) rebuild();
    if (i > j) std::swap(i, j);
    const std::uint64_t key = pair_key(i, j);
    auto it = std::lower_bound(contacts_.key.begin(), contacts_.key.end(), key);
    const auto c = static_cast<std::size_t>(it - contacts_.key.begin());
    if (it == contacts_.key.end() || *it != key) {
        contacts_.insert_entry(c);
        contacts_.init_entry(c, key, mix_ball_ball(settings_.model, bodies_.radius[i], bodies_.radius[j],
                                                   inertial_mass(i), inertial_mass(j)));
    }
    std::mt19937_64 rng(seed ^ key);
    const BondDef& bd = settings_.model.bond;
    bond_contact(contacts_, c, bd, bodies_.radius, rng);
    owner_split_.clear();  // the contact list changed
    compute_timestep();
    return true;
}

void World::set_model(const ContactModelDef& model) {
    settings_.model = model;
    contacts_.model = ModelConstants::of(model);
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
        const auto i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
        const ContactConfig old = contacts_.config(c, bodies_.radius);
        ContactState st = contacts_.state(c);
        ContactConfig cfg =
            mix_ball_ball(model, bodies_.radius[i], bodies_.radius[j], inertial_mass(i), inertial_mass(j));
        if (st.bond == BondState::bonded) {
            const ContactState keep = st;
            demcal::install_bond(model.bond, bodies_.radius[i], bodies_.radius[j], old.pb_ten, old.pb_coh, cfg, st);
            st = keep;
        }
        contacts_.set(c, cfg, st);
    }
    compute_timestep();
}

// ---------------------------------------------------------------------------------------------
// the step

void World::step(const RunContext& ctx) {
    search_threads_ = ctx.threads;
    if (need_rebuild_) rebuild();
    if (!e_initial_set_) {
        e_initial_ = energy().balance();
        e_initial_set_ = true;
    }
    integrate(ctx.threads);
    detect();
    contact_forces(ctx.threads);
    boundary_forces();
    switch_corrections();
    constraint_work();
    damping(ctx.threads);
    measure(ctx);
}

void World::run(std::uint64_t n, const RunContext& ctx) {
    for (std::uint64_t k = 0; k < n; ++k) {
        if ((k & 255u) == 0 && ctx.cancelled()) throw Cancelled();
        step(ctx);
    }
}

void World::integrate(int threads) {
    Bodies& b = bodies_;
    const double dt = dt_;
    const double t_half = time_ + 0.5 * dt;
    for (const auto& d : velocity_drivers_) {
        const double v = d.fn.value(t_half);
        for (auto i : d.bodies) (d.dof == dof_x ? b.vx[i] : b.vy[i]) = v;
    }
    for (auto& w : walls_) {
        if (w.servo) {
            const double measured = w.stress_along(w.servo_axis);
            const double speed = std::clamp(w.servo_gain * (w.servo_target - measured),
                                            -w.servo_max_speed, w.servo_max_speed);
            w.velocity = w.servo_axis * speed;
        }
        const Vec2 dx = w.velocity * dt;
        w.p0 += dx;
        w.p1 += dx;
        w.displacement += dx;
    }

    const std::size_t n = b.size();
    double max_d2 = 0.0;
    const bool periodic = settings_.periodic_x.has_value();
    const double lo = periodic ? settings_.periodic_x->first : 0.0;
    const double period = periodic ? settings_.periodic_x->second - settings_.periodic_x->first : 0.0;
    // Per body and independent; the max is order-free, so any thread count gives the same bits.
    // The vectorised loops (body_update.h), each thread its range.
    const bool team = body_team(threads);
    const bool idle = damping_idle_;  // the damping terms are +0 (verlet_bodies)
    auto range = [&](std::size_t i0, std::size_t i1) {
        return periodic ? verlet_bodies_periodic(b, i0, i1, dt, lo, period, idle) : verlet_bodies(b, i0, i1, dt, idle);
    };
    // (Without a team the loops run outside a parallel region: an OpenMP region with a false
    // if clause still builds a team of one, and three of them per step were 3 % of the paper UCS.)
    if (!team) {
        max_d2 = range(0, n);
    } else {
#pragma omp parallel num_threads(threads) reduction(max : max_d2)
        {
            const auto t = static_cast<std::size_t>(omp_thread()), nt = static_cast<std::size_t>(omp_team());
            max_d2 = std::max(max_d2, range(n * t / nt, n * (t + 1) / nt));
        }
    }
    max_disp_since_build_ = std::sqrt(max_d2);
    force_sums_cleared_ = true;
    double wall_step = 0.0;
    for (const auto& w : walls_) wall_step = std::max(wall_step, w.velocity.norm() * dt);
    wall_disp_since_build_ += wall_step;
    time_ += dt;
    ++steps_;
}

void World::detect() {
    const double d = max_disp_since_build_;
    if (2.0 * d >= margin_ || d + wall_disp_since_build_ >= margin_) rebuild();
}

namespace {

// The kernel on contact c of store s with the geometry in slot k of the block: loads the
// kernel's views, runs it, writes the state back and adds the energy it dissipated to `e`.
// Returns the resultant. The bond's geometry is derived in the block (contact_store.h).
inline ContactResultant advance_contact(ContactStore& s, std::size_t c, const GeometryBlock& geo, std::size_t k,
                                        const ContactKinematics& kin, StepEnergy& e) {
    const ModelConstants& model = s.model;
    HotConfig cfg{s.kn[c], s.ks[c], s.cn[c], s.cs[c], model.fric, model.dp_mode, model.lin_mode};
    HotState st{s.fn[c], s.fs[c], s.fdn[c], s.fds[c], 0.0, 0.0, s.bond[c], s.slipping[c] != 0, s.touching[c] != 0};
    const bool bonded = s.bond[c] == BondState::bonded;
    if (bonded) {
        cfg.pb_kn_area = geo.pb_kn_area[k];
        cfg.pb_ks_area = geo.pb_ks_area[k];
        cfg.pb_kn_inertia = geo.pb_kn_inertia[k];
        cfg.pb_radius = geo.pb_radius[k];
        cfg.pb_area = 2.0 * geo.pb_radius[k];  // exact, as bond_geometry's
        cfg.pb_inertia = geo.pb_inertia[k];
        cfg.pb_ten = s.pb_ten[c];
        cfg.pb_coh = s.pb_coh[c];
        cfg.pb_tan_fa = model.pb_tan_fa;
        cfg.pb_mcf = model.pb_mcf;
        st.pb_fn = s.pb_fn[c];
        st.pb_fs = s.pb_fs[c];
        st.pb_m = s.pb_m[c];
    }
    const ContactResultant r = kernel::update_contact(cfg, st, kin);
    s.fn[c] = st.fn;
    s.fs[c] = st.fs;
    s.fdn[c] = st.fdn;
    s.fds[c] = st.fds;
    e.dashpot += st.e_dashpot;
    e.slip += st.e_slip;
    s.bond[c] = st.bond;
    s.slipping[c] = st.slipping ? 1 : 0;
    s.touching[c] = st.touching ? 1 : 0;
    if (bonded) {
        s.pb_fn[c] = st.pb_fn;
        s.pb_fs[c] = st.pb_fs;
        s.pb_m[c] = st.pb_m;
        if (r.broke) e.bond_break += st.e_break;
    }
    return r;
}

// Whether one of n contacts holds an intact bond (a loop the compiler vectorises).
inline bool any_intact_bond(const BondState* bond, std::size_t n) {
    unsigned any = 0;
    for (std::size_t k = 0; k < n; ++k) any |= bond[k] == BondState::bonded ? 1u : 0u;
    return any != 0;
}

// Contacts per block of the force stage: the geometry of a block (pair_geometry.h, 184 B per
// contact) stays in L1 between the passes.
constexpr std::size_t force_block = GeometryBlock::capacity;

}  // namespace

void World::contact_forces(int threads) {
    // Passes per block of contacts. The geometry (two square roots, three divisions, a fourth
    // for a bond, the contact point's velocities) runs vectorised over the block (pair_geometry.h),
    // then the force law of the contacts in steady state, vectorised too (block_forces.h), then
    // contact by contact the scalar kernel for the rest (switching, breaking), then the sums of
    // every slot's force in contact order; the arithmetic of each contact is the one of a single
    // scalar pass, in the same order, so the result is bit-identical.
    //
    // Sums per body (design note). Each contact adds its force to its two bodies as soon as it
    // is computed, contact by contact: so a body's sum is the fold of its contacts' terms in
    // contact order from +0, whatever the thread count. Thread t owns a contiguous range of
    // blocks; a body's owner is the first thread whose range touches it, and it adds its terms
    // to the sum directly (they come first in contact order); the other threads that touch it
    // (a seam body) append theirs to their lists, which are added after the loop in thread order,
    // which is contact order. (When all of a seam body's terms went to the lists, a specimen
    // numbered in placement order, where most bodies are seam bodies, ran its force stage slower
    // on 2 threads than on one: 59 against 49 us per stage for the paper's UCS, 34 us after, both
    // with a short OpenMP spin.) A contact that carries no force adds nothing: a sum that starts
    // at +0 is never -0, so a +-0 term would not change it. (The former
    // per-contact slots and the CSR gather over them cost 36 B per contact, written and read
    // back every step.)
    const std::size_t n_blocks = (contacts_.size() + force_block - 1) / force_block;
    const bool eligible = threads > 1 && contacts_.size() >= parallel_min;
    const bool one_thread = eligible && team_probe_wants_one_thread();
    const bool parallel = eligible && !one_thread;
    const int team_asked = parallel ? threads : 1;
    const auto t_stage = std::chrono::steady_clock::now();
    prepare_force_stage(team_asked, n_blocks);
    // One parallel region for all of it: on small models the threads' start and join, not the
    // work, was a quarter of the step. Without a team, no region (World::integrate says why).
    if (!parallel) {
        force_blocks(0, n_blocks, 0, false);
    } else {
#pragma omp parallel num_threads(threads)
        {
            // A team smaller than asked (a runtime thread limit) has no owner table: its first
            // thread does all the work, as one thread would.
            const bool full_team = omp_team() == team_asked;
            const auto me = static_cast<std::size_t>(omp_thread());
            if (full_team || me == 0) {
                const auto t_start = std::chrono::steady_clock::now();
                if (full_team && team_asked > 1) force_blocks(split_[me], split_[me + 1], me, true);
                else force_blocks(0, n_blocks, me, false);
                scratch_[me].busy_s =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
            }
        }  // omp parallel
    }
    if (team_asked > 1) balance_force_split(team_asked);
    join_force_stage();
    // After a change that stored a dashpot coefficient or force (set_model, a loaded specimen,
    // a new contact): a model without dashpots has just written +-0 to every dashpot force, and
    // the next stages may leave them out.
    if (contacts_.dashpot_rescan_due()) contacts_.rescan_dashpots();
    if (eligible)
        team_probe_record(one_thread, std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stage).count());
}

// The team of the force stage (issue 12: threads on a busy machine). A body's force sum is the
// same bits on any team (above), so the stage may change its team from step to step. When another
// program holds a core, the team's threads wait at the join for the one that lost its core, and
// 2 threads ran the 10 k lattice up to 1.3x slower than 1 (bench_engine, other core busy). So the
// stage probes: a window of stages on the team, as many on one thread, both timed, then
// settled_factor times as many on whichever was faster, and again. A window lasts until its timed
// stages took probe_time (several of the OS's time slices, so that a descheduled thread shows),
// at most probe_stages; the first stage of each window is not timed (the switch's one-time costs:
// the threads' wake-up, the owner table). On an idle machine the probe costs its one-thread
// window: about 1 / settled_factor of the team's gain, also in a short run of a large model
// (1 M disks: windows of one timed stage).
namespace {
constexpr double probe_time = 0.02;  // [s]
constexpr int probe_stages = 32;
constexpr std::uint64_t settled_factor = 30;
}  // namespace

bool World::body_team(int threads) const {
    return threads > 1 && bodies_.size() >= parallel_min_bodies && contacts_.size() >= parallel_min &&
           !team_probe_wants_one_thread();
}

bool World::team_probe_wants_one_thread() const {
    using Phase = TeamProbe::Phase;
    return team_probe_.phase == Phase::one_window ||
           (team_probe_.phase == Phase::settled && team_probe_.one_faster);
}

void World::team_probe_record(bool one_thread, double wall_s) {
    using Phase = TeamProbe::Phase;
    TeamProbe& p = team_probe_;
    if (one_thread) ++p.on_one;
    switch (p.phase) {
        case Phase::team_window:
            if (p.seen++ > 0) {
                p.wall_team += wall_s;
                ++p.timed;
            }
            if (p.timed >= probe_stages || (p.timed > 0 && p.wall_team >= probe_time)) {
                p.window = p.timed;
                p.phase = Phase::one_window;
                p.seen = p.timed = 0;
            }
            break;
        case Phase::one_window:
            if (p.seen++ > 0) {
                p.wall_one += wall_s;
                ++p.timed;
            }
            if (p.timed >= p.window) {
                p.one_faster = p.wall_one < p.wall_team;
                p.phase = Phase::settled;
                p.settled_left = settled_factor * 2 * static_cast<std::uint64_t>(p.window + 1);
                p.wall_team = p.wall_one = 0.0;
                p.seen = p.timed = 0;
            }
            break;
        case Phase::settled:
            if (--p.settled_left == 0) p.phase = Phase::team_window;
            break;
    }
}

void World::prepare_force_stage(int team_asked, std::size_t n_blocks) {
    const auto team = static_cast<std::size_t>(team_asked);
    if (scratch_.size() < team) scratch_.resize(team);
    for (ForceScratch& s : scratch_) {
        s.switched.clear();
        s.shared.clear();
        s.broke = 0;
        s.busy_s = 0.0;
    }
    // The sums start at +0: integrate() left them so, each thread its range, in the step; any
    // other force evaluation (at rest, no step before it) clears them here (serial: a memset,
    // cheaper than a barrier). The owners are built for the team asked for, before the region,
    // so that the loop starts without a barrier.
    if (!force_sums_cleared_) {
        std::fill(bodies_.fx.begin(), bodies_.fx.end(), 0.0);
        std::fill(bodies_.fy.begin(), bodies_.fy.end(), 0.0);
        std::fill(bodies_.torque.begin(), bodies_.torque.end(), 0.0);
    }
    force_sums_cleared_ = false;
    block_energy_.resize(n_blocks);  // each block sets its own
    if (team_asked > 1) {
        block_split(team_asked, n_blocks, split_);
        if (split_ != owner_split_ || force_owner_.size() != bodies_.size()) build_force_owners(split_);
    } else {
        split_.assign({0, n_blocks});
    }
}

void World::force_blocks(std::size_t blk0, std::size_t blk1, std::size_t me, bool owned) {
    // Blocks [blk0, blk1) on thread `me`. owned: the bodies this thread does not own (the owner
    // table) get their terms on the thread's seam list; otherwise every body is this thread's.
    // a - b is added as a + (-b): the same bits.
    const Bodies& b = bodies_;
    Bodies& sums = bodies_;
    const double dt = dt_;
    const std::size_t nc = contacts_.size();
    ContactStore& store = contacts_;
    const std::uint64_t* keys = store.key.data();
    const ModelConstants model = store.model;
    const BondStiffness bond_stiffness{model.pb_rmul, model.pb_emod, model.pb_kratio};
    const BlockModel block_model{model.fric, model.pb_tan_fa, model.pb_mcf, model.dp_mode, model.lin_mode};
    const bool periodic = settings_.periodic_x.has_value();
    const double period = periodic ? settings_.periodic_x->second - settings_.periodic_x->first : 0.0;
    // Without dashpots (beta_n = beta_s = 0: genesis, the static tests) the force law leaves them
    // out: the same forces, and the dashpot energy as it was.
    const bool dashpots = !store.dashpot_free();
    ForceScratch& mine = scratch_[me];
    const std::uint16_t* owner = force_owner_.data();
    auto add = [&](std::uint32_t body, double fx, double fy, double tq) {
        if (!owned || owner[body] == me) {
            sums.fx[body] += fx;
            sums.fy[body] += fy;
            sums.torque[body] += tq;
        } else {
            mine.shared.push_back({body, fx, fy, tq});
        }
    };
    GeometryBlock geo;
    ForceBlock law;
    for (std::size_t blk = blk0; blk < blk1; ++blk) {
        const std::size_t c0 = blk * force_block, c1 = std::min(nc, c0 + force_block);
        // A block without an intact bond (every block of an unbonded packing) skips the bond's
        // geometry and force law and their arrays: its slots' results are the same bits.
        const bool bonds = any_intact_bond(store.bond.data() + c0, c1 - c0);
        gather_block_geometry(b, keys, c0, c1 - c0, periodic, period, dt, at_rest_, bond_stiffness, bonds, geo);
        block_forces(geo, ContactArrays::of(store, c0), law, c1 - c0, dt, block_model, bonds, dashpots);
        // The slots the vectorised pass left (ForceBlock::scalar), contact by contact: the kernel
        // and the switching records; their force, torques and energy go to the block's arrays,
        // as the steady slots' did. An open one that stays open is marked open.
        double bond_break = 0.0;
        for (std::size_t c = c0; c < c1; ++c) {
            const std::size_t k = c - c0;
            if (law.pass[k] != ForceBlock::scalar) continue;
            if (geo.gap[k] > 0.0 && store.bond[c] != BondState::bonded && store.touching[c] == 0) {
                store.fn[c] = store.fs[c] = store.fdn[c] = store.fds[c] = 0.0;
                store.slipping[c] = 0;
                law.pass[k] = ForceBlock::open;
                continue;
            }
            const bool was_touching = store.touching[c] != 0;
            const double fn_old = store.fn[c];
            const ContactKinematics kin{geo.gap[k], geo.d_dn[k], geo.d_ds[k], geo.d_theta[k], dt};
            StepEnergy slot_energy;
            const ContactResultant r = advance_contact(store, c, geo, k, kin, slot_energy);
            const bool switched = (store.touching[c] != 0) != was_touching;
            const Vec2 n{geo.nx[k], geo.ny[k]};
            if ((switched || store.carried[c] != 0.0f) && !at_rest_ && store.kn[c] > 0.0)
                record_switch(c, switched, fn_old, n, kin.d_dn, mine.switched);
            const Vec2 tangent = n.perp();
            const Vec2 r1{geo.r1x[k], geo.r1y[k]};
            const Vec2 r2 = r1 - Vec2{geo.dx[k], geo.dy[k]};  // x_c - x_j
            const Vec2 f2 = n * r.fn + tangent * r.fs;
            law.fx[k] = f2.x;
            law.fy[k] = f2.y;
            law.ti[k] = -r1.cross(f2) - r.moment;
            law.tj[k] = r2.cross(f2) + r.moment;
            // 0 + x is x but for x = -0, and the block's sums below start at +0 and cannot
            // become -0: adding the slot's terms through this local gives the same bits
            law.de_dashpot[k] = slot_energy.dashpot;
            law.de_slip[k] = slot_energy.slip;
            bond_break += slot_energy.bond_break;
            if (r.broke) ++mine.broke;
        }
        // The sums, in contact order, in a loop without calls on one thread (x86-64 has no
        // callee-saved vector registers: with the kernel's calls in this loop, the block's
        // energy went through the stack at every slot, 8 % of the loop). A local, not
        // block_energy_[blk]: the sums' stores might alias that (10 k lattice: 17 % slower).
        StepEnergy energy;
        energy.bond_break = bond_break;
        auto sum_block = [&](auto seams) {
            for (std::size_t c = c0; c < c1; ++c) {
                const std::size_t k = c - c0;
                if (law.pass[k] == ForceBlock::open) continue;  // no force, dissipates nothing
                energy.dashpot += law.de_dashpot[k];
                energy.slip += law.de_slip[k];
                const std::uint32_t i = key_first(keys[c]), j = key_second(keys[c]);
                if constexpr (decltype(seams)::value) {
                    add(i, -law.fx[k], -law.fy[k], law.ti[k]);
                    add(j, law.fx[k], law.fy[k], law.tj[k]);
                } else {
                    sums.fx[i] += -law.fx[k];
                    sums.fy[i] += -law.fy[k];
                    sums.torque[i] += law.ti[k];
                    sums.fx[j] += law.fx[k];
                    sums.fy[j] += law.fy[k];
                    sums.torque[j] += law.tj[k];
                }
            }
        };
        if (owned)
            sum_block(std::true_type{});
        else
            sum_block(std::false_type{});
        block_energy_[blk] = energy;
    }
}

void World::join_force_stage() {
    // the blocks' energies in block order = contact order, whatever the team (contact_store.h)
    StepEnergy step;
    for (const StepEnergy& e : block_energy_) {
        step.dashpot += e.dashpot;
        step.slip += e.slip;
        step.bond_break += e.bond_break;
    }
    contacts_.dissipated.add(step);
    // the seams, and the switched contacts, joined in thread order = contact order
    switched_.clear();
    n_seam_terms_ = 0;
    for (const ForceScratch& s : scratch_) {
        n_seam_terms_ += s.shared.size();
        for (const SharedForce& e : s.shared) {
            bodies_.fx[e.body] += e.fx;
            bodies_.fy[e.body] += e.fy;
            bodies_.torque[e.body] += e.torque;
        }
        switched_.insert(switched_.end(), s.switched.begin(), s.switched.end());
        if (s.broke > 0) bonds_broke_ = true;
    }
    n_switched_ = switched_.size();
}

void World::block_split(int team, std::size_t n_blocks, std::vector<std::size_t>& split) {
    const auto t_count = static_cast<std::size_t>(team);
    if (force_share_.size() != t_count) force_share_.assign(t_count, 1.0 / static_cast<double>(team));
    split.assign(t_count + 1, 0);
    double cum = 0.0;
    for (std::size_t t = 1; t < t_count; ++t) {
        cum += force_share_[t - 1];
        split[t] = std::min(n_blocks, static_cast<std::size_t>(std::llround(cum * static_cast<double>(n_blocks))));
        split[t] = std::max(split[t], split[t - 1]);
    }
    split[t_count] = n_blocks;
}

void World::balance_force_split(int team) {
    // Load balance for a shared machine (issue 12: 2 threads with the other core busy). A thread
    // whose core is shared with another program finishes its range late and the other waits at
    // the join; every balance_interval steps the shares are set in proportion to each thread's
    // measured rate (blocks per second of its loop). Where the split lies changes which bodies
    // are seam bodies, never the order of any body's sum: the result is the same bits.
    constexpr int balance_interval = 64;
    const auto t_count = static_cast<std::size_t>(team);
    if (balance_busy_.size() != t_count) balance_busy_.assign(t_count, 0.0);
    for (std::size_t t = 0; t < t_count; ++t) balance_busy_[t] += scratch_[t].busy_s;
    if (++balance_steps_ < balance_interval) return;
    balance_steps_ = 0;
    std::vector<double>& rate = balance_rate_;  // a member: no allocation in the step loop
    rate.assign(t_count, 0.0);
    double total = 0.0;
    for (std::size_t t = 0; t < t_count; ++t) {
        const double blocks = static_cast<double>(split_[t + 1] - split_[t]);
        rate[t] = balance_busy_[t] > 0.0 && blocks > 0.0 ? blocks / balance_busy_[t] : 0.0;
        total += rate[t];
    }
    std::fill(balance_busy_.begin(), balance_busy_.end(), 0.0);
    if (!(total > 0.0) || std::find(rate.begin(), rate.end(), 0.0) != rate.end()) return;
    // Half of the way to the measured balance (a core's share of a busy machine jitters), and no
    // thread below a tenth of the even share, so that its rate can still be measured.
    const double floor = 0.1 / static_cast<double>(team);
    double sum = 0.0;
    for (std::size_t t = 0; t < t_count; ++t) {
        force_share_[t] = std::max(floor, 0.5 * force_share_[t] + 0.5 * rate[t] / total);
        sum += force_share_[t];
    }
    for (double& f : force_share_) f /= sum;
}

void World::build_force_owners(const std::vector<std::size_t>& split) {
    // Thread t's contacts are blocks [split[t], split[t+1]). A body's owner is the first range
    // that touches it; one touched from two ranges is a seam body.
    constexpr std::uint16_t none = 0xffff;
    force_owner_.assign(bodies_.size(), none);
    const std::size_t nc = contacts_.size();
    for (std::size_t t = 0; t + 1 < split.size(); ++t) {
        const std::size_t c0 = split[t] * force_block, c1 = std::min(nc, split[t + 1] * force_block);
        for (std::size_t c = c0; c < c1; ++c) {
            for (const std::uint32_t body : {key_first(contacts_.key[c]), key_second(contacts_.key[c])}) {
                std::uint16_t& o = force_owner_[body];
                if (o == none) o = static_cast<std::uint16_t>(t);
            }
        }
    }
    owner_split_ = split;
}

void World::record_switch(std::size_t c, bool switched, double fn_old, Vec2 n, double d_dn,
                          std::vector<Switched>& out) {
    // The linear spring switched within this step: record its energy defect (stored change minus
    // work, which the trapezoid leaves when the stiffness jumps inside the step), plus any defect
    // carried from an earlier step, for switch_corrections(). Called from the parallel force loop.
    const Bodies& b = bodies_;
    ContactStore& s = contacts_;
    double defect = s.carried[c];
    s.carried[c] = 0.0f;
    if (switched) s.carry_age[c] = 0;
    if (switched) defect += 0.5 * (s.fn[c] * s.fn[c] - fn_old * fn_old) / s.kn[c] - 0.5 * (fn_old + s.fn[c]) * d_dn;
    const std::uint32_t i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
    const double d_central = -dt_ * ((b.vx[j] - b.vx[i]) * n.x + (b.vy[j] - b.vy[i]) * n.y);
    // What switch_corrections' sweeps need that the positions fix: computed here, in the parallel
    // loop, once (it was recomputed four times per contact in the serial corrections).
    const Vec2 d = separation(i, j);
    const Vec2 nc = d * (1.0 / d.norm());
    double w = 0.0;
    for (const std::uint32_t q : {i, j})
        w += b.inv_mass[q] * (((b.fixed[q] & dof_x) ? 0.0 : nc.x * nc.x) + ((b.fixed[q] & dof_y) ? 0.0 : nc.y * nc.y));
    out.push_back({static_cast<std::uint32_t>(c), i, j, defect, d_central, 0.0, nc, dt_ * dt_ * w});
}

void World::switch_corrections() {
    // Energy-consistent switching of the linear spring (physics notes in README, "Switching").
    // In the leapfrog energy (energy()) every force F^n works over the centred displacement
    // (x^{n+1} - x^{n-1}) / 2, so a linear spring is energy-exact, but one whose stiffness jumps
    // within a step (the contact closed or opened) leaves a defect K = stored change - trapezoid
    // work, of either sign, O(k_n (v dt)^2). It is cancelled by a one-step central force e along
    // n: e works over this step's and the next step's normal displacement, -e/2 (s1 + s2), and s2
    // is fixed now by this step's forces, so e solves e/2 (s1 + s2(0) - mu e) = K with
    // mu = dt^2 (1/m_i + 1/m_j) along n (a quadratic; the root that tends to 2K/(s1 + s2)).
    // Corrections on bodies they share see each other through s2: a few Gauss-Seidel sweeps
    // settle them. A contact that reverses within the next step (s1 + s2 small against s1)
    // carries its defect to the next step, for at most max_carry_steps steps. The order is the
    // contact order, so the result does not depend on the thread count.
    e_switch_pending_ = 0.0;
    if (n_switched_ == 0) return;
    const auto by_contact = [](const Switched& a, const Switched& b) { return a.contact < b.contact; };
    const auto first = switched_.begin(), last = first + static_cast<long>(n_switched_);
    // contact order by construction (ForceScratch); the check costs one pass over a few hundred
    if (!std::is_sorted(first, last, by_contact)) std::sort(first, last, by_contact);
    Bodies& b = bodies_;
    const double dt = dt_;
    // s2 (without this correction's own e) for switched contact k
    auto predict = [&](const Switched& sw) {
        double vn = 0.0;
        for (const auto& [q, sign] : {std::pair{sw.i, -1.0}, std::pair{sw.j, 1.0}}) {
            const bool fx = b.fixed[q] & dof_x, fy = b.fixed[q] & dof_y;
            const double vx = fx ? b.vx[q] : b.vx[q] + dt * b.fx[q] * b.inv_mass[q];
            const double vy = fy ? b.vy[q] : b.vy[q] + dt * b.fy[q] * b.inv_mass[q];
            vn += sign * (vx * sw.n.x + vy * sw.n.y);
        }
        return -dt * vn + sw.mu * sw.e;  // the own e pushes apart: remove it
    };
    auto apply = [&](const Switched& sw, double de) {
        b.fx[sw.j] += de * sw.n.x;
        b.fy[sw.j] += de * sw.n.y;
        b.fx[sw.i] -= de * sw.n.x;
        b.fy[sw.i] -= de * sw.n.y;
    };
    for (std::size_t k = 0; k < n_switched_; ++k) switched_[k].e = 0.0;
    for (int sweep = 0; sweep < 3; ++sweep) {
        for (std::size_t k = 0; k < n_switched_; ++k) {
            Switched& sw = switched_[k];
            const double s2 = predict(sw);
            const double sum = sw.d_central + s2;
            const double disc = sum * sum - 8.0 * sw.mu * sw.defect;
            double e = 0.0;
            if (sum * sw.d_central > 0.0 && std::abs(sum) >= 0.5 * std::abs(sw.d_central) && disc >= 0.0)
                e = 4.0 * sw.defect / (sum + std::copysign(std::sqrt(disc), sum));
            apply(sw, e - sw.e);
            sw.e = e;
        }
    }
    for (std::size_t k = 0; k < n_switched_; ++k) {
        const Switched& sw = switched_[k];
        double left = sw.defect;
        if (sw.e != 0.0) {
            // e's work over the next step is fixed now: the ledger books it at once
            const double s2 = predict(sw) - sw.mu * sw.e;
            e_switch_pending_ -= 0.5 * sw.e * s2;
            left = sw.defect - 0.5 * sw.e * (sw.d_central + s2);
        }
        // What the sweeps left is carried, for at most max_carry_steps corrections after the
        // switch. A defect still there by then sits on a contact at rest or rattling at round-off
        // (its motion reverses every step, so the quadratic has no usable root): retrying it on
        // every step cost a third of a settled specimen's run (half of its contacts were in this
        // list for good) and cancelled almost nothing. It is given up and stays in the ledger's
        // balance as numerical error, as it did while it was carried.
        std::uint8_t& age = contacts_.carry_age[sw.contact];
        float& carried = contacts_.carried[sw.contact];
        if (left != 0.0 && ++age >= max_carry_steps) {
            e_given_up_ += left;
            ++n_given_up_;
            carried = 0.0f;
        } else {
            carried = static_cast<float>(left);
        }
    }
}

void World::boundary_forces() {
    Bodies& b = bodies_;
    const double dt = dt_;
    for (auto& w : walls_) {
        w.force_prev = w.force;
        w.force = {};
    }
    for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
        const std::uint32_t i = key_first(wall_contacts_.key[c]), wi = key_second(wall_contacts_.key[c]);
        Wall& w = walls_[wi];
        ContactState& st = wall_contacts_.state[c];
        const Vec2 p{b.x[i], b.y[i]};
        const Vec2 d = closest_on_segment(p, w.p0, w.p1) - p;  // from the ball to the wall
        // An open candidate beyond its radius by a relative 1e-9 (far more than the rounding of
        // either side) is open by the exact test too: skip the hypot (as rebuild's prefilter).
        const double reach = b.radius[i] * (1.0 + 1e-9);
        const bool surely_open = !st.touching && d.x * d.x + d.y * d.y > reach * reach;
        const double dist = surely_open ? 0.0 : d.norm();
        const double gap = dist - b.radius[i];
        if (surely_open || (gap > 0.0 && !st.touching)) {
            st.fn = st.fs = st.fdn = st.fds = 0.0;
            st.slipping = false;
            continue;
        }
        const Vec2 n = dist > 0.0 ? d * (1.0 / dist) : Vec2{1.0, 0.0};
        const Vec2 t = n.perp();
        const Vec2 r1 = n * (b.radius[i] + 0.5 * gap);
        const Vec2 v1{b.vx[i] - b.omega[i] * r1.y, b.vy[i] + b.omega[i] * r1.x};
        const Vec2 vrel = w.velocity - v1;
        ContactKinematics kin;
        kin.gap = gap;
        if (!at_rest_) {
            kin.d_dn = -vrel.dot(n) * dt;
            kin.d_ds = vrel.dot(t) * dt;
            kin.d_theta = -b.omega[i] * dt;
        }
        kin.dt = dt;
        const ContactResultant r = kernel::update_contact(wall_contacts_.config[c], st, kin);
        const Vec2 f_wall = n * r.fn + t * r.fs;  // on the wall (piece 2)
        b.fx[i] -= f_wall.x;
        b.fy[i] -= f_wall.y;
        b.torque[i] += -r1.cross(f_wall);
        w.force += f_wall;
    }
    if (at_rest_) {
        for (std::size_t m = 0; m < constrained_.size(); ++m) {
            constrained_fx_prev_[m] = b.fx[constrained_[m]];
            constrained_fy_prev_[m] = b.fy[constrained_[m]];
            constrained_t_prev_[m] = b.torque[constrained_[m]];
        }
        return;
    }
    // Work done on the disks by the walls: the disks feel -force; trapezoid over the step.
    for (const auto& w : walls_)
        e_boundary_work_ -= 0.5 * (w.force_prev + w.force).dot(w.velocity * dt);

    for (std::size_t m = 0; m < absorbers_.size(); ++m) {
        const Absorber& a = absorbers_[m];
        const std::uint32_t i = a.body;
        const Vec2 v{b.vx[i], b.vy[i]};
        const Vec2 t = a.normal.perp();
        const double vn = v.dot(a.normal), vt = v.dot(t);
        const Vec2 f = a.normal * (-a.cn * vn) + t * (-a.cs * vt);
        b.fx[i] += f.x;
        b.fy[i] += f.y;
        // trapezoid over the step's displacement, as for the walls and drivers
        e_absorbed_ -= 0.5 * ((absorber_prev_[2 * m] + f.x) * v.x + (absorber_prev_[2 * m + 1] + f.y) * v.y) * dt;
        absorber_prev_[2 * m] = f.x;
        absorber_prev_[2 * m + 1] = f.y;
    }

    std::size_t k = 0;
    for (const auto& d : force_drivers_) {
        const double value = d.fn.value(time_);
        for (std::size_t m = 0; m < d.bodies.size(); ++m, ++k) {
            const std::uint32_t i = d.bodies[m];
            const Vec2 f = d.direction * (d.scale[m] * value);
            b.fx[i] += f.x;
            b.fy[i] += f.y;
            // trapezoid over the step's displacement, as for the walls
            e_boundary_work_ += 0.5 * ((force_driver_prev_[2 * k] + f.x) * b.vx[i] +
                                       (force_driver_prev_[2 * k + 1] + f.y) * b.vy[i]) * dt;
            force_driver_prev_[2 * k] = f.x;
            force_driver_prev_[2 * k + 1] = f.y;
        }
    }

}

void World::constraint_work() {
    // Constrained (prescribed) DOFs: their kinetic energy is not in the ledger; the work they
    // do on the rest is minus the work the rest does on them.
    Bodies& b = bodies_;
    const double dt = dt_;
    for (std::size_t m = 0; m < constrained_.size(); ++m) {
        const std::uint32_t i = constrained_[m];
        if (b.fixed[i] & dof_x) e_boundary_work_ -= 0.5 * (constrained_fx_prev_[m] + b.fx[i]) * b.vx[i] * dt;
        if (b.fixed[i] & dof_y) e_boundary_work_ -= 0.5 * (constrained_fy_prev_[m] + b.fy[i]) * b.vy[i] * dt;
        if (b.fixed[i] & dof_rot)
            e_boundary_work_ -= 0.5 * (constrained_t_prev_[m] + b.torque[i]) * b.omega[i] * dt;
        constrained_fx_prev_[m] = b.fx[i];
        constrained_fy_prev_[m] = b.fy[i];
        constrained_t_prev_[m] = b.torque[i];
    }
}

void World::damping(int threads) {
    // Per body and independent (body_update.h), each thread its range: any team, the same bits.
    Bodies& b = bodies_;
    const std::size_t n = b.size();
    const double dt = dt_;
    // Without local damping (scene (a) of bench_engine, the wave's pulse) the stage writes +0 to
    // every damping term and leaves e_local as it was; once it has done so, a stage while every
    // alpha is still 0 would change nothing, so it is left out (3 % of scene (a)'s step), and the
    // next Verlet stage adds +0.0 without loading the terms. The scan stops at the first damped
    // body, and sees an alpha written through any reference. bodies() (writable) resets the flag,
    // so a damping term written through it is used and cleared as before; the scenes write only +0
    // to the terms (the wave's settling), which keeps what the flag assumes.
    const bool undamped =
        std::find_if(b.local_damping.begin(), b.local_damping.end(), [](double a) { return a != 0.0; }) ==
        b.local_damping.end();
    if (undamped && damping_idle_) return;
    damping_idle_ = undamped;
    if (!body_team(threads)) {
        damp_bodies(b, 0, n, dt);  // outside a region (World::integrate says why)
        return;
    }
#pragma omp parallel num_threads(threads)
    {
        const auto t = static_cast<std::size_t>(omp_thread()), nt = static_cast<std::size_t>(omp_team());
        damp_bodies(b, n * t / nt, n * (t + 1) / nt, dt);
    }
}

void World::measure(const RunContext& ctx) {
    if (bonds_broke_) {
        // The stiffness dropped: the timestep may grow (physics.md §1.3).
        compute_timestep();
        bonds_broke_ = false;
    }
    if (settings_.guard_interval <= 0 || steps_ % static_cast<std::uint64_t>(settings_.guard_interval) != 0)
        return;
    const Bodies& b = bodies_;
    double sum = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) sum += b.x[i] + b.y[i] + b.vx[i] + b.vy[i] + b.omega[i];
    const EnergyLedger e = energy();
    std::ostringstream why;
    const std::string where = (stage_ ? "in stage '" + std::string(stage_) + "'" : std::string("during the run")) +
                              " at step " + std::to_string(steps_ - stage_start_) +
                              (stage_ ? " of the stage (world step " + std::to_string(steps_) + ")" : std::string());
    if (!std::isfinite(sum) || !std::isfinite(e.balance())) {
        why << "non-finite positions, velocities or energies " << where;
    } else {
        // An unstable explicit step creates energy from nothing: the ledger stops closing.
        const double scale = e.stored() + e.dissipated() + std::abs(e.boundary_work) + std::abs(e_initial_);
        const double residual = std::abs(e.balance() - e_initial_);
        if (scale > 0.0 && residual > 0.5 * scale && e.stored() > 2.0 * std::abs(e_initial_))
            why << "energy blow-up " << where << " (the energy ledger no longer closes: " << residual
                << " J created out of " << scale << " J)";
    }
    if (why.tellp() > 0) {
        why << "; timestep " << dt_ << " s against a damped stability estimate of " << dt_critical_
            << " s (dp_nratio = " << settings_.model.linear.dp_nratio
            << ", dp_sratio = " << settings_.model.linear.dp_sratio << "); "
            << likely_blowup_cause(settings_.model, dt_, dt_critical_, settings_.timestep.has_value());
        throw RunError(why.str());
    }
    (void)ctx;
}

// ---------------------------------------------------------------------------------------------
// observation

Vec2 World::synced_velocity(std::uint32_t i) const {
    const Bodies& b = bodies_;
    const double h = 0.5 * dt_;
    return {(b.fixed[i] & dof_x) ? b.vx[i] : b.vx[i] + h * (b.fx[i] + b.dfx[i]) * b.inv_mass[i],
            (b.fixed[i] & dof_y) ? b.vy[i] : b.vy[i] + h * (b.fy[i] + b.dfy[i]) * b.inv_mass[i]};
}

double World::synced_omega(std::uint32_t i) const {
    const Bodies& b = bodies_;
    return (b.fixed[i] & dof_rot) ? b.omega[i]
                                  : b.omega[i] + 0.5 * dt_ * (b.torque[i] + b.dtorque[i]) * b.inv_inertia[i];
}

EnergyLedger World::energy() const {
    EnergyLedger e;
    const Bodies& b = bodies_;
    // Kinetic energy in the leapfrog's own form, 1/2 m v^{n-1/2} . v^{n+1/2} (= 1/2 m |v^n|^2 -
    // dt^2 |F^n|^2 / 8m, v^n the synchronised velocity): with it, stored energy plus the
    // trapezoid work of every other force is exactly constant for linear springs, so an undamped
    // run's total is flat from step 0 instead of carrying the O(dt^2) swing of 1/2 m |v^n|^2.
    const double dt = dt_;
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        const double ax = (b.fx[i] + b.dfx[i]) * b.inv_mass[i], ay = (b.fy[i] + b.dfy[i]) * b.inv_mass[i];
        const double aw = (b.torque[i] + b.dtorque[i]) * b.inv_inertia[i];
        if (!(b.fixed[i] & dof_x)) e.kinetic += 0.5 * b.mass[i] * b.vx[i] * (b.vx[i] + dt * ax);
        if (!(b.fixed[i] & dof_y)) e.kinetic += 0.5 * b.mass[i] * b.vy[i] * (b.vy[i] + dt * ay);
        if (!(b.fixed[i] & dof_rot)) e.kinetic += 0.5 * b.inertia[i] * b.omega[i] * (b.omega[i] + dt * aw);
        e.local_damping += b.e_local[i];
    }
    // The ball-ball contacts from the store's arrays, through the kernel's strain energies: the
    // same strain terms as e.add_contact(config(c), state(c)), without building either (the UCS takes
    // this ledger at every sample up to its peak: 2 % of the paper UCS went to building them).
    struct StrainConfig {
        double kn, ks, pb_kn_area = 0.0, pb_ks_area = 0.0, pb_kn_inertia = 0.0;
    };
    struct StrainState {
        double fn, fs;
        BondState bond;
        double pb_fn, pb_fs, pb_m;
    };
    const ContactStore& s = contacts_;
    for (std::size_t c = 0; c < s.size(); ++c) {
        StrainConfig cfg{s.kn[c], s.ks[c]};
        const StrainState st{s.fn[c], s.fs[c], s.bond[c], s.pb_fn[c], s.pb_fs[c], s.pb_m[c]};
        if (st.bond == BondState::bonded) {
            const BondGeometry g =
                s.bond_geometry(c, bodies_.radius[key_first(s.key[c])], bodies_.radius[key_second(s.key[c])]);
            cfg.pb_kn_area = g.kn_area;
            cfg.pb_ks_area = g.ks_area;
            cfg.pb_kn_inertia = g.kn_inertia;
        }
        e.strain_linear += kernel::linear_strain_energy(cfg, st);
        e.strain_bond += kernel::bond_strain_energy(cfg, st);
    }
    // what they dissipated: the store's totals (contact_store.h)
    e.dashpot += s.dissipated.dashpot.value();
    e.slip += s.dissipated.slip.value();
    e.bond_break += s.dissipated.bond_break.value();
    for (std::size_t c = 0; c < wall_contacts_.size(); ++c) e.add_contact(wall_contacts_.config[c], wall_contacts_.state[c]);
    e.strain_linear += e_switch_pending_;
    e.dashpot += e_retired_dashpot_;
    e.slip += e_retired_slip_;
    e.bond_break += e_retired_break_;
    e.absorbed = e_absorbed_;
    e.boundary_work = e_boundary_work_;
    return e;
}

std::size_t World::memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    const Bodies& b = bodies_;
    std::size_t n = 0;
    b.for_each_array([&](const auto& v) { n += bytes(v); });
    n += contacts_.memory_bytes();
    n += bytes(wall_contacts_.key) + bytes(wall_contacts_.config) + bytes(wall_contacts_.state);
    n += bytes(switched_) + bytes(constrained_) + bytes(block_energy_);
    for (const ForceScratch& s : scratch_) n += bytes(s.switched) + bytes(s.shared);
    n += bytes(candidates_) + bytes(fresh_) + bytes(force_owner_) + bytes(split_) + bytes(owner_split_);
    n += grid_.memory_bytes();
    return n;
}

BondCounts World::bond_counts() const {
    BondCounts n;
    for (const BondState b : contacts_.bond) {
        if (b == BondState::bonded) ++n.intact;
        else if (b == BondState::broken_tension) ++n.broken_tension;
        else if (b == BondState::broken_shear) ++n.broken_shear;
    }
    return n;
}

std::size_t World::contacts_touching() const {
    std::size_t n = 0;
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
        const auto i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
        if (separation(i, j).norm() - bodies_.radius[i] - bodies_.radius[j] <= 0.0) ++n;
    }
    return n;
}

std::vector<int> World::coordination() const {
    std::vector<int> z(bodies_.size(), 0);
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
        const auto i = key_first(contacts_.key[c]), j = key_second(contacts_.key[c]);
        const bool touching = separation(i, j).norm() - bodies_.radius[i] - bodies_.radius[j] <= 0.0;
        if (touching || contacts_.bonded(c)) {
            ++z[i];
            ++z[j];
        }
    }
    for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
        const auto i = key_first(wall_contacts_.key[c]);
        if (wall_contacts_.state[c].fn > 0.0) ++z[i];
    }
    return z;
}

}  // namespace demcal
