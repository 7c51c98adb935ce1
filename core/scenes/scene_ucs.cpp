// Scene `ucs` (physics.md §4): see scene_ucs.h for the set-up and the measurements.
//
// Design note. run_ucs is a list of stages, like World::step: build the rig (platen_rig.h: the
// loading world, the platens, the gauges), load to failure (the loop is written out because it
// needs per-step work -- the measurement circle's velocity gradient is integrated every step, the
// platen speed is ramped -- and a stop rule that looks at the samples), then the pure fit of the
// moduli on the recorded curve (core/analysis/fits.h, so the secant and tangent methods see the
// same samples) and the diagnosis. The measurement circle feeds `poisson` by default: it sits in
// the specimen's interior, away from the free faces whose surface disks spall and rotate, and is
// PFC's own method; the gauge particles' value is reported next to it.

#include "core/scenes/scene_ucs.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/validation.h"

namespace demcal {

namespace {

using check::num;
using check::require;

// The loading world with its platens (walls 0 and 1) and lateral-strain instruments.
struct UcsRig {
    RigSpecimen spec;
    Extent box;
    GaugePair gauges;
    MeasurementCircle circle;
};

UcsRig build_rig(const UcsDef& d, const RunContext& ctx) {
    const RigSettings rs{d.local_damping, d.density_scale, d.timestep_safety, d.packing};
    RigSpecimen spec = load_specimen(d.specimen, rs, ctx, 0.0, 0.3);
    World& w = spec.world;
    const Extent box = extent_of(w.bodies());
    add_platens(w, box, d.platen_emod);
    w.refresh();
    const Vec2 centre{0.5 * (box.x_lo + box.x_hi), 0.5 * (box.y_lo + box.y_hi)};
    GaugePair gauges(w, box, d.specimen.d_max);
    MeasurementCircle circle(w, centre, 0.4 * std::min(box.width(), box.height()));
    UcsRig rig{std::move(spec), box, std::move(gauges), std::move(circle)};
    if (!rig.gauges.usable() || rig.circle.size() < 3)
        throw RunError("ucs: the specimen is too small for the lateral-strain gauges (" +
                       std::to_string(rig.gauges.size_left()) + " + " + std::to_string(rig.gauges.size_right()) +
                       " gauge disks, " + std::to_string(rig.circle.size()) + " disks in the measurement circle)");
    return rig;
}

// The particles at the start of loading (displacements are measured from there) and at the peak.
struct UcsSnapshots {
    std::vector<double> x_ref, y_ref;
    ParticleSnapshot at_peak;
};

// Appends one sample to the curve; tracks the peak and the state at the peak.
void sample(UcsRig& rig, UcsResult& r, double& peak, std::size_t& peak_index, UcsSnapshots& snaps) {
    World& w = rig.spec.world;
    const std::vector<Wall>& walls = w.walls();
    const double w0 = rig.box.width(), h0 = rig.box.height();
    const double stress = (walls[1].force.y - walls[0].force.y) / (2.0 * w0);
    const double height = walls[1].p0.y - walls[0].p0.y;
    const BondCounts bc = w.bond_counts();
    UcsCurve& c = r.curve;
    c.axial_strain.push_back((h0 - height) / h0);
    c.axial_stress_pa.push_back(stress);
    c.lateral_strain_gauges.push_back(rig.gauges.lateral_strain(w));
    c.lateral_strain_circle.push_back(rig.circle.exx());
    c.axial_strain_circle.push_back(-rig.circle.eyy());
    c.cracks.push_back(static_cast<double>(bc.broken_tension + bc.broken_shear));
    if (stress > peak) {
        peak = stress;
        peak_index = c.axial_stress_pa.size() - 1;
        const EnergyLedger e = w.energy();
        const double strain_energy = e.strain_linear + e.strain_bond;
        r.quasi_static_ratio = strain_energy > 0.0 ? e.kinetic / strain_energy : 0.0;
        r.cracks_at_peak = bc;
        take_snapshot(w, snaps.x_ref, snaps.y_ref, snaps.at_peak);
    }
}

// Moves the platens until sigma_a falls below stop_fraction x peak after the peak (with bonds
// broken) or the strain reaches max_strain; fills the curve, the peak and the step counts.
void load_to_failure(const UcsDef& d, UcsRig& rig, UcsResult& r, const RunContext& ctx) {
    World& w = rig.spec.world;
    const PlatenDrive drive = platen_drive(d.strain_rate, d.ramp_fraction, d.max_strain, rig.box.height());
    const bool bonded = d.specimen.model.kind == ContactModelKind::linearpbond;
    const auto interval = static_cast<std::uint64_t>(d.history_interval);
    const UcsCurve& c = r.curve;
    double peak = 0.0;
    std::size_t peak_index = 0;
    std::uint64_t step = 0;
    UcsSnapshots snaps{w.bodies().x, w.bodies().y, {}};
    snaps.at_peak.label = "peak";
    sample(rig, r, peak, peak_index, snaps);
    r.stop_reason = "max_strain";
    w.set_stage("load");
    for (;;) {
        drive_platens(w, 0, drive);
        w.step(ctx);
        rig.circle.integrate(w);
        ++step;
        if ((step & 255u) == 0 && ctx.cancelled()) throw Cancelled();
        if (step % interval != 0) continue;
        sample(rig, r, peak, peak_index, snaps);
        const double stress = c.axial_stress_pa.back(), strain = c.axial_strain.back();
        if (strain > drive.ramp_strain && stress < d.stop_fraction * peak && (c.cracks.back() > 0.0 || !bonded)) {
            r.stop_reason = "post_peak";
            break;
        }
        if (strain >= d.max_strain) break;
        if (ctx.progress && (step % (64u * interval)) == 0)
            ctx.report(0.3 + 0.7 * std::min(1.0, strain / d.max_strain),
                       "ucs: strain " + num(strain) + ", stress " + num(stress * 1e-6) + " MPa, peak " +
                           num(peak * 1e-6) + " MPa");
    }
    if (step % interval != 0) sample(rig, r, peak, peak_index, snaps);
    r.snapshots = {std::move(snaps.at_peak), take_snapshot(w, "end", snaps.x_ref, snaps.y_ref)};
    r.steps = step;
    r.timestep_s = w.timestep();
    r.time_s = w.time();
    r.cracks = w.bond_counts();
    r.ucs_pa = peak;
    r.peak_strain = c.axial_strain[peak_index];
}

// The moduli of the recorded curve, the lateral method's poisson, and the warnings.
void analyse(const UcsDef& d, UcsResult& r) {
    UcsCurve& c = r.curve;
    c.lateral_strain = d.lateral == LateralMethod::measurement_circle ? c.lateral_strain_circle
                                                                      : c.lateral_strain_gauges;
    const Moduli m = fit_moduli(c, d.modulus);
    r.youngs_pa = m.youngs_pa;
    r.poisson_gauges = m.poisson[0];
    r.poisson_circle = m.poisson[1];
    r.modulus_method = m.method;
    if (!m.warning.empty()) r.warnings.push_back(m.warning);
    r.poisson = d.lateral == LateralMethod::measurement_circle ? r.poisson_circle : r.poisson_gauges;
}

void diagnose(const UcsDef& d, UcsResult& r) {
    if (r.stop_reason == "max_strain")
        r.warnings.push_back("stopped at max_strain = " + num(d.max_strain) +
                             " before the stress fell below stop_fraction x peak: the peak may not be final");
    if (r.quasi_static_ratio > 1e-2)
        r.warnings.push_back("kinetic / strain energy at the peak is " + num(r.quasi_static_ratio) +
                             " (> 1e-2): the loading may not be quasi-static; lower strain_rate");
    const PlatenDrive drive = platen_drive(d.strain_rate, d.ramp_fraction, d.max_strain, 1.0);
    if (r.peak_strain <= drive.ramp_strain)
        r.warnings.push_back("the peak came during the platen-speed ramp: lower ramp_fraction");
}

UcsResult run_ucs_once(const UcsDef& d, const RunContext& ctx) {
    UcsResult r;
    UcsRig rig = build_rig(d, ctx);
    r.specimen = rig.spec.stats;
    r.genesis_wall_s = rig.spec.genesis_wall_s;
    r.warnings = rig.spec.warnings;
    r.poisson_method = d.lateral;
    r.width_m = rig.box.width();
    r.height_m = rig.box.height();
    load_to_failure(d, rig, r, ctx);
    analyse(d, r);
    diagnose(d, r);
    return r;
}

}  // namespace

const char* to_string(LateralMethod m) {
    return m == LateralMethod::measurement_circle ? "measurement_circle" : "gauge_particles";
}

Moduli fit_moduli(const UcsCurve& c, ModulusMethod method) {
    return fit_moduli(c.axial_strain, c.axial_stress_pa, {c.lateral_strain_gauges, c.lateral_strain_circle}, method);
}

UcsDef ucs_preset(SpecimenFidelity f) {
    UcsDef d;
    d.fidelity = f;
    d.specimen = specimen_preset(f);
    return d;
}

void validate(const UcsDef& d) {
    validate(d.specimen);
    validate_loading(d);
}

std::uint64_t estimate_ucs_steps(const UcsDef& d) {
    const ContactModelDef& m = d.specimen.model;
    double strain = d.max_strain;
    if (m.kind == ContactModelKind::linearpbond)  // the peak near pb_ten / E; 3x covers the drop
        strain = std::min(strain, 3.0 * m.bond.pb_ten / std::min(m.linear.emod, m.bond.pb_emod));
    const double seeds = static_cast<double>(std::max<std::size_t>(1, d.seeds.size()));
    return static_cast<std::uint64_t>(std::ceil(seeds * estimate_loading_steps(d, strain)));
}

UcsResult run_ucs(const UcsDef& d, const RunContext& ctx) {
    validate(d);
    if (d.seeds.size() <= 1) {
        UcsDef one = d;
        if (!d.seeds.empty()) one.specimen.seed = d.seeds.front();
        return run_ucs_once(one, ctx);
    }
    UcsResult first;
    UcsSpread s;
    std::vector<double> ucs, e, nu;
    for (std::uint64_t seed : d.seeds) {
        UcsDef one = d;
        one.specimen.seed = seed;
        UcsResult r = run_ucs_once(one, ctx);
        ucs.push_back(r.ucs_pa);
        e.push_back(r.youngs_pa);
        nu.push_back(r.poisson);
        s.seeds.push_back(seed);
        if (s.seeds.size() == 1) first = std::move(r);
    }
    s.ucs_pa = spread_of(ucs);
    s.youngs_pa = spread_of(e);
    s.poisson = spread_of(nu);
    first.spread = s;
    return first;
}

}  // namespace demcal
