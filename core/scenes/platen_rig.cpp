#include "core/scenes/platen_rig.h"

#include <algorithm>
#include <cmath>

#include "core/engine/probes.h"
#include "core/engine/timestep_estimate.h"
#include "core/validation.h"

namespace demcal {

namespace {

// The reference model a `Packing::reference` packing is generated with: Table 3.1, the wanted
// kind, and the wanted strength scatter relative to the mean.
ContactModelDef reference_model(const ContactModelDef& wanted) {
    ContactModelDef ref;
    ref.kind = wanted.kind;
    const BondDef& w = wanted.bond;
    if (w.pb_ten > 0.0) ref.bond.pb_ten_sd = ref.bond.pb_ten * (w.pb_ten_sd / w.pb_ten);
    if (w.pb_coh > 0.0) ref.bond.pb_coh_sd = ref.bond.pb_coh * (w.pb_coh_sd / w.pb_coh);
    return ref;
}

bool same_model(const ContactModelDef& a, const ContactModelDef& b) {
    const LinearDef &l = a.linear, &m = b.linear;
    const BondDef &p = a.bond, &q = b.bond;
    return a.kind == b.kind && l.emod == m.emod && l.kratio == m.kratio && l.fric == m.fric &&
           l.dp_nratio == m.dp_nratio && l.dp_sratio == m.dp_sratio && l.dp_mode == m.dp_mode &&
           l.lin_mode == m.lin_mode && p.pb_emod == q.pb_emod && p.pb_kratio == q.pb_kratio &&
           p.pb_rmul == q.pb_rmul && p.pb_mcf == q.pb_mcf && p.pb_ten == q.pb_ten && p.pb_ten_sd == q.pb_ten_sd &&
           p.pb_coh == q.pb_coh && p.pb_coh_sd == q.pb_coh_sd && p.pb_fa == q.pb_fa;
}

}  // namespace

double estimate_loading_timestep(const SpecimenDef& s, double density_scale, double timestep_safety) {
    const double grain_density = s.density_is_bulk ? s.density / (1.0 - s.porosity) : s.density;
    return timestep_safety * std::sqrt(density_scale) *
           estimate_critical_timestep(s.model, 0.5 * s.d_min, grain_density, loading_coordination);
}

const char* to_string(Packing p) { return p == Packing::own ? "own" : "reference"; }

Extent extent_of(const Bodies& b) {
    Extent e{1e300, -1e300, 1e300, -1e300};
    for (std::size_t i = 0; i < b.size(); ++i) {
        e.x_lo = std::min(e.x_lo, b.x[i] - b.radius[i]);
        e.x_hi = std::max(e.x_hi, b.x[i] + b.radius[i]);
        e.y_lo = std::min(e.y_lo, b.y[i] - b.radius[i]);
        e.y_hi = std::max(e.y_hi, b.y[i] + b.radius[i]);
    }
    return e;
}

SpecimenDef packing_def(const SpecimenDef& def, Packing packing) {
    if (packing == Packing::own) return def;
    SpecimenDef p = def;
    p.model = reference_model(def.model);
    return same_model(p.model, def.model) ? def : p;
}

RigSpecimen load_specimen(const Specimen& packing, const SpecimenDef& def, const RigSettings& s) {
    WorldSettings ws;
    ws.model = def.model;
    ws.timestep_safety = s.timestep_safety;
    RigSpecimen r{world_from_specimen(packing, ws), packing.stats, 0.0, {}};
    Bodies& b = r.world.bodies();
    for (std::size_t i = 0; i < b.size(); ++i) {
        b.local_damping[i] = s.local_damping;
        if (s.density_scale != 1.0) {
            b.mass[i] *= s.density_scale;
            b.inertia[i] *= s.density_scale;
            b.inv_mass[i] /= s.density_scale;
            b.inv_inertia[i] /= s.density_scale;
        }
    }
    if (s.density_scale != 1.0) {
        r.world.set_model(def.model);  // dashpot coefficients follow the scaled masses
        r.warnings.push_back("density_scale = " + check::num(s.density_scale) +
                             ": masses are scaled, so the strain rate has no physical meaning (quasi-static "
                             "results only; check quasi_static_ratio)");
    }
    return r;
}

Packed pack_specimen(const SpecimenDef& def, Packing packing, const RunContext& ctx, double lo, double hi) {
    const SpecimenDef pdef = packing_def(def, packing);
    TimedSpecimen ts = generate_specimen_timed(pdef, ctx, lo, hi);
    Packed p{std::move(ts.specimen), ts.wall_time_s};
    if (pdef.model.bond.pb_ten == def.model.bond.pb_ten && pdef.model.bond.pb_coh == def.model.bond.pb_coh) return p;
    // The reference packing's bonds carry the reference strengths: scale them to the wanted means
    // (the scatter was drawn relative to the mean, so the distribution scales with it).
    const double ft = def.model.bond.pb_ten / pdef.model.bond.pb_ten;
    const double fc = def.model.bond.pb_coh / pdef.model.bond.pb_coh;
    PairList& c = p.specimen.contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        if (c.state[k].bond != BondState::bonded) continue;
        c.config[k].pb_ten *= ft;
        c.config[k].pb_coh *= fc;
    }
    return p;
}

