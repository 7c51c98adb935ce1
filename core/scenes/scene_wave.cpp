#include "core/scenes/scene_wave.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <numbers>
#include <sstream>
#include <tuple>

#include "core/analysis/wave_diagnostics.h"
#include "core/error.h"
#include "core/scenes/genesis_scene.h"
#include "core/validation.h"
#include "core/engine/probes.h"
#include "core/engine/timestep_estimate.h"
#include "core/scenes/scene_custom.h"
#include "core/scenes/specimen.h"
#include "core/engine/world.h"

namespace demcal {

namespace {

constexpr double pi = std::numbers::pi;

// prefix + n, built by appending (GCC 12 warns falsely on operator+ with a literal here)
std::string label(const char* prefix, std::size_t n) {
    std::string s(prefix);
    s += std::to_string(n);
    return s;
}

using check::num;
using check::require;

// The model the wave runs in, with the sets of disks the boundaries act on.
struct WaveModel {
    World world;
    std::vector<std::uint32_t> source, far_end;
    double x_min = 0.0, x_max = 0.0;  // [m] lateral extent
    double y0 = 0.0;                  // [m] source face (distances are measured from here)
    double width = 0.0;               // [m] across the propagation direction (a chain: one disk)
    double area = 0.0;                // [m^2] model area for the bulk density
    double genesis_wall_s = 0.0;      // [s] spent generating the packing (0: cached)
    std::vector<std::string> specimen_warnings;  // genesis's about the packing (none for a chain)
};

WaveModel build_chain(const WaveDef& d) {
    WorldSettings s;
    s.model = d.specimen.model;
    s.timestep = d.timestep;
    s.timestep_safety = d.timestep_safety;
    WaveModel m{World(s), {}, {}, 0.0, 0.0, 0.0, d.specimen.d_max, 0.0, 0.0, {}};
    const double r = 0.5 * d.specimen.d_max;
    const auto n = static_cast<std::size_t>(std::llround(d.specimen.height / d.specimen.d_max));
    Bodies& b = m.world.bodies();
    b.reserve(n);
    for (std::size_t i = 0; i < n; ++i) b.add(0.0, r + static_cast<double>(i) * d.specimen.d_max, r, d.specimen.density);
    m.world.refresh();
    if (d.specimen.model.kind == ContactModelKind::linearpbond) m.world.install_bonds(1e-9 * r, d.specimen.seed);
    m.source = {0};
    m.far_end = {static_cast<std::uint32_t>(n - 1)};
    m.x_min = -r;
    m.x_max = r;
    m.area = d.specimen.d_max * d.specimen.d_max * static_cast<double>(n);  // bar equivalence: rho = m / (2R)^2
    return m;
}

WaveModel build_packing(const WaveDef& d, const RunContext& ctx) {
    const SpecimenDef sd = wave_specimen(d);
    const TimedSpecimen ts = generate_specimen_timed(sd, ctx);
    const Specimen& spec = ts.specimen;

    WorldSettings s;
    s.model = d.specimen.model;
    s.timestep = d.timestep;
    s.timestep_safety = d.timestep_safety;
    if (sd.periodic_x) s.periodic_x = std::make_pair(spec.box_x_min, spec.box_x_max);
    WaveModel m{world_from_specimen(spec, s), {}, {}, spec.box_x_min, spec.box_x_max, 0.0,
                spec.box_x_max - spec.box_x_min, 0.0, ts.wall_time_s, {}};
    m.world.set_model(d.specimen.model);  // mix the dashpots in, keeping bonds and forces
    m.specimen_warnings = specimen_warnings(sd, spec.stats);
    const Bodies& b = m.world.bodies();
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < b.size(); ++i) {
        lo = std::min(lo, b.y[i] - b.radius[i]);
        hi = std::max(hi, b.y[i] + b.radius[i]);
    }
    // The boundary layers: disks whose lower (upper) edge lies within half a diameter of the end.
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        if (b.y[i] - b.radius[i] < lo + 0.5 * d.specimen.d_max) m.source.push_back(i);
        if (b.y[i] + b.radius[i] > hi - 0.5 * d.specimen.d_max) m.far_end.push_back(i);
    }
    m.y0 = lo;
    m.area = (spec.box_x_max - spec.box_x_min) * (hi - lo);
    return m;
}

