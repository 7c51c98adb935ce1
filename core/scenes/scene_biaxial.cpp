// Scene `biaxial` (SPEC §4.6): see scene_biaxial.h for the set-up and the measurements.
//
// Design note. run_biaxial is a list of stages: pack once (platen_rig.h), then per confinement
// build the rig with side walls, confine, load to failure, fit the moduli; then the Mohr-Coulomb
// fit over the peaks (fits.h). The side-wall servo is computed here rather than by World's wall
// servo because the stress must be taken over the specimen's current contact length (the
// platens' separation shrinks during loading) and the gain over the wall's current contact
// stiffness; World's servo divides by the segment length and takes a fixed gain.

#include "core/scenes/scene_biaxial.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/validation.h"

namespace demcal {

namespace {

using check::num;
using check::require;

enum WallIndex : std::size_t { bottom = 0, top = 1, left = 2, right = 3 };

// The rig's current geometry and wall stresses (compression positive, t = 1 m).
struct Measure {
    double height = 0.0, width = 0.0;      // [m] platen and side-wall separations
    double sigma1 = 0.0, sigma3 = 0.0;     // [Pa] platens' mean, side walls' mean
    double sigma_wall[4] = {0, 0, 0, 0};   // [Pa] per wall, over its contact length
};

const Vec2 inward[4] = {{0.0, 1.0}, {0.0, -1.0}, {1.0, 0.0}, {-1.0, 0.0}};

Measure measure(const World& w) {
    const std::vector<Wall>& walls = w.walls();
    Measure m;
    m.height = walls[top].p0.y - walls[bottom].p0.y;
    m.width = walls[right].p0.x - walls[left].p0.x;
    for (std::size_t k = 0; k < 4; ++k) {
        const double length = k < left ? m.width : m.height;
        m.sigma_wall[k] = -walls[k].force.dot(inward[k]) / length;
    }
    m.sigma1 = 0.5 * (m.sigma_wall[bottom] + m.sigma_wall[top]);
    m.sigma3 = 0.5 * (m.sigma_wall[left] + m.sigma_wall[right]);
    return m;
}

// What the servo needs of the disks touching wall k: their summed normal stiffness [N/m] (at
// least one contact's, 2 E_w t) and their stiffness-weighted mean velocity along `axis` [m/s].
struct WallContacts {
    double stiffness = 0.0;
    double velocity = 0.0;
};

WallContacts wall_contacts(const World& w, std::size_t k, Vec2 axis) {
    const PairList& c = w.wall_contacts();
    const Bodies& b = w.bodies();
    WallContacts r;
    double kv = 0.0;
    for (std::size_t n = 0; n < c.size(); ++n) {
        if ((c.key[n] & 0xffffffffull) != k || !(c.state[n].fn > 0.0)) continue;
        const auto i = static_cast<std::uint32_t>(c.key[n] >> 32);
        r.stiffness += c.config[n].kn;
        kv += c.config[n].kn * (b.vx[i] * axis.x + b.vy[i] * axis.y);
    }
    if (r.stiffness > 0.0) r.velocity = kv / r.stiffness;
    r.stiffness = std::max(r.stiffness, 2.0 * w.walls()[k].material.emod);
    return r;
}

// Sets wall k's velocity for the next step: it follows the disks it touches (feed-forward, so
// the specimen's dilation does not become a stress lag) and corrects its stress error by the
// servo law of the header.
void servo(World& w, std::size_t k, const Measure& m, double target, double relaxation, double v_cap) {
    const double length = k < left ? m.width : m.height;
    const WallContacts wc = wall_contacts(w, k, inward[k]);
    const double gain = relaxation * length / (wc.stiffness * w.timestep());
    const double speed = std::clamp(wc.velocity + gain * (target - m.sigma_wall[k]), -v_cap, v_cap);
    w.walls()[k].velocity = inward[k] * speed;
}

void add_side_walls(World& w, const Extent& e, double emod) {
    WallMaterial m;
    m.emod = emod;
    m.fric = 0.0;
    Wall l, r;
    const double margin = 0.25 * e.height();  // longer than the specimen: no disk slips past an end
    l.p0 = {e.x_lo, e.y_lo - margin};
    l.p1 = {e.x_lo, e.y_hi + margin};
    r.p0 = {e.x_hi, e.y_lo - margin};
    r.p1 = {e.x_hi, e.y_hi + margin};
    l.material = r.material = m;
    w.walls().push_back(l);
    w.walls().push_back(r);
}

// Stage 1: all four walls servo to sigma_3 until each is within tolerance for 100 steps.
std::uint64_t confine(const BiaxialDef& d, World& w, double sigma3, double v_cap, const RunContext& ctx) {
    std::uint64_t steps = 0;
    int settled = 0;
    w.set_stage("confine");
    while (settled < 100 && steps < static_cast<std::uint64_t>(d.confine_max_steps)) {
        const Measure m = measure(w);
        for (std::size_t k = 0; k < 4; ++k) servo(w, k, m, sigma3, d.servo_relaxation, v_cap);
        w.step(ctx);
        ++steps;
        if ((steps & 255u) == 0 && ctx.cancelled()) throw Cancelled();
        const Measure after = measure(w);
        bool ok = true;
        for (double s : after.sigma_wall) ok = ok && std::abs(s - sigma3) <= d.confine_tolerance * sigma3;
        settled = ok ? settled + 1 : 0;
    }
    for (auto& wall : w.walls()) wall.velocity = {0.0, 0.0};
    return steps;
}

struct Peak {
    double q = 0.0;
    std::size_t index = 0;
    std::vector<double> x_ref, y_ref;  // [m] positions at the start of loading (displacements)
    ParticleSnapshot snapshot;         // the state at the peak, rewritten at every new peak
};

// sigma3_mean: the side walls' stress averaged over the steps since the last sample (the servo
// holds the mean; one step's force carries the contacts' dynamic noise).
void sample(const World& w, const Measure& m0, double sigma3_mean, BiaxialTest& t, Peak& peak) {
    Measure m = measure(w);
    m.sigma3 = sigma3_mean;
    const BondCounts bc = w.bond_counts();
    BiaxialCurve& c = t.curve;
    const double q = m.sigma1 - m.sigma3;
    c.axial_strain.push_back((m0.height - m.height) / m0.height);
    c.deviator_pa.push_back(q);
    c.sigma3_pa.push_back(m.sigma3);
    c.lateral_strain.push_back((m.width - m0.width) / m0.width);
    c.cracks.push_back(static_cast<double>(bc.broken_tension + bc.broken_shear));
    if (q > peak.q) {
        peak.q = q;
        peak.index = c.deviator_pa.size() - 1;
        t.sigma1_at_peak_pa = m.sigma1;
        t.sigma3_at_peak_pa = m.sigma3;
        const EnergyLedger e = w.energy();
        const double se = e.strain_linear + e.strain_bond;
        t.quasi_static_ratio = se > 0.0 ? e.kinetic / se : 0.0;
        t.cracks_at_peak = bc;
        take_snapshot(w, peak.x_ref, peak.y_ref, peak.snapshot);
        for (std::size_t k = 0; k < c.sigma3_pa.size(); ++k)  // the error up to the new peak
            t.sigma3_max_error =
                std::max(t.sigma3_max_error, std::abs(c.sigma3_pa[k] - t.confining_pa) / t.confining_pa);
    }
}

// Stage 2: the platens approach, the side walls hold sigma_3; stops as `ucs` does on q.
void load_to_failure(const BiaxialDef& d, World& w, BiaxialTest& t, double v_cap, const RunContext& ctx) {
    const Measure m0 = measure(w);
    const PlatenDrive drive = platen_drive(d.strain_rate, d.ramp_fraction, d.max_strain, m0.height);
    const double t0 = w.time();
    const auto interval = static_cast<std::uint64_t>(d.history_interval);
    const bool bonded = d.specimen.model.kind == ContactModelKind::linearpbond;
    const BiaxialCurve& c = t.curve;
    Peak peak{0.0, 0, w.bodies().x, w.bodies().y, {}};
    peak.snapshot.label = "peak";
    sample(w, m0, m0.sigma3, t, peak);
    double sigma3_sum = 0.0;
    t.stop_reason = "max_strain";
    w.set_stage("load");
    for (std::uint64_t step = 1;; ++step) {
        drive_platens(w, bottom, drive, t0);
        const Measure m = measure(w);
        servo(w, left, m, t.confining_pa, d.servo_relaxation, v_cap);
        servo(w, right, m, t.confining_pa, d.servo_relaxation, v_cap);
        w.step(ctx);
        sigma3_sum += measure(w).sigma3;
        if ((step & 255u) == 0 && ctx.cancelled()) throw Cancelled();
        if (step % interval != 0) continue;
        sample(w, m0, sigma3_sum / static_cast<double>(interval), t, peak);
        sigma3_sum = 0.0;
        const double q = c.deviator_pa.back(), strain = c.axial_strain.back();
        t.steps = step;
        if (strain > drive.ramp_strain && q < d.stop_fraction * peak.q && (c.cracks.back() > 0.0 || !bonded)) {
            t.stop_reason = "post_peak";
            break;
        }
        if (strain >= d.max_strain) break;
    }
    t.peak_deviator_pa = peak.q;
    t.peak_strain = c.axial_strain[peak.index];
    t.cracks = w.bond_counts();
    t.snapshots = {std::move(peak.snapshot), take_snapshot(w, "end", peak.x_ref, peak.y_ref)};
}

BiaxialTest run_test(const BiaxialDef& d, const Packed& packed, double sigma3, const RunContext& ctx) {
    BiaxialTest t;
    t.confining_pa = sigma3;
    const RigSettings rs{d.local_damping, d.density_scale, d.timestep_safety, d.packing};
    RigSpecimen spec = load_specimen(packed.specimen, d.specimen, rs);
    World& w = spec.world;
    const Extent box = extent_of(w.bodies());
    add_platens(w, box, d.platen_emod);
    add_side_walls(w, box, d.side_wall_emod);
    w.refresh();
    const double v_cap = 1e-4 * d.specimen.d_min / w.timestep();  // [m/s] <= 1e-4 d_min per step
    t.confine_steps = confine(d, w, sigma3, v_cap, ctx);
    if (t.confine_steps >= static_cast<std::uint64_t>(d.confine_max_steps))
        t.warnings.push_back("confinement at " + num(sigma3) + " Pa did not settle within confine_max_steps");
    load_to_failure(d, w, t, v_cap, ctx);
    t.timestep_s = w.timestep();
    const Moduli m = fit_moduli(t.curve.axial_strain, t.curve.deviator_pa, {t.curve.lateral_strain}, d.modulus);
    t.youngs_pa = m.youngs_pa;
    t.poisson = m.poisson[0];
    if (!m.warning.empty()) t.warnings.push_back(m.warning);
    if (t.stop_reason == "max_strain")
        t.warnings.push_back("sigma_3 = " + num(sigma3) + " Pa: stopped at max_strain before the deviator fell "
                             "below stop_fraction x peak (ductile): the peak may not be final");
    return t;
}

BiaxialResult run_biaxial_once(const BiaxialDef& d, const RunContext& ctx) {
    BiaxialResult r;
    const Packed packed = pack_specimen(d.specimen, d.packing, ctx, 0.0, 0.2);
    r.specimen = packed.specimen.stats;
    r.genesis_wall_s = packed.genesis_wall_s;
    std::vector<double> s3, s1;
    for (std::size_t k = 0; k < d.confining_pa.size(); ++k) {
        r.tests.push_back(run_test(d, packed, d.confining_pa[k], ctx));
        BiaxialTest& t = r.tests.back();
        if (k == 0) r.timestep_s = t.timestep_s;
        for (ParticleSnapshot& snap : t.snapshots) {  // "peak_1", "end_1", ... in the tests' order
            snap.label.append(1, '_').append(std::to_string(k + 1));  // (not "_" + ...: GCC 12's -Wrestrict false positive)
            r.snapshots.push_back(std::move(snap));
        }
        t.snapshots.clear();
        s3.push_back(t.sigma3_at_peak_pa);
        s1.push_back(t.sigma1_at_peak_pa);
        for (const auto& w : t.warnings) r.warnings.push_back(w);
        ctx.report(0.2 + 0.8 * static_cast<double>(k + 1) / static_cast<double>(d.confining_pa.size()),
                   "biaxial: sigma_3 = " + num(t.confining_pa * 1e-6) + " MPa, peak deviator " +
                       num(t.peak_deviator_pa * 1e-6) + " MPa");
    }
    r.fit = fit_mohr_coulomb(s3, s1);
    if (!r.fit && d.confining_pa.size() >= 2)
        r.warnings.push_back("the peak sigma_1 does not rise with sigma_3: no Mohr-Coulomb friction angle");
    return r;
}

}  // namespace

BiaxialDef biaxial_preset(Fidelity f) {
    BiaxialDef d;
    d.fidelity = f;
    d.specimen = specimen_preset(f);
    return d;
}

void validate(const BiaxialDef& d) {
    validate(d.specimen);
    require(!d.confining_pa.empty() && d.confining_pa.size() <= 16, "/confining_pa", "needs 1 to 16 values",
            static_cast<double>(d.confining_pa.size()));
    for (std::size_t k = 0; k < d.confining_pa.size(); ++k)
        require(std::isfinite(d.confining_pa[k]) && d.confining_pa[k] > 0.0 && d.confining_pa[k] <= 1e9,
                "/confining_pa/" + std::to_string(k), "must be in (0, 1e9] Pa", d.confining_pa[k]);
    validate_loading(d);
    check::positive(d.side_wall_emod, "/side_wall_emod");
    require(std::isfinite(d.servo_relaxation) && d.servo_relaxation > 0.0 && d.servo_relaxation <= 1.0,
            "/servo_relaxation", "must be in (0, 1]", d.servo_relaxation);
    require(std::isfinite(d.confine_tolerance) && d.confine_tolerance > 0.0 && d.confine_tolerance < 0.5,
            "/confine_tolerance", "must be in (0, 0.5)", d.confine_tolerance);
    require(d.confine_max_steps >= 100 && d.confine_max_steps <= 10'000'000, "/confine_max_steps",
            "must be in [100, 1e7]", d.confine_max_steps);
}

std::uint64_t estimate_biaxial_steps(const BiaxialDef& d) {
    const ContactModelDef& m = d.specimen.model;
    // Confined peaks come later than the UCS's: 5 x pb_ten / E covers the peak and the drop.
    const double strain = std::min(d.max_strain, 5.0 * m.bond.pb_ten / std::min(m.linear.emod, m.bond.pb_emod));
    const double per_test = estimate_loading_steps(d, strain) + 0.1 * d.confine_max_steps;
    const double seeds = static_cast<double>(std::max<std::size_t>(1, d.seeds.size()));
    return static_cast<std::uint64_t>(std::ceil(seeds * static_cast<double>(d.confining_pa.size()) * per_test));
}

BiaxialResult run_biaxial(const BiaxialDef& d, const RunContext& ctx) {
    validate(d);
    if (d.seeds.size() <= 1) {
        BiaxialDef one = d;
        if (!d.seeds.empty()) one.specimen.seed = d.seeds.front();
        BiaxialResult r = run_biaxial_once(one, ctx);
        return r;
    }
    BiaxialResult first;
    BiaxialSpread s;
    std::vector<double> c, phi;
    for (std::uint64_t seed : d.seeds) {
        BiaxialDef one = d;
        one.specimen.seed = seed;
        BiaxialResult r = run_biaxial_once(one, ctx);
        if (r.fit) {
            c.push_back(r.fit->cohesion_pa);
            phi.push_back(r.fit->friction_angle_deg);
        }
        s.seeds.push_back(seed);
        if (s.seeds.size() == 1) first = std::move(r);
    }
    s.cohesion_pa = spread_of(c);
    s.friction_angle_deg = spread_of(phi);
    first.spread = s;
    return first;
}

}  // namespace demcal
