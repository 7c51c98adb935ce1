// The genesis scene (SPEC §4.1), presets and cost estimates; genesis itself is core/specimen.cpp.
#include "core/scenes/genesis_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/validation.h"

namespace demcal {

namespace {

using check::num;

}  // namespace

std::size_t estimate_particle_count(const SpecimenDef& d) {
    const double n = (1.0 - d.porosity) * d.width * d.height / (0.25 * std::numbers::pi * (d.d_min * d.d_min + d.d_min * d.d_max + d.d_max * d.d_max) / 3.0);
    return static_cast<std::size_t>(std::max(1.0, std::round(n)));
}

std::uint64_t estimate_genesis_steps(const SpecimenDef& d) {
    const double d_mean = 0.5 * (d.d_min + d.d_max);
    const double n_across = std::max(d.width, d.height) / d_mean;
    // growth + settle + (typically) 8 stress corrections + 10 floater rounds + relaxation
    return static_cast<std::uint64_t>((60.0 + 40.0 + 8 * 30.0 + 10 * 20.0 + 40.0) * n_across + 20000.0);
}

double mean_contact_stress(const World& w, double area) {
    const ContactStore& c = w.contacts();
    double sum = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState& st = c.state(k);
        const double fn = st.fn + st.fdn + st.pb_fn;
        if (fn == 0.0) continue;
        sum += fn * w.separation(key_first(c.key[k]), key_second(c.key[k])).norm();
    }
    return sum / (2.0 * area);
}

// ---- the genesis scene --------------------------------------------------------------------------

SpecimenDef specimen_preset(SpecimenFidelity f) {
    SpecimenDef d;
    if (f == SpecimenFidelity::fast) {
        d.width = 0.020;
        d.height = 0.050;
    }
    return d;
}

TimedSpecimen generate_specimen_timed(const SpecimenDef& def, const RunContext& ctx, double progress_lo,
                                      double progress_hi) {
    const auto t0 = std::chrono::steady_clock::now();
    RunContext sub = ctx;
    if (ctx.progress)
        sub.progress = [&](double f, std::string_view msg) {
            ctx.progress(progress_lo + (progress_hi - progress_lo) * f, msg);
        };
    SpecimenSource source = SpecimenSource::generated;
    TimedSpecimen t{generate_specimen(def, sub, &source), 0.0, false};
    const bool cached = source != SpecimenSource::generated;
    t.cached = cached;
    t.wall_time_s = cached ? 0.0 : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return t;
}

GenesisResult run_genesis(const GenesisDef& def, const RunContext& ctx) {
    const TimedSpecimen ts = generate_specimen_timed(def.specimen, ctx);
    const Specimen& s = ts.specimen;
    GenesisResult r;
    r.stats = s.stats;
    r.box_x_min = s.box_x_min;
    r.box_x_max = s.box_x_max;
    r.box_y_min = s.box_y_min;
    r.box_y_max = s.box_y_max;
    double dsum = 0.0, dlo = 1e300, dhi = 0.0;
    for (double rad : s.bodies.radius) {
        dsum += 2.0 * rad;
        dlo = std::min(dlo, 2.0 * rad);
        dhi = std::max(dhi, 2.0 * rad);
    }
    r.d_mean = s.bodies.size() ? dsum / static_cast<double>(s.bodies.size()) : 0.0;
    r.d_min_final = dlo;
    r.d_max_final = dhi;
    r.cached = ts.cached;
    r.wall_time_s = ts.wall_time_s;
    r.snapshots.resize(1);
    r.snapshots[0].label = "specimen";
    fill_snapshot(s.bodies, s.contacts, {}, {}, def.specimen.periodic_x ? s.box_x_max - s.box_x_min : 0.0,
                  r.snapshots[0]);
    r.warnings = specimen_warnings(def.specimen, s.stats);
    return r;
}

std::vector<std::string> specimen_warnings(const SpecimenDef& def, const SpecimenStats& stats) {
    std::vector<std::string> w;
    if (std::abs(stats.porosity - def.porosity) > 0.01)
        w.push_back("porosity " + num(stats.porosity) + " differs from the target " + num(def.porosity) +
                    " by more than 0.01: the confining stress, not the target, sets the final packing density");
    if (static_cast<double>(stats.floaters) > 0.01 * static_cast<double>(stats.particles))
        w.push_back(std::to_string(stats.floaters) + " floaters (> 1 % of the disks)");
    return w;
}

}  // namespace demcal