// Affine estimate of the P-wave modulus along y from the contact network [Pa]: an upper bound
// for a random packing, used only until the model's own C_p is measured.
double affine_p_modulus(const World& w, double area) {
    double m = 0.0;
    const auto& c = w.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
        const auto i = key_first(c.key[k]), j = key_second(c.key[k]);
        const Vec2 l = w.separation(i, j);
        const double len2 = l.dot(l);
        if (len2 <= 0.0) continue;
        const double ny2 = l.y * l.y / len2, nx2 = l.x * l.x / len2;
        const bool active = c.state(k).bond == BondState::bonded || c.state(k).fn > 0.0;
        if (!active) continue;
        const ContactConfig g = w.contact_config(k);
        m += len2 * ((g.kn + g.pb_kn_area) * ny2 * ny2 + (g.ks + g.pb_ks_area) * nx2 * ny2);
    }
    return m / area;
}

struct ContactMeans {
    double kn = 0.0, ks = 0.0, cn = 0.0, cs = 0.0, mass = 0.0;  // per active contact / per disk
};

ContactMeans contact_means(const World& w) {
    ContactMeans m;
    std::size_t n = 0;
    const auto& c = w.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
        if (!(c.state(k).bond == BondState::bonded || c.state(k).fn > 0.0)) continue;
        const ContactConfig g = w.contact_config(k);
        m.kn += g.kn + g.pb_kn_area;
        m.ks += g.ks + g.pb_ks_area;
        m.cn += g.cn;
        m.cs += g.cs;
        ++n;
    }
    if (n) {
        m.kn /= static_cast<double>(n);
        m.ks /= static_cast<double>(n);
        m.cn /= static_cast<double>(n);
        m.cs /= static_cast<double>(n);
    }
    const Bodies& b = w.bodies();
    for (std::size_t i = 0; i < b.size(); ++i) m.mass += b.mass[i];
    m.mass /= static_cast<double>(std::max<std::size_t>(1, b.size()));
    return m;
}

// Normal and shear shares of the elastic energy held by the contacts right now.
std::pair<double, double> strain_energy_split(const World& w) {
    double en = 0.0, es = 0.0;
    const auto& c = w.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactConfig g = w.contact_config(k);
        const ContactState s = c.state(k);
        if (g.kn > 0.0) en += 0.5 * s.fn * s.fn / g.kn;
        if (g.ks > 0.0) es += 0.5 * s.fs * s.fs / g.ks;
        if (s.bond == BondState::bonded) {
            en += 0.5 * s.pb_fn * s.pb_fn / g.pb_kn_area + 0.5 * s.pb_m * s.pb_m / g.pb_kn_inertia;
            es += 0.5 * s.pb_fs * s.pb_fs / g.pb_ks_area;
        }
    }
    const double total = en + es;
    return total > 0.0 ? std::make_pair(en / total, es / total) : std::make_pair(1.0, 0.0);
}

// c_n / k_total per unit beta_n, averaged over the active contacts [s].
double tau_n_per_unit_beta(const World& w) {
    const auto& c = w.contacts();
    const Bodies& b = w.bodies();
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        if (!(c.state(k).bond == BondState::bonded || c.state(k).fn > 0.0)) continue;
        const auto i = key_first(c.key[k]), j = key_second(c.key[k]);
        const double mc = b.mass[i] * b.mass[j] / (b.mass[i] + b.mass[j]);
        const ContactConfig g = w.contact_config(k);
        sum += 2.0 * std::sqrt(mc * g.kn) / (g.kn + g.pb_kn_area);
        ++n;
    }
    return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

SpecimenDef wave_specimen(const WaveDef& d) {
    SpecimenDef sd = d.specimen;
    sd.confining_stress = d.specimen.confining_stress > 0.0 ? d.specimen.confining_stress : 0.1e6;
    sd.periodic_x = d.geometry == WaveGeometry::strip;
    // The specimen does not depend on the dashpots: one specimen serves a whole dp_nratio sweep.
    sd.model.linear.dp_nratio = sd.model.linear.dp_sratio = 0.0;
    return sd;
}

WaveDef wave_preset(Fidelity f) {
    WaveDef d;
    d.fidelity = f;
    switch (f) {
        case Fidelity::fast:
            d.geometry = WaveGeometry::strip;
            d.specimen.width = 0.6;
            d.specimen.d_min = 0.06;
            d.specimen.d_max = 0.10;
            break;
        case Fidelity::standard:
            d.geometry = WaveGeometry::strip;
            d.specimen.width = 0.5;
            d.specimen.d_min = 0.03;
            d.specimen.d_max = 0.05;
            break;
        case Fidelity::paper:
            // The paper's 8 m x 6 m block. Its specimen-size disks (D <= 2.49 mm) would be over
            // 10 million; 60-100 mm disks (about 7 800) fit this machine: at 100 Hz that is still
            // about 600 disks per wavelength. (The 30-50 mm disks of `standard` make a 31 000-disk
            // block whose genesis alone took over 30 minutes here.)
            d.geometry = WaveGeometry::block;
            d.specimen.width = 6.0;
            d.specimen.d_min = 0.06;
            d.specimen.d_max = 0.10;
            break;
    }
    d.specimen.model.linear.dp_nratio = 0.5;
    d.specimen.model.linear.dp_sratio = 0.5;
    return d;
}

