// Scene `brazilian` (SPEC §4.6): see scene_brazilian.h for the set-up, the formula and why the
// disk is carved from a square packing.
//
// Design note. run_brazilian is a list of stages like World::step: pack the square (platen_rig.h),
// carve the disk, relax it, add the platens, load to failure, then sigma_t from the peak force.

#include "core/scenes/scene_brazilian.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/scenes/genesis_scene.h"
#include "core/validation.h"

namespace demcal {

namespace {

using check::num;
using check::require;

// Copies body i of `from` to the end of `to` (add() sizes every array; the values follow).
void copy_body(const Bodies& from, std::uint32_t i, Bodies& to) {
    const double rho = from.mass[i] / (std::numbers::pi * from.radius[i] * from.radius[i]);
    const std::uint32_t k = to.add(from.x[i], from.y[i], from.radius[i], rho);
    to.vx[k] = from.vx[i];
    to.vy[k] = from.vy[i];
    to.omega[k] = from.omega[i];
    to.mass[k] = from.mass[i];
    to.inertia[k] = from.inertia[i];
    to.inv_mass[k] = from.inv_mass[i];
    to.inv_inertia[k] = from.inv_inertia[i];
    to.local_damping[k] = from.local_damping[i];
    to.fixed[k] = from.fixed[i];
}

// The disks of `s` for which keep[i], with the contacts between two of them (renumbered in order,
// so the keys stay sorted).
Specimen subset(const Specimen& s, const std::vector<char>& keep) {
    Specimen out;
    out.def = s.def;
    out.stats = s.stats;
    out.box_x_min = s.box_x_min;
    out.box_x_max = s.box_x_max;
    out.box_y_min = s.box_y_min;
    out.box_y_max = s.box_y_max;
    std::vector<std::int64_t> index(s.bodies.size(), -1);
    for (std::uint32_t i = 0; i < s.bodies.size(); ++i) {
        if (!keep[i]) continue;
        index[i] = static_cast<std::int64_t>(out.bodies.size());
        copy_body(s.bodies, i, out.bodies);
    }
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
        const std::uint64_t key = s.contacts.key[c];
        const std::int64_t i = index[key >> 32], j = index[key & 0xffffffffull];
        if (i < 0 || j < 0) continue;
        out.contacts.key.push_back((static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint64_t>(j));
        out.contacts.config.push_back(s.contacts.config[c]);
        out.contacts.state.push_back(s.contacts.state[c]);
    }
    out.stats.particles = out.bodies.size();
    return out;
}

// Frees the carved disk from the cut: cycles with local damping and no walls.
void relax(World& w, int steps, const RunContext& ctx) {
    w.set_stage("relax");
    w.run(static_cast<std::uint64_t>(steps), ctx);
}

// The mean platen force per metre of thickness (compression positive) [N].
double platen_force(const World& w) { return 0.5 * (w.walls()[1].force.y - w.walls()[0].force.y); }

void load_to_failure(const BrazilianDef& d, World& w, double diameter, BrazilianResult& r, const RunContext& ctx) {
    const PlatenDrive drive = platen_drive(d.strain_rate, d.ramp_fraction, d.max_strain, diameter);
    const double t0 = w.time();
    const auto interval = static_cast<std::uint64_t>(d.history_interval);
    const bool bonded = d.specimen.model.kind == ContactModelKind::linearpbond;
    BrazilianCurve& c = r.curve;
    std::size_t peak_index = 0;
    // Displacements from the start of loading; the peak snapshot is rewritten at every new peak
    // (into the same buffer), as the UCS does.
    const std::vector<double> x_ref = w.bodies().x, y_ref = w.bodies().y;
    ParticleSnapshot at_peak;
    at_peak.label = "peak";
    auto sample = [&] {
        const double f = platen_force(w);
        const BondCounts bc = w.bond_counts();
        c.axial_strain.push_back((w.walls()[0].displacement.y - w.walls()[1].displacement.y) / diameter);
        c.force_n.push_back(f);
        c.cracks.push_back(static_cast<double>(bc.broken_tension + bc.broken_shear));
        if (f > r.peak_force_n) {
            r.peak_force_n = f;
            peak_index = c.force_n.size() - 1;
            const EnergyLedger e = w.energy();
            const double se = e.strain_linear + e.strain_bond;
            r.quasi_static_ratio = se > 0.0 ? e.kinetic / se : 0.0;
            r.cracks_at_peak = bc;
            take_snapshot(w, x_ref, y_ref, at_peak);
        }
    };
    sample();
    r.stop_reason = "max_strain";
    w.set_stage("load");
    for (std::uint64_t step = 1;; ++step) {
        drive_platens(w, 0, drive, t0);
        w.step(ctx);
        if ((step & 255u) == 0 && ctx.cancelled()) throw Cancelled();
        if (step % interval != 0) continue;
        sample();
        r.steps = step;
        const double f = c.force_n.back(), strain = c.axial_strain.back();
        if (strain > drive.ramp_strain && f < d.stop_fraction * r.peak_force_n && (c.cracks.back() > 0.0 || !bonded)) {
            r.stop_reason = "post_peak";
            break;
        }
        if (strain >= d.max_strain) break;
        if (ctx.progress && (step % (64u * interval)) == 0)
            ctx.report(0.3 + 0.7 * std::min(1.0, strain / d.max_strain),
                       "brazilian: force " + num(f) + " N/m, peak " + num(r.peak_force_n) + " N/m");
    }
    r.peak_strain = c.axial_strain[peak_index];
    r.cracks = w.bond_counts();
    r.timestep_s = w.timestep();
    r.snapshots = {std::move(at_peak), take_snapshot(w, "end", x_ref, y_ref)};
}

BrazilianResult run_brazilian_once(const BrazilianDef& d, const RunContext& ctx) {
    BrazilianResult r;
    SpecimenDef square = d.specimen;
    square.width = square.height = d.diameter;
    const Packed packed = pack_specimen(square, d.packing, ctx, 0.0, 0.3);
    r.specimen = packed.specimen.stats;
    r.genesis_wall_s = packed.genesis_wall_s;
    const Specimen& p = packed.specimen;
    const Vec2 centre{0.5 * (p.box_x_min + p.box_x_max), 0.5 * (p.box_y_min + p.box_y_max)};
    Specimen disk = carve_disk(p, centre, 0.5 * d.diameter);
    if (d.specimen.model.kind == ContactModelKind::linearpbond) r.trimmed = drop_hanging_disks(disk);
    r.particles = disk.bodies.size();
    if (r.particles < 20)
        throw RunError("brazilian: the carved disk holds only " + std::to_string(r.particles) + " disks (" +
                       std::to_string(r.trimmed) + " dropped: fewer than two bonds); use a larger diameter or smaller disks");
    const RigSettings rs{d.local_damping, d.density_scale, d.timestep_safety, d.packing};
    RigSpecimen spec = load_specimen(disk, square, rs);
    r.warnings = spec.warnings;
    World& w = spec.world;
    relax(w, d.relax_steps, ctx);
    const Extent box = extent_of(w.bodies());
    add_platens(w, box, d.platen_emod);
    w.refresh();
    r.diameter_m = box.height();
    load_to_failure(d, w, r.diameter_m, r, ctx);
    r.tensile_strength_pa = 2.0 * r.peak_force_n / (std::numbers::pi * r.diameter_m * 1.0);
    if (r.stop_reason == "max_strain")
        r.warnings.push_back("stopped at max_strain = " + num(d.max_strain) + " before the force fell below "
                             "stop_fraction x peak: the peak may not be final");
    if (r.quasi_static_ratio > 1e-2)
        r.warnings.push_back("kinetic / strain energy at the peak is " + num(r.quasi_static_ratio) +
                             " (> 1e-2): the loading may not be quasi-static; lower strain_rate");
    return r;
}

}  // namespace

Specimen carve_disk(const Specimen& s, Vec2 centre, double radius) {
    std::vector<char> inside(s.bodies.size(), 0);
    for (std::uint32_t i = 0; i < s.bodies.size(); ++i)
        inside[i] = std::hypot(s.bodies.x[i] - centre.x, s.bodies.y[i] - centre.y) + s.bodies.radius[i] <= radius;
    Specimen out = subset(s, inside);
    out.box_x_min = centre.x - radius;
    out.box_x_max = centre.x + radius;
    out.box_y_min = centre.y - radius;
    out.box_y_max = centre.y + radius;
    return out;
}

namespace {

using BondLists = std::vector<std::vector<std::uint32_t>>;

// Each disk's partners by intact bond.
BondLists bond_lists(const Specimen& s) {
    BondLists bonded(s.bodies.size());
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
        if (!s.contacts.bonded(c)) continue;
        const auto i = static_cast<std::uint32_t>(s.contacts.key[c] >> 32);
        const auto j = static_cast<std::uint32_t>(s.contacts.key[c] & 0xffffffffull);
        bonded[i].push_back(j);
        bonded[j].push_back(i);
    }
    return bonded;
}

// Peels the disks with < 2 bonds to the disks kept: dropping one may leave a neighbour with < 2.
std::vector<char> peel_below_two_bonds(const BondLists& bonded) {
    const std::size_t n = bonded.size();
    std::vector<char> keep(n, 1);
    std::vector<std::size_t> degree(n);
    std::vector<std::uint32_t> queue;
    for (std::uint32_t i = 0; i < n; ++i) {
        degree[i] = bonded[i].size();
        if (degree[i] < 2) {
            keep[i] = 0;
            queue.push_back(i);
        }
    }
    while (!queue.empty()) {
        const std::uint32_t i = queue.back();
        queue.pop_back();
        for (const std::uint32_t j : bonded[i]) {
            if (keep[j] && --degree[j] < 2) {
                keep[j] = 0;
                queue.push_back(j);
            }
        }
    }
    return keep;
}

// Of the disks kept, keeps only the largest bonded cluster.
void keep_largest_cluster(const BondLists& bonded, std::vector<char>& keep) {
    const std::size_t n = bonded.size();
    std::vector<std::int64_t> cluster(n, -1);
    std::vector<std::size_t> size;
    std::vector<std::uint32_t> queue;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!keep[i] || cluster[i] >= 0) continue;
        const auto id = static_cast<std::int64_t>(size.size());
        size.push_back(0);
        queue.assign({i});
        cluster[i] = id;
        while (!queue.empty()) {
            const std::uint32_t u = queue.back();
            queue.pop_back();
            ++size.back();
            for (const std::uint32_t v : bonded[u]) {
                if (keep[v] && cluster[v] < 0) {
                    cluster[v] = id;
                    queue.push_back(v);
                }
            }
        }
    }
    const auto largest = static_cast<std::int64_t>(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::uint32_t i = 0; i < n; ++i)
        if (keep[i] && cluster[i] != largest) keep[i] = 0;
}

}  // namespace

