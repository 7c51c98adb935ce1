#pragma once
// Scene `genesis` (SPEC §4.1): runs generate_specimen (core/specimen.h) and reports the
// specimen's statistics. Also the fidelity presets and cost estimates shared with `ucs`.

#include <cstdint>
#include <string>
#include <vector>

#include "core/engine/snapshot.h"
#include "core/fidelity.h"
#include "core/run_context.h"
#include "core/scenes/specimen.h"

namespace demcal {

// Size presets of a specimen scene (SPEC §6): `paper` is the paper's 50 mm x 125 mm specimen,
// `standard` the same (a UCS needs the whole specimen), `fast` a 20 mm x 50 mm specimen of the
// same disks for tests and quick looks. (Same values as the wave scene's Fidelity.)
using SpecimenFidelity = Fidelity;  // one set of presets for every scene (core/fidelity.h)

// The specimen of a preset: the paper's Table 3.1 defaults with the preset's box.
SpecimenDef specimen_preset(SpecimenFidelity f);

struct GenesisDef {
    SpecimenFidelity fidelity = SpecimenFidelity::paper;
    SpecimenDef specimen;
};

struct GenesisResult {
    SpecimenStats stats;
    double box_x_min = 0.0, box_x_max = 0.0, box_y_min = 0.0, box_y_max = 0.0;  // [m]
    double d_mean = 0.0;         // [m] mean diameter of the final disks
    double d_min_final = 0.0;    // [m] smallest final diameter (floater growth can change it)
    double d_max_final = 0.0;    // [m]
    double wall_time_s = 0.0;    // [s] genesis wall time (0 when it came from a cache)
    bool cached = false;         // true when the specimen came from the cache
    std::vector<ParticleSnapshot> snapshots;  // "specimen": the particles and bonds themselves
    std::vector<std::string> warnings;
};

// Particle count genesis will generate: round((1 - n) W H / mean disk area).
std::size_t estimate_particle_count(const SpecimenDef& def);
// Cycles genesis spends, roughly (an upper bound of its step budgets).
std::uint64_t estimate_genesis_steps(const SpecimenDef& def);

// generate_specimen, timed, with its progress mapped into [progress_lo, progress_hi] of ctx's.
struct TimedSpecimen {
    Specimen specimen;
    double wall_time_s = 0.0;  // [s]
    bool cached = false;       // came from the memory or file cache
};
TimedSpecimen generate_specimen_timed(const SpecimenDef& def, const RunContext& ctx, double progress_lo = 0.0,
                                      double progress_hi = 1.0);

GenesisResult run_genesis(const GenesisDef& def, const RunContext& ctx);

// What genesis warns about a packing it made from `def` (porosity off the target, floaters): the
// genesis result's warnings, and the "specimen_warnings" of every result that packs or reuses it.
std::vector<std::string> specimen_warnings(const SpecimenDef& def, const SpecimenStats& stats);

// Empties the in-memory specimen cache (tests; files in ctx.cache_dir are kept).
void clear_specimen_cache();

// Mean isotropic stress carried by the ball-ball contacts inside the box [Pa], compression
// positive: p = sum_c F_c . l_c / (2 A) (linear + dashpot + bond normal force x branch length).
double mean_contact_stress(const World& world, double area);

}  // namespace demcal