double estimate_wave_cost(const WaveDef& d) {
    const bool chain = d.geometry == WaveGeometry::chain;
    const double r_mean = 0.25 * (d.specimen.d_min + d.specimen.d_max);
    const double particles = chain ? d.specimen.height / d.specimen.d_max
                                   : (1.0 - d.specimen.porosity) * d.specimen.width * d.specimen.height / (pi * r_mean * r_mean);
    // The smallest disks set the step; five bonded neighbours is a typical upper coordination
    // of a genesis packing (4-6), and within 10 % of the measured step of the fast strip.
    constexpr int coordination = 5;
    const double dt = d.timestep.value_or(d.timestep_safety * std::sqrt(d.density_scale) *
                                          estimate_critical_timestep(d.specimen.model, 0.5 * (chain ? d.specimen.d_max : d.specimen.d_min),
                                                                     d.specimen.density, coordination));
    // C from one contact's stiffness (linear + bond in parallel) over the bulk density: the
    // affine bound the scene also starts from (within ~10 % of the measured C_p of the strips).
    const double rho = d.density_scale * (chain ? d.specimen.density * pi / 4.0 : d.specimen.density * (1.0 - d.specimen.porosity));
    const double k = d.specimen.model.linear.emod + (d.specimen.model.kind == ContactModelKind::linearpbond ? d.specimen.model.bond.pb_emod : 0.0);
    const double transit = d.specimen.height / std::sqrt(k / rho);
    const double settle = d.specimen.confining_stress > 0.0 && !chain ? 6.0 * transit : 0.0;
    const double pulse = d.duration > 0.0 ? d.duration : 1.0 / d.frequency + 1.5 * transit;
    const double t10 = std::asin(std::sqrt(0.1)) / (pi * d.frequency);
    const double p_probe = d.boundary_cp || chain ? 0.0 : settle + t10 + 1.3 * transit;
    const double s_probe = d.measure_cs && !chain ? settle + t10 + 1.3 * transit / 0.45 : 0.0;
    // the unscaled reference probe of a density-scaled run: its times and step are both sqrt(s)
    // shorter, so it takes as many steps as a probe of the scaled model
    const double unscaled = d.density_scale != 1.0 && !chain ? settle + t10 + 1.3 * transit : 0.0;
    return particles * (p_probe + s_probe + unscaled + settle + pulse) / dt;
}

