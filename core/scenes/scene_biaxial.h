#pragma once
// Scene `biaxial`: the specimen between two loading platens, its sides held by servo-controlled
// walls at a confining stress sigma_3, loaded at the UCS strain rate to the peak and past it;
// one test per confinement, and across them the Mohr-Coulomb envelope (SPEC §4.6, physics.md §4).
//
// Per confinement: the rig of platen_rig.h (same packing, platens 0 and 1) plus two frictionless
// side walls (2 left, 3 right) longer than the specimen. Stage 1, confinement: all four walls
// servo to sigma_3 until every wall stress is within confine_tolerance for 100 steps. Stage 2,
// loading: the platens approach as in `ucs` (ramped), the side walls keep servoing sigma_3.
// Stresses are wall force / current contact length (t = 1 m): sigma_1 on the platens over the side
// walls' separation, sigma_3 on the side walls over the platens' separation. Strains are from the
// wall positions at the start of loading: eps_a = (H0 - H) / H0, eps_l = (W - W0) / W0 (extension
// positive). The deviator q = sigma_1 - sigma_3 (measured); E and nu from q and eps_l by the
// moduli fit of fits.h. The servo law (PFC practice, physics.md §3.2): v = G (sigma_target -
// sigma), G = servo_relaxation x L / (k_wall dt) with k_wall the summed normal stiffness of the
// wall's touching contacts, so a wall corrects that fraction of its stress error per step; on top
// of it the wall follows the mean velocity of the disks it touches (feed-forward), without which
// the dilation near the peak left sigma_3 up to 30 % low at 1 MPa (measured with P-only control).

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

struct BiaxialDef {
    Fidelity fidelity = Fidelity::paper;  // informational; see biaxial_preset
    SpecimenDef specimen;                 // the UCS specimen of the preset
    std::vector<double> confining_pa = {1e6, 5e6, 10e6};  // [Pa] sigma_3 of each test
    double platen_emod = 100e9;           // [Pa] platen effective modulus
    double side_wall_emod = 100e9;        // [Pa] side wall effective modulus
    double strain_rate = 0.05;            // [1/s] as `ucs`
    double ramp_fraction = 0.01;          // [-] ramp time / (max_strain / strain_rate)
    double local_damping = 0.7;           // [-]
    double stop_fraction = 0.8;           // [-] stop when q < stop_fraction x peak q after the peak
    double max_strain = 0.02;             // [-] guard (confined specimens soften slowly)
    ModulusMethod modulus = ModulusMethod::secant;
    int history_interval = 100;           // [steps]
    double density_scale = 1.0;           // [-] see UcsDef
    double timestep_safety = 0.8;         // [-]
    double servo_relaxation = 0.5;        // [-] fraction of a wall's stress error corrected per step
    double confine_tolerance = 0.005;     // [-] relative stress error that ends the confinement stage
    int confine_max_steps = 100000;       // [steps] budget of the confinement stage
    Packing packing = Packing::own;
    std::vector<std::uint64_t> seeds;     // empty = specimen.seed; more: mean +- sd in `spread`
};

BiaxialDef biaxial_preset(Fidelity f);

struct BiaxialCurve {
    std::vector<double> axial_strain;   // [-] compression positive
    std::vector<double> deviator_pa;    // [Pa] sigma_1 - sigma_3
    std::vector<double> sigma3_pa;      // [Pa] on the side walls (mean of the two), averaged over the
                                        // history_interval steps before the sample
    std::vector<double> lateral_strain; // [-] extension positive, from the side walls
    std::vector<double> cracks;         // [-] broken bonds so far
};

struct BiaxialTest {
    double confining_pa = 0.0;          // [Pa] the target sigma_3
    double peak_deviator_pa = 0.0;      // [Pa]
    double sigma1_at_peak_pa = 0.0;     // [Pa]
    double sigma3_at_peak_pa = 0.0;     // [Pa] measured
    double sigma3_max_error = 0.0;      // [-] max |sigma_3 - target| / target over the loading to the peak
    double youngs_pa = 0.0;             // [Pa] from the deviator curve
    double poisson = 0.0;               // [-]
    double peak_strain = 0.0;           // [-]
    double quasi_static_ratio = 0.0;    // [-] kinetic / strain energy at the peak
    BondCounts cracks, cracks_at_peak;
    std::string stop_reason;            // "post_peak" or "max_strain"
    std::uint64_t confine_steps = 0, steps = 0;
    double timestep_s = 0.0;            // [s] the loading world's step at the end
    BiaxialCurve curve;
    std::vector<std::string> warnings;
    std::vector<ParticleSnapshot> snapshots;  // "peak", "end" while the test runs; then moved to the result's
};

struct BiaxialSpread {
    std::vector<std::uint64_t> seeds;
    Spread cohesion_pa, friction_angle_deg;
};

struct BiaxialResult {
    std::vector<BiaxialTest> tests;     // in the order of confining_pa
    std::optional<MohrCoulombFit> fit;  // over the tests' (sigma_3, sigma_1) peaks
    SpecimenStats specimen;
    double genesis_wall_s = 0.0;        // [s]
    double timestep_s = 0.0;            // [s] the first test's
    std::vector<std::string> warnings;
    std::optional<BiaxialSpread> spread;
    // Per test k (1, 2, ... in the order of confining_pa; the first seed's): "peak_k" and "end_k",
    // displacements from the start of that test's loading.
    std::vector<ParticleSnapshot> snapshots;
};

void validate(const BiaxialDef& def);  // throws InputError naming the field
BiaxialResult run_biaxial(const BiaxialDef& def, const RunContext& ctx);
std::uint64_t estimate_biaxial_steps(const BiaxialDef& def);

}  // namespace demcal
