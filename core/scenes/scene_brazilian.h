#pragma once
// Scene `brazilian`: the Brazilian (indirect tension) test. A disk specimen of diameter D is
// compressed across a diameter between two frictionless platens; the tensile strength is
// sigma_t = 2 F_peak / (pi D t) (t = 1 m in 2D), F_peak the peak platen force (SPEC §4.6).
//
// The disk is carved from a square packing of side D (genesis with the specimen's disks,
// porosity, confinement and model, cached like every packing): the disks lying wholly inside the
// inscribed circle are kept with their contacts and bonds, and the disk is relaxed free of walls
// for relax_steps cycles. With bonds, the disks that hang on by fewer than two intact bonds are
// trimmed off first (drop_hanging_disks): the cut leaves some at the rim, and the platens touch
// the extreme disks first. Loaded through a disk held by one bond, or by none, the test measured
// that bond or nothing: on genesis version 4 seed 1's bottom disk had one bond and sigma_t read
// 1.7 MPa after that bond broke, seed 3's extremes had one each and it ran to max_strain at
// 0.03 MPa with no crack (seed 2, whose platen-side disks held: 19.4 MPa). D in the formula is the carved disk's measured extent (<= the nominal
// D by less than a disk). Loading as `ucs` (platen_rig.h): the platens approach at strain_rate x
// D (ramped); the test stops when the force falls below stop_fraction x peak after the peak, or at
// max_strain (platen approach / D). Cracks are the broken bonds (tension, shear).
//
// Rejected: genesis inside a circular vessel. It would be a second packing algorithm in
// specimen.cpp (circular servo walls, a new cache key); the carve reuses the square packing as it
// is, its interior is the same material as every other test's, and the relaxation lets the cut
// surface's few disks find equilibrium.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/fits.h"
#include "core/engine/snapshot.h"
#include "core/fidelity.h"
#include "core/run_context.h"
#include "core/scenes/platen_rig.h"
#include "core/scenes/specimen.h"

namespace demcal {

struct BrazilianDef {
    Fidelity fidelity = Fidelity::paper;  // informational; see brazilian_preset
    SpecimenDef specimen;                 // disks and model; width and height are set to diameter
    double diameter = 0.050;              // [m] nominal disk diameter D
    double platen_emod = 100e9;           // [Pa]
    double strain_rate = 0.05;            // [1/s] relative platen speed / D
    double ramp_fraction = 0.01;          // [-] ramp time / (max_strain / strain_rate)
    double local_damping = 0.7;           // [-]
    double stop_fraction = 0.5;           // [-] lower than the UCS's 0.8: a disk crushing at a platen
                                          // contact drops the force by ~20 % before the split
    double max_strain = 0.02;             // [-] platen approach / D guard
    int relax_steps = 2000;               // [steps] free relaxation after carving
    int history_interval = 100;           // [steps]
    double density_scale = 1.0;           // [-] see UcsDef
    double timestep_safety = 0.8;         // [-]
    Packing packing = Packing::own;
    std::vector<std::uint64_t> seeds;     // empty = specimen.seed; more: mean +- sd in `spread`
};

// `paper`/`standard`: D = 50 mm; `fast`: D = 40 mm (about 20 disks across: a 25 mm disk of 12 failed by crushing at a platen); the disks of specimen_preset.
BrazilianDef brazilian_preset(Fidelity f);

struct BrazilianCurve {
    std::vector<double> axial_strain;  // [-] platen approach / D
    std::vector<double> force_n;       // [N] per metre of thickness, mean of the two platens
    std::vector<double> cracks;        // [-] broken bonds so far
};

struct BrazilianResult {
    double tensile_strength_pa = 0.0;  // [Pa] 2 F_peak / (pi D t)
    double peak_force_n = 0.0;         // [N] per metre of thickness
    double diameter_m = 0.0;           // [m] carved disk's extent between the platens
    double peak_strain = 0.0;          // [-]
    std::size_t particles = 0;         // disks in the carved specimen
    std::size_t trimmed = 0;           // disks dropped from the cut disk (drop_hanging_disks)
    double quasi_static_ratio = 0.0;   // [-] kinetic / strain energy at the peak
    BondCounts cracks, cracks_at_peak;
    std::string stop_reason;           // "post_peak" or "max_strain"
    std::uint64_t steps = 0;
    double timestep_s = 0.0;           // [s]
    BrazilianCurve curve;
    SpecimenStats specimen;            // the square packing it was carved from
    double genesis_wall_s = 0.0;       // [s]
    std::vector<std::string> warnings;
    std::optional<Spread> spread;      // tensile_strength_pa over the seeds
    std::vector<std::uint64_t> seeds;  // the seeds of `spread`
    std::vector<ParticleSnapshot> snapshots;  // "peak" and "end" (the first seed's); displacements
                                              // from the start of loading
};

void validate(const BrazilianDef& def);  // throws InputError naming the field
BrazilianResult run_brazilian(const BrazilianDef& def, const RunContext& ctx);
std::uint64_t estimate_brazilian_steps(const BrazilianDef& def);

// The disks of `s` lying wholly within `radius` of `centre`, with their contacts and bonds.
Specimen carve_disk(const Specimen& s, Vec2 centre, double radius);

// Drops, over and over until none is left, every disk with fewer than two intact bonds to the
// disks kept, then every disk outside the largest bonded cluster; returns how many were dropped.
std::size_t drop_hanging_disks(Specimen& s);

}  // namespace demcal