void validate(const WaveDef& d) {
    validate_model(d.specimen.model, "");
    require(d.specimen.model.kind == ContactModelKind::linearpbond, "/model", "the wave test needs a bonded model");
    require(std::isfinite(d.specimen.height) && d.specimen.height > 0.0, "/length", "must be > 0 (got " + num(d.specimen.height) + ")");
    if (d.geometry != WaveGeometry::chain)
        require(std::isfinite(d.specimen.width) && d.specimen.width > 0.0, "/width", "must be > 0 (got " + num(d.specimen.width) + ")");
    require(std::isfinite(d.specimen.d_max) && d.specimen.d_max > 0.0, "/d_max", "must be > 0 (got " + num(d.specimen.d_max) + ")");
    require(std::isfinite(d.specimen.d_min) && d.specimen.d_min > 0.0 && d.specimen.d_min <= d.specimen.d_max, "/d_min",
            "must be in (0, d_max] (got " + num(d.specimen.d_min) + ")");
    require(d.specimen.height >= 4.0 * d.specimen.d_max, "/length", "must hold at least 4 disks of d_max");
    if (d.geometry != WaveGeometry::chain)
        require(d.specimen.width >= 3.0 * d.specimen.d_max, "/width", "must be at least 3 d_max (got " + num(d.specimen.width) + " m)");
    require(std::isfinite(d.frequency) && d.frequency > 0.0, "/frequency",
            "must be > 0 Hz (got " + num(d.frequency) + ")");
    require(std::isfinite(d.amplitude) && d.amplitude > 0.0, "/amplitude", "must be > 0 m/s");
    require(std::isfinite(d.specimen.density) && d.specimen.density > 0.0, "/density", "must be > 0");
    require(std::isfinite(d.specimen.porosity) && d.specimen.porosity > 0.0 && d.specimen.porosity < 1.0, "/porosity", "must be in (0, 1)");
    require(std::isfinite(d.specimen.confining_stress) && d.specimen.confining_stress >= 0.0, "/confining_stress", "must be >= 0 Pa");
    require(std::isfinite(d.local_damping) && d.local_damping >= 0.0 && d.local_damping < 1.0, "/local_damping",
            "must be in [0, 1) (got " + num(d.local_damping) + "); 0 is the paper's dynamic setting");
    require(std::isfinite(d.density_scale) && d.density_scale > 0.0 && d.density_scale <= 1e6, "/density_scale",
            "must be in (0, 1e6] (got " + num(d.density_scale) + "); 1 = the physical mass");
    require(!d.density_scaling, "/density_scaling",
            "per-body density scaling (PFC's timestep scale) gives masses without physical meaning and is "
            "not offered in the wave test; use density_scale (uniform mass scaling) to see its effect");
    require(d.boundary_xi >= 0.0 && d.boundary_eta >= 0.0, "/boundary_xi", "corrections must be >= 0");
    if (d.boundary_cp) require(*d.boundary_cp > 0.0, "/boundary_cp", "must be > 0 m/s");
    if (d.boundary_cs) require(*d.boundary_cs > 0.0, "/boundary_cs", "must be > 0 m/s");
    for (std::size_t k = 0; k < d.gauges.size(); ++k)
        require(std::isfinite(d.gauges[k]) && d.gauges[k] > 0.0 && d.gauges[k] < d.specimen.height,
                "/gauges/" + std::to_string(k),
                "gauge at " + num(d.gauges[k]) + " m lies outside the model (0, " + num(d.specimen.height) + ") m");
    require(d.gauges.empty() || d.gauges.size() >= 2, "/gauges", "needs at least two gauges");
    require(d.transverse_gauges >= 0 && d.transverse_gauges <= 64, "/transverse_gauges", "must be in [0, 64]");
    require(d.gauge_radius >= 0.0, "/gauge_radius", "must be >= 0");
    require(d.duration >= 0.0 && d.sample_interval >= 0.0, "/duration", "must be >= 0");
    require(d.timestep_safety > 0.0 && d.timestep_safety <= 1.0, "/timestep_safety", "must be in (0, 1]");
    if (d.timestep) require(*d.timestep > 0.0, "/timestep", "must be > 0");
    require(d.settle_steps >= 0, "/settle_steps", "must be >= 0");
    require(d.snapshot_times.size() <= 100, "/snapshot_times", "at most 100 snapshots");
    for (std::size_t k = 0; k < d.snapshot_times.size(); ++k)
        require(std::isfinite(d.snapshot_times[k]) && d.snapshot_times[k] >= 0.0, "/snapshot_times/" + std::to_string(k),
                "must be >= 0 s after the pulse starts (got " + num(d.snapshot_times[k]) + ")");
}

namespace {

// ---- the stages of one pass ----------------------------------------------------------------

// Uniform density scaling (PFC's mass scaling, physics.md §2): every disk's mass and inertia
// times s, the dashpots re-mixed on the scaled masses (c = 2 beta sqrt(m_c k), as PFC's dashpot
// uses the inertial mass) and the timestep recomputed.
void scale_masses(const WaveDef& d, World& w) {
    if (d.density_scale == 1.0) return;
    Bodies& b = w.bodies();
    for (std::size_t i = 0; i < b.size(); ++i) {
        b.mass[i] *= d.density_scale;
        b.inertia[i] *= d.density_scale;
        b.inv_mass[i] = 1.0 / b.mass[i];
        b.inv_inertia[i] = 1.0 / b.inertia[i];
    }
    w.set_model(d.specimen.model);
}

// The model, its masses scaled when asked.
WaveModel build_model(const WaveDef& d, const RunContext& ctx) {
    WaveModel m = d.geometry == WaveGeometry::chain ? build_chain(d) : build_packing(d, ctx);
    scale_masses(d, m.world);
    return m;
}

double total_mass(const Bodies& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) m += b.mass[i];
    return m;
}