std::size_t drop_hanging_disks(Specimen& s) {
    const BondLists bonded = bond_lists(s);
    std::vector<char> keep = peel_below_two_bonds(bonded);
    keep_largest_cluster(bonded, keep);
    const auto dropped = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 0));
    if (dropped > 0) s = subset(s, keep);
    return dropped;
}

BrazilianDef brazilian_preset(Fidelity f) {
    BrazilianDef d;
    d.fidelity = f;
    d.specimen = specimen_preset(f);
    if (f == Fidelity::fast) d.diameter = 0.040;
    d.specimen.width = d.specimen.height = d.diameter;
    return d;
}

void validate(const BrazilianDef& d) {
    SpecimenDef square = d.specimen;
    square.width = square.height = d.diameter;
    validate(square);
    require(std::isfinite(d.diameter) && d.diameter >= 8.0 * d.specimen.d_max, "/diameter",
            "must hold at least 8 of the largest disks across (d_max = " + num(d.specimen.d_max) + " m)", d.diameter);
    validate_loading(d);
    require(d.relax_steps >= 0 && d.relax_steps <= 10'000'000, "/relax_steps", "must be in [0, 1e7]", d.relax_steps);
}

std::uint64_t estimate_brazilian_steps(const BrazilianDef& d) {
    const ContactModelDef& m = d.specimen.model;
    // The peak comes near sigma_t / E in strain; 3x that covers the post-peak drop.
    const double strain = std::min(d.max_strain, 3.0 * m.bond.pb_ten / std::min(m.linear.emod, m.bond.pb_emod));
    const double seeds = static_cast<double>(std::max<std::size_t>(1, d.seeds.size()));
    return static_cast<std::uint64_t>(std::ceil(seeds * (estimate_loading_steps(d, strain) + d.relax_steps)));
}

BrazilianResult run_brazilian(const BrazilianDef& d, const RunContext& ctx) {
    validate(d);
    if (d.seeds.size() <= 1) {
        BrazilianDef one = d;
        if (!d.seeds.empty()) one.specimen.seed = d.seeds.front();
        return run_brazilian_once(one, ctx);
    }
    BrazilianResult first;
    std::vector<double> st;
    for (std::uint64_t seed : d.seeds) {
        BrazilianDef one = d;
        one.specimen.seed = seed;
        BrazilianResult r = run_brazilian_once(one, ctx);
        st.push_back(r.tensile_strength_pa);
        if (st.size() == 1) first = std::move(r);
    }
    first.spread = spread_of(st);
    first.seeds = d.seeds;
    return first;
}

}  // namespace demcal