RigSpecimen load_specimen(const SpecimenDef& def, const RigSettings& s, const RunContext& ctx, double lo,
                          double hi) {
    const Packed p = pack_specimen(def, s.packing, ctx, lo, hi);
    RigSpecimen r = load_specimen(p.specimen, def, s);
    r.genesis_wall_s = p.genesis_wall_s;
    return r;
}

void add_platens(World& w, const Extent& e, double emod) {
    WallMaterial platen;
    platen.emod = emod;
    platen.fric = 0.0;
    Wall bottom, top;
    bottom.p0 = {e.x_lo - e.width(), e.y_lo};
    bottom.p1 = {e.x_hi + e.width(), e.y_lo};
    top.p0 = {e.x_lo - e.width(), e.y_hi};
    top.p1 = {e.x_hi + e.width(), e.y_hi};
    bottom.material = top.material = platen;
    w.walls().push_back(bottom);
    w.walls().push_back(top);
}

PlatenDrive platen_drive(double strain_rate, double ramp_fraction, double max_strain, double h0) {
    PlatenDrive d;
    d.t_ramp = ramp_fraction * (max_strain / strain_rate);
    d.ramp_strain = 0.5 * strain_rate * d.t_ramp;
    d.v_full = 0.5 * strain_rate * h0;
    return d;
}

void drive_platens(World& w, std::size_t bottom, const PlatenDrive& d, double t0) {
    const double v = d.speed(w.time() + 0.5 * w.timestep() - t0);
    w.walls()[bottom].velocity = {0.0, v};
    w.walls()[bottom + 1].velocity = {0.0, -v};
}

GaugePair::GaugePair(const World& w, const Extent& e, double d_max) {
    const Bodies& b = w.bodies();
    const double y_mid = 0.5 * (e.y_lo + e.y_hi), h0 = e.height();
    double band_lo = 1e300, band_hi = -1e300;
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        if (std::abs(b.y[i] - y_mid) > 0.1 * h0) continue;
        band_lo = std::min(band_lo, b.x[i] - b.radius[i]);
        band_hi = std::max(band_hi, b.x[i] + b.radius[i]);
    }
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        if (std::abs(b.y[i] - y_mid) > 0.1 * h0) continue;
        if (b.x[i] - b.radius[i] < band_lo + 0.5 * d_max) left_.push_back(i);
        if (b.x[i] + b.radius[i] > band_hi - 0.5 * d_max) right_.push_back(i);
    }
    gauge0_ = separation(w);
}

double GaugePair::separation(const World& w) const {
    const Bodies& b = w.bodies();
    auto mean_x = [&](const std::vector<std::uint32_t>& ids) {
        double s = 0.0;
        for (auto i : ids) s += b.x[i];
        return ids.empty() ? 0.0 : s / static_cast<double>(ids.size());
    };
    return mean_x(right_) - mean_x(left_);
}

double GaugePair::lateral_strain(const World& w) const { return (separation(w) - gauge0_) / gauge0_; }

MeasurementCircle::MeasurementCircle(const World& w, Vec2 centre, double radius)
    : members_(bodies_in_circle(w, centre, radius)) {}

void MeasurementCircle::integrate(const World& w) {
    const Bodies& b = w.bodies();
    const double n = static_cast<double>(members_.size());
    if (members_.size() < 3) return;
    double mx = 0.0, my = 0.0, mvx = 0.0, mvy = 0.0;
    for (auto i : members_) {
        mx += b.x[i];
        my += b.y[i];
        mvx += b.vx[i];
        mvy += b.vy[i];
    }
    mx /= n;
    my /= n;
    mvx /= n;
    mvy /= n;
    double axx = 0.0, axy = 0.0, ayy = 0.0, bxx = 0.0, bxy = 0.0, byx = 0.0, byy = 0.0;
    for (auto i : members_) {
        const double dx = b.x[i] - mx, dy = b.y[i] - my;
        const double dvx = b.vx[i] - mvx, dvy = b.vy[i] - mvy;
        axx += dx * dx;
        axy += dx * dy;
        ayy += dy * dy;
        bxx += dvx * dx;
        bxy += dvx * dy;
        byx += dvy * dx;
        byy += dvy * dy;
    }
    // L = B A^-1 (A symmetric 2x2)
    const double det = axx * ayy - axy * axy;
    if (det <= 0.0) return;
    const double lxx = (bxx * ayy - bxy * axy) / det;
    const double lyy = (-byx * axy + byy * axx) / det;
    exx_ += lxx * w.timestep();
    eyy_ += lyy * w.timestep();
}

}  // namespace demcal