// Source, far-end viscous boundary and the confining traction.
void attach_boundaries(const WaveDef& d, WaveModel& m, double rho, double cp_boundary, double cs_boundary,
                       const TimeFunction& pulse, Dof source_dof) {
    World& w = m.world;
    const Bodies& b = w.bodies();
    const Vec2 up{0.0, 1.0};
    const bool chain = d.geometry == WaveGeometry::chain;
    const double confining = chain ? 0.0 : d.specimen.confining_stress;
    // Eq. 3.1 gives each boundary disk the length 2r. An irregular boundary layer's 2r do not
    // add up to the model's width, and the layer's total impedance then misses rho C W; a 5 %
    // miss reflects 2.5 % of the amplitude, which over a 1 m gauge spacing at 100 Hz shows up as
    // an apparent attenuation of about 1 %, a hundred times the dashpots'. So the lengths are
    // scaled to add up to the width (exact for a plane wave at normal incidence).
    auto boundary_lengths = [&](const std::vector<std::uint32_t>& layer) {
        double sum = 0.0;
        for (auto i : layer) sum += 2.0 * b.radius[i];
        std::vector<double> len;
        for (auto i : layer) len.push_back(2.0 * b.radius[i] * m.width / sum);
        return len;
    };
    const std::vector<double> far_len = boundary_lengths(m.far_end), src_len = boundary_lengths(m.source);
    for (std::size_t k = 0; k < m.far_end.size(); ++k)
        w.absorbers().push_back({m.far_end[k], up, d.boundary_xi * rho * cp_boundary * far_len[k],
                                 d.boundary_eta * rho * cs_boundary * far_len[k]});
    if (d.source == WaveSource::velocity) {
        w.velocity_drivers().push_back({m.source, source_dof, pulse});
    } else {
        ForceDriver in{m.source, {}, up, pulse};
        for (std::size_t k = 0; k < m.source.size(); ++k) {
            w.absorbers().push_back({m.source[k], up, rho * cp_boundary * src_len[k], rho * cs_boundary * src_len[k]});
            // twice the traction: half of it is taken by the boundary's own dashpot (§5.1)
            in.scale.push_back(2.0 * rho * cp_boundary * src_len[k]);
        }
        w.force_drivers().push_back(in);
    }
    if (confining > 0.0) {
        w.force_drivers().push_back({m.far_end, far_len, up, {TimeFunction::Kind::constant, -confining, 0.0, 0.0, 0.0}});
        if (d.source == WaveSource::stress)
            w.force_drivers().push_back({m.source, src_len, up, {TimeFunction::Kind::constant, confining, 0.0, 0.0, 0.0}});
    }
    w.refresh();
}

// Settles under the confining traction with local damping (source held still), then starts
// the pulse from rest.
void settle(const WaveDef& d, WaveModel& m, TimeFunction pulse, Dof source_dof, double transit,
            const RunContext& ctx) {
    if (d.geometry == WaveGeometry::chain || !(d.specimen.confining_stress > 0.0)) return;
    World& w = m.world;
    Bodies& b = w.bodies();
    const auto steps = d.settle_steps > 0 ? static_cast<std::uint64_t>(d.settle_steps)
                                          : static_cast<std::uint64_t>(std::ceil(6.0 * transit / w.timestep()));
    for (std::size_t i = 0; i < b.size(); ++i) b.local_damping[i] = 0.7;
    w.velocity_drivers().clear();
    for (auto i : m.source) {
        b.fixed[i] |= dof_y;
        b.vy[i] = 0.0;
    }
    w.set_stage("settle");
    w.run(steps, ctx);
    for (std::size_t i = 0; i < b.size(); ++i) {
        b.local_damping[i] = 0.0;
        b.dfx[i] = b.dfy[i] = b.dtorque[i] = 0.0;
        if (!(b.fixed[i] & dof_x)) b.vx[i] = 0.0;
        if (!(b.fixed[i] & dof_y)) b.vy[i] = 0.0;
        b.omega[i] = 0.0;
    }
    pulse.delay = w.time();
    if (d.source == WaveSource::velocity) w.velocity_drivers().push_back({m.source, source_dof, pulse});
    else w.force_drivers()[0].fn.delay = w.time();
}

// Local damping during the pulse (a speed-for-accuracy knob, 0 by default; physics.md §2).
void set_local_damping(const WaveDef& d, World& w) {
    Bodies& b = w.bodies();
    for (std::size_t i = 0; i < b.size(); ++i) b.local_damping[i] = d.local_damping;
}

// The gauges (L along the centre line, S across it at mid-length) and the disks each averages.
struct Gauges {
    std::vector<GaugeHistory> histories;
    std::vector<std::vector<std::uint32_t>> members;
    std::size_t l_count = 0;
};

Gauges place_gauges(const WaveDef& d, const WaveModel& m) {
    const bool chain = d.geometry == WaveGeometry::chain;
    std::vector<double> positions = d.gauges;
    if (positions.empty())
        for (int k = 1; k <= 7; ++k) positions.push_back(d.specimen.height * k / 8.0);
    const double x_mid = 0.5 * (m.x_min + m.x_max);
    const double radius = chain ? 0.25 * d.specimen.d_max : (d.gauge_radius > 0.0 ? d.gauge_radius : 1.5 * d.specimen.d_max);
    Gauges g;
    auto add = [&](const std::string& name, double along, double across) {
        const Vec2 p{x_mid + across, m.y0 + along};
        auto set = bodies_in_circle(m.world, p, radius);
        if (set.empty()) set.push_back(nearest_body(m.world, p));
        GaugeHistory h;
        h.name = name;
        h.position = along;
        h.offset = across;
        h.disks = set.size();
        g.histories.push_back(std::move(h));
        g.members.push_back(std::move(set));
    };
    for (std::size_t k = 0; k < positions.size(); ++k) add(label("L", k + 1), positions[k], 0.0);
    g.l_count = positions.size();
    if (!chain) {
        const double span = m.x_max - m.x_min;
        for (int k = 0; k < d.transverse_gauges; ++k)
            add(label("S", static_cast<std::size_t>(k) + 1), 0.5 * d.specimen.height, -0.5 * span + (k + 0.5) * span / d.transverse_gauges);
    }
    return g;
}

// Which contacts touching at the start open during the wave (the bilinear contact).
class OpenedContacts {
public:
    explicit OpenedContacts(const World& w) {
        for (std::size_t k = 0; k < w.contacts().size(); ++k)
            if (w.contacts().state(k).fn > 0.0) touching0_.push_back(w.contacts().key[k]);
        opened_.assign(touching0_.size(), 0);
    }
    void mark(const World& w) {
        const auto& c = w.contacts();
        std::size_t a = 0;
        for (std::size_t k = 0; k < c.size() && a < touching0_.size(); ++k) {
            while (a < touching0_.size() && touching0_[a] < c.key[k]) opened_[a++] = 1;  // left the list
            if (a < touching0_.size() && touching0_[a] == c.key[k]) {
                if (c.state(k).fn <= 0.0) opened_[a] = 1;
                ++a;
            }
        }
    }
    double fraction() const {
        std::size_t n = 0;
        for (char o : opened_) n += o ? 1 : 0;
        return touching0_.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(touching0_.size());
    }

private:
    std::vector<std::uint64_t> touching0_;
    std::vector<char> opened_;
};

struct RunPlan {
    std::uint64_t steps = 0;
    std::uint64_t every = 1;        // sample every n-th step
    std::uint64_t impedance_steps;  // steps before the first reflection can return
    double t_split = 0.0;           // [s] when the wave's strain energy split is taken
    std::vector<double> snapshot_times;  // [s] after the pulse starts (empty in probe passes)
};

// The passes of a run: the probes measure C_p (for the viscous boundary) and C_s; the full pass
// measures attenuation.
enum class Pass { full, p_probe, s_probe };

RunPlan plan_run(const WaveDef& d, const World& w, const Gauges& g, double c_est, double transit, Pass pass) {
    const auto& h = g.histories;
    const double spacing = g.l_count >= 2 ? (h[g.l_count - 1].position - h[0].position) / static_cast<double>(g.l_count - 1)
                                          : d.specimen.height;
    // A probe run only needs the 10 % arrival to pass the last gauge.
    const double t10 = std::asin(std::sqrt(0.1)) / (pi * d.frequency);
    // A shear probe waits for a wave slower than C_p: C_s > 0.45 C_p in bonded disk packings.
    const double duration = pass == Pass::p_probe   ? t10 + 1.3 * transit
                            : pass == Pass::s_probe ? t10 + 1.3 * transit / 0.45
                                                    : (d.duration > 0.0 ? d.duration : 1.0 / d.frequency + 1.5 * transit);
    const double sample = d.sample_interval > 0.0 ? d.sample_interval
                                                  : std::min(1.0 / (200.0 * d.frequency), spacing / (40.0 * c_est));
    RunPlan p;
    p.every = static_cast<std::uint64_t>(std::max(1.0, std::floor(sample / w.timestep())));
    p.steps = static_cast<std::uint64_t>(std::ceil(duration / w.timestep()));
    p.impedance_steps = static_cast<std::uint64_t>(std::min(1.6 * transit, 1.0 / d.frequency) / w.timestep());
    p.t_split = w.time() + 0.5 / d.frequency + 0.5 * transit;
    if (pass == Pass::full) p.snapshot_times = d.snapshot_times;
    return p;
}

// Runs the pulse, sampling the gauges and the quantities the analysis needs.
void run_with_probes(const WaveDef& d, WaveModel& m, Gauges& g, const RunPlan& p, WaveRecord& rec,
                     const RunContext& ctx) {
    World& w = m.world;
    const Bodies& b = w.bodies();
    OpenedContacts opened(w);
    // particle snapshots at the chosen times after the pulse starts (full passes only)
    SnapshotSchedule snapshots(w, p.snapshot_times, w.time());
    rec.ledger_start = w.energy();
    bool split_taken = false;
    // Driving a half-space at velocity v takes the stress rho C v: until the first reflection
    // returns (2 L / C), the velocity source's force over its velocity is the impedance rho C W.
    double f_src0 = 0.0;
    for (auto i : m.source) f_src0 += b.fy[i];
    w.set_stage("wave");
    for (std::uint64_t s = 0; s < p.steps; ++s) {
        if ((s & 255u) == 0) {
            if (ctx.cancelled()) throw Cancelled();
            ctx.report(static_cast<double>(s) / static_cast<double>(p.steps),
                       "wave step " + std::to_string(s) + " of " + std::to_string(p.steps));
        }
        w.step(ctx);
        snapshots.poll(w, rec.snapshots);
        if (d.source == WaveSource::velocity && s < p.impedance_steps) {
            const double v = b.vy[m.source.front()];  // prescribed: the pulse at the half step
            double f = 0.0;
            for (auto i : m.source) f += b.fy[i];
            rec.source_fv += -(f - f_src0) * v;
            rec.source_vv += v * v;
        }
        if (s % p.every == 0) {
            for (std::size_t k = 0; k < g.members.size(); ++k) {
                const Vec2 v = mean_velocity(w, g.members[k]);
                g.histories[k].v_long.push_back(v.y);
                g.histories[k].v_trans.push_back(v.x);
            }
        }
        if (s % (p.every * 16) == 0) opened.mark(w);
        if (!split_taken && w.time() >= p.t_split) {
            std::tie(rec.normal_energy_share, rec.shear_energy_share) = strain_energy_split(w);
            split_taken = true;
        }
    }
    opened.mark(w);
    rec.ledger_end = w.energy();
    rec.contacts_opened_fraction = opened.fraction();
    rec.gauges = std::move(g.histories);
    rec.l_gauges = g.l_count;
}

// A probe runs only until the pulse's 10 % arrival has passed the last gauge, and measures the
// model's wave speed (and, for C_p, the impedance near the source) instead of attenuation; the
// shear probe drives the source across the propagation direction (see run_wave).
WaveResult run_wave_pass(const WaveDef& d, const RunContext& ctx, Pass pass) {
    const bool chain = d.geometry == WaveGeometry::chain;
    WaveModel m = build_model(d, ctx);
    World& w = m.world;
    WaveResult res;
    res.dp_nratio = d.specimen.model.linear.dp_nratio;
    res.dp_sratio = d.specimen.model.linear.dp_sratio;
    res.particles = w.bodies().size();
    res.genesis_wall_s = m.genesis_wall_s;
    res.specimen_warnings = m.specimen_warnings;
    // the physical bulk density; the waves feel the inertial one (density_scale times it)
    res.bulk_density = total_mass(w.bodies()) / m.area / d.density_scale;

    WaveRecord rec;
    const ContactMeans means = contact_means(w);
    rec.kn_mean = means.kn;
    rec.ks_mean = means.ks;
    rec.cn_mean = means.cn;
    rec.cs_mean = means.cs;
    rec.mass_mean = means.mass;
    rec.tau_n_per_unit_beta = tau_n_per_unit_beta(w);
    rec.bulk_density = res.bulk_density * d.density_scale;
    rec.width_m = m.width;
    // the source disks' centres sit half a disk in from the source face
    rec.source_offset_m = chain ? 0.5 * d.specimen.d_max : 0.25 * (d.specimen.d_min + d.specimen.d_max);
    // Wave speed for the boundary: given, or the chain's exact long-wave speed, or the affine
    // estimate (run_wave reruns with the measured value).
    rec.c_estimate_m_s = chain ? d.specimen.d_max * std::sqrt(means.kn / means.mass)
                               : std::sqrt(affine_p_modulus(w, m.area) / rec.bulk_density);
    rec.boundary_cp_m_s = d.boundary_cp.value_or(rec.c_estimate_m_s);
    res.boundary_cp_m_s = rec.boundary_cp_m_s;

    const TimeFunction pulse{TimeFunction::Kind::one_minus_cos_pulse, d.amplitude, d.frequency, 0.0, 0.0};
    const Dof source_dof = pass == Pass::s_probe ? dof_x : dof_y;
    attach_boundaries(d, m, rec.bulk_density, rec.boundary_cp_m_s,
                      d.boundary_cs.value_or(rec.boundary_cp_m_s / std::sqrt(3.0)), pulse, source_dof);
    const double transit = d.specimen.height / rec.c_estimate_m_s;
    settle(d, m, pulse, source_dof, transit, ctx);
    set_local_damping(d, w);
    Gauges gauges = place_gauges(d, m);
    const RunPlan plan = plan_run(d, w, gauges, rec.c_estimate_m_s, transit, pass);
    res.sample_interval_s = static_cast<double>(plan.every) * w.timestep();
    rec.sample_interval_s = res.sample_interval_s;
    run_with_probes(d, m, gauges, plan, rec, ctx);
    res.steps = plan.steps;
    res.timestep_s = w.timestep();

    if (pass == Pass::s_probe) {
        res.cs_m_s = shear_speed_from_arrivals(d, rec);
    } else {
        analyse_arrivals(d, rec, res);
    }
    if (pass == Pass::full) {
        analyse_attenuation(d, rec, res);
        res.theory = theory(d, rec, res.cp_m_s.value_or(rec.c_estimate_m_s));
        diagnose(d, rec, res);
    }
    res.gauges = std::move(rec.gauges);
    res.snapshots = std::move(rec.snapshots);
    return res;
}

}  // namespace

WaveResult run_wave(const WaveDef& d, const RunContext& ctx) {
    validate(d);
    const bool chain = d.geometry == WaveGeometry::chain;
    // The viscous boundary needs the model's own wave speed: at 100 Hz in an 8 m model the
    // wavelength is many model lengths, the boundary's reflection overlaps every gauge, and a 5 %
    // error in C shows up as about 0.5 % of apparent attenuation per metre, tens of times the
    // dashpots' share. The affine estimate is 5-30 % off, so a probe run (until the pulse's 10 %
    // arrival has passed the last gauge, about a quarter of the full run) measures C_p first.
    // (The same scene's sweep and calibrate pass the first run's C on, so they probe once.)
    // The probes run without dashpots: the boundary is a property of the elastic medium, and
    // every run on the same model (a sweep, a calibration) then gets the same boundary.
    // A chain's long-wave speed d sqrt(k/m) is exact, so it needs no probe.
    WaveDef elastic = d;
    elastic.specimen.model.linear.dp_nratio = elastic.specimen.model.linear.dp_sratio = 0.0;
    WaveDef full = d;
    double genesis_s = 0.0;
    bool probe_missed = false;
    if (!d.boundary_cp && !chain) {
        const WaveResult p = run_wave_pass(elastic, ctx, Pass::p_probe);
        if (p.cp_m_s) full.boundary_cp = p.cp_m_s;
        probe_missed = !p.cp_m_s;
        genesis_s += p.genesis_wall_s;
    }
    std::optional<double> cs, cp_unscaled;
    if (d.measure_cs && !chain) {
        WaveDef shear = elastic;  // a velocity source moving across: a plane S wave
        shear.source = WaveSource::velocity;
        shear.boundary_cp = full.boundary_cp;
        cs = run_wave_pass(shear, ctx, Pass::s_probe).cs_m_s;
    }
    if (d.density_scale != 1.0 && !chain) {
        WaveDef unscaled = elastic;
        unscaled.density_scale = 1.0;
        unscaled.boundary_cp.reset();
        cp_unscaled = run_wave_pass(unscaled, ctx, Pass::p_probe).cp_m_s;
    }
    WaveResult r = run_wave_pass(full, ctx, Pass::full);
    r.genesis_wall_s += genesis_s;
    r.cs_m_s = cs;
    r.diagnostics.cp_unscaled_m_s = cp_unscaled;
    if (probe_missed) r.warnings.push_back("the probe run saw no arrival: the viscous boundary uses an estimate of C");
    knob_warnings(d, r);
    return r;
}

}  // namespace demcal
