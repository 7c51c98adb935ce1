#pragma once
// Scene `wave`: the paper's elastic P-wave test (physics.md §5, SPEC §4.3).
//
// A bonded model, local damping 0 and no density scaling by default, a 1 - cos velocity
// pulse v(t) = V0/2 (1 - cos 2 pi f t), 0 <= t <= 1/f, entering at the source end, a Lysmer
// viscous boundary F = -xi rho C v 2r (normal) and -eta rho C_s v 2r (shear) at the far end, and
// gauges L1..Ln along the propagation line and S1..Sm across it.
//
// Geometry, chosen by what the scene requires:
//   chain  a 1D row of bonded disks — verification against the exact chain dispersion (§5.4);
//   strip  a long strip with periodic sides — the same plane wave as the block at a fraction of
//          the disks (the default of `standard`);
//   block  the paper's 8 m x 6 m block with free sides (`paper`).
// Internally the wave travels along +y (the engine is periodic in x); results speak of the
// propagation direction ("longitudinal", positions measured from the source), not of axes.
//
// Speed-for-accuracy knobs (SPEC §4.7, physics.md §2): `density_scale` (PFC's mass scaling) and
// `local_damping` (PFC's alpha) are explicit settings; each non-default value adds a warning
// saying what it does to C_p and eta, and the result reports the measured C_p beside the
// unscaled model's. Density scaling in PFC comes in two kinds: (a) uniform, every disk's mass and
// inertia times s (what `density_scale` does: C ~ 1/sqrt(s), the step ~ sqrt(s)); (b) per body,
// PFC's `timestep scale`, masses set from each disk's stiffness sum so that dt = 1: a
// quasi-static device whose inertia has no physical meaning (`density_scaling`, rejected here).
//
// Why a strip: at 100 Hz the wavelength (~50 m) is many times the model, a plane wave needs no
// lateral extent beyond a statistically representative width, and periodic sides remove the
// free-surface reflections of the block. The block stays available to reproduce the paper.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/engine/contact_model.h"
#include "core/engine/snapshot.h"
#include "core/fidelity.h"
#include "core/analysis/paper_formulas.h"
#include "core/run_context.h"
#include "core/scenes/specimen.h"

namespace demcal {

enum class WaveGeometry { chain, strip, block };
enum class WaveSource { velocity, stress };

// The wave model's packing when no preset chose one: the `standard` strip, 8 m x 0.5 m, D 30-50 mm.
inline SpecimenDef wave_specimen_defaults() {
    SpecimenDef s;
    s.width = 0.5;
    s.height = 8.0;
    s.d_min = 0.03;
    s.d_max = 0.05;
    return s;
}

struct WaveDef {
    Fidelity fidelity = Fidelity::standard;
    WaveGeometry geometry = WaveGeometry::strip;
    // The packing, in genesis's own definition: specimen.height is the model length along the
    // propagation direction [m] (the engine's y), specimen.width the width across it (strip,
    // block; a chain is one disk wide and uses d_max), d_min, d_max, porosity, density,
    // density_is_bulk, confining_stress (here also a static traction held on the source and far
    // ends during the wave; 0 = none, and genesis then packs at 0.1 MPa), model (the paper's
    // Table 3.1 with the wave's dp_nratio / dp_sratio; wave_specimen() drops the dashpots for
    // genesis) and seed. Its local_damping (0.7) is genesis's; periodic_x follows the geometry.
    SpecimenDef specimen = wave_specimen_defaults();
    double frequency = 100.0;          // [Hz] pulse frequency f (duration 1/f)
    double amplitude = 0.01;           // [m/s] peak particle velocity V0
    WaveSource source = WaveSource::velocity;
    double boundary_xi = 1.0;          // [-] normal correction of the viscous boundary (Eq. 3.2)
    double boundary_eta = 1.0;         // [-] shear correction
    std::optional<double> boundary_cp; // [m/s] C_p for the boundary; default: C_p from the
                                       // arrivals of a short probe run
    std::optional<double> boundary_cs; // [m/s] C_s; default C_p / sqrt(3)
    std::vector<double> gauges;        // [m] L-gauge distances from the source; default 1..7 m
                                       // scaled to the length (the paper's L1..L7)
    int transverse_gauges = 6;         // S1..Sn across the propagation line at mid-length
    double gauge_radius = 0.0;         // [m] 0 = 1.5 d_max (a chain gauge is one disk)
    double duration = 0.0;             // [s] 0 = automatic (pulse + 1.5 transits)
    double sample_interval = 0.0;      // [s] 0 = automatic (resolves the arrival-time differences)
    double timestep_safety = 0.8;      // [-]
    std::optional<double> timestep;    // [s] override
    double local_damping = 0.0;        // [-] PFC's alpha during the pulse (the paper: 0, its §2.1);
                                       // != 0 is allowed and warned (settling always uses 0.7)
    double density_scale = 1.0;        // [-] s: every disk's mass and inertia times s (uniform PFC
                                       // density scaling); != 1 is allowed and warned
    bool density_scaling = false;      // per-body scaling to dt = 1 (PFC timestep scale): rejected
    bool measure_cs = true;            // a shear-pulse probe measures C_s (strip, block)
    int settle_steps = 0;              // [steps] 0 = automatic when confining_stress > 0
    PaperInputs paper;                 // bare inputs of the paper-compatible Eq. 2.13
    double paper_eta0 = 0.042;         // [-] eta_0 of Eq. 3.6 when no beta_n = 0 run is at hand
    std::vector<double> snapshot_times;  // [s] after the pulse starts: particle snapshots "t1", ...
};

// Applies a fidelity preset (geometry, size, particle size); the JSON layer applies it first and
// the user's explicit keys after it.
WaveDef wave_preset(Fidelity f);

// The packing genesis makes for a strip or block (the sides periodic for a strip).
SpecimenDef wave_specimen(const WaveDef& d);

struct GaugeHistory {
    std::string name;                  // "L1".., "S1"..
    double position = 0.0;             // [m] along the propagation direction from the source
    double offset = 0.0;               // [m] across it, from the centre line
    std::size_t disks = 0;             // disks averaged
    std::vector<double> v_long;        // [m/s] velocity along the propagation direction
    std::vector<double> v_trans;       // [m/s] across it
    std::optional<double> arrival_s;   // [s] first arrival (10 % of the peak)
    double peak_m_s = 0.0;             // [m/s]
};

struct WaveTheory {
    double paper_eq_2_13 = 0.0;        // [-] paper-compatible (bare numbers; a rate in SI)
    double paper_eq_3_6 = 0.0;         // [-] with eta0 = paper_eta0
    double kv_tau_s = 0.0;             // [s] Kelvin-Voigt retardation time, energy-weighted
    double kv_alpha_per_m = 0.0;       // [1/m] at the pulse's RMS frequency
    double kv_eta_energy = 0.0;        // [-] spectrum-weighted prediction over the mean spacing
    double kv_q = 0.0;                 // [-] at the RMS frequency
    std::optional<double> chain_eta_energy;  // [-] exact chain dispersion (chain geometry only)
    // Per adjacent L pair, from the source spectrum carried to each gauge's distance:
    // 1 - I(x_k+1) / I(x_k), I(x) = int |V(w)|^2 exp(-2 alpha(w) x) dw.
    std::vector<double> kv_eta_energy_pairs;
    std::vector<double> chain_eta_energy_pairs;  // chain geometry only
    // Per adjacent L pair, on the spectrum the pair's first gauge recorded (predicted_eta_recorded):
    // the pulse that passes the pair, with what scattering and the dashpots took on the way.
    // Their mean is the estimator to hold the measured eta_energy_mean against. Empty / unset
    // when a gauge recorded no motion.
    std::vector<double> kv_eta_energy_at_gauges_pairs;
    std::optional<double> kv_eta_energy_at_gauges;  // [-] mean of the pairs
    double beta_chain = 0.0;           // [-] dashpot ratio relative to the particle mass
    double normal_energy_share = 1.0;  // [-] share of the wave's contact strain energy in normal springs
    double kv_tau_n_per_unit_dp_nratio_s = 0.0;  // [s] tau_n / dp_nratio: the normal retardation
                                                // time of dp_nratio = 1 (tau_n = beta_n * this)
};

struct WaveDiagnostics {
    double particles_per_wavelength = 0.0;  // [-] shortest wavelength of interest / mean diameter
    double wavelength_over_length = 0.0;    // [-] dominant wavelength / model length
    double cutoff_frequency_hz = 0.0;       // [Hz] lattice cut-off omega_0 / pi
    double overdamped_beta_n = 0.0;         // [-] dp_nratio above which short waves are overdamped
    double reflected_energy_fraction = 0.0; // [-] energy left in the model after the pulse
    double impedance_mismatch_energy = 0.0; // [-] ((Cb - Cp)/(Cb + Cp))^2
    double contacts_opened_fraction = 0.0;  // [-] touching contacts that opened during the wave
    double energy_input_j = 0.0;            // [J] work done by the source
    double energy_dashpot_j = 0.0;          // [J] dissipated by the contact dashpots
    double energy_absorbed_j = 0.0;         // [J] taken by the viscous boundary
    double energy_slip_j = 0.0;             // [J] dissipated by frictional slip at contacts
    double energy_ledger_residual = 0.0;    // [-] |balance - initial| / input
    double ambient_velocity_m_s = 0.0;      // [m/s] largest gauge velocity when the pulse started
    // The integrator's own energy error: (ledger balance after - before) / energy input, signed
    // (> 0: energy created, "numerical heating"). issue 10: must stay below 10 % of |eta|.
    double numerical_energy_error = 0.0;    // [-]
    // Energy share of the backward (reflected) wave at the L gauges, from separating the first
    // and last gauge's histories into a forward and a backward wave of speed C_p (lossless,
    // non-dispersive between them; attenuation leaks in at order eta^2).
    double reflected_share_at_gauges = 0.0; // [-]
    // How much the interference of those two waves can change int v^2 between two gauges,
    // 4 sqrt(R (1 - R)) for a reflected share R, as a fraction of int v^2.
    double superposition_bound = 0.0;       // [-]
    // Spread (sd / mean) of int v^2 over the S gauges, which sit at one distance from the
    // source: what lateral heterogeneity alone does to a gauge's energy.
    double transverse_energy_spread = 0.0;  // [-]
    std::optional<double> cp_unscaled_m_s; // [m/s] C_p of the same model at density_scale 1
};

struct WaveResult {
    double dp_nratio = 0.0;            // [-] as run
    double dp_sratio = 0.0;            // [-]
    std::size_t particles = 0;
    double genesis_wall_s = 0.0;       // [s] generating the packing in this run (0: from a cache)
    std::vector<std::string> specimen_warnings;  // genesis's about the packing, once (not in warnings)
    double bulk_density = 0.0;         // [kg/m^3]
    double timestep_s = 0.0;
    std::uint64_t steps = 0;
    double sample_interval_s = 0.0;
    double boundary_cp_m_s = 0.0;      // [m/s] C used by the viscous boundary
    std::optional<double> impedance_c_m_s;  // [m/s] source force / (velocity rho W) before the first
                                            // reflection returns: the impedance near the source
    std::optional<double> cp_m_s;      // [m/s] measured from the L-gauge arrivals
    std::optional<double> cs_m_s;      // [m/s] from the L gauges' transverse arrivals of a shear
                                       // pulse (a probe pass; measure_cs)
    std::vector<double> eta_peak_pairs;    // [-] Eq. 3.5 per adjacent L pair
    std::vector<double> eta_energy_pairs;  // [-] Eq. 2.12 per adjacent L pair
    double eta_peak_mean = 0.0;
    double eta_energy_mean = 0.0;
    double mean_spacing_m = 0.0;
    double alpha_per_m = 0.0;          // [1/m] from eta_energy_mean
    double q = 0.0;                    // [-] at the RMS frequency
    WaveTheory theory;
    WaveDiagnostics diagnostics;
    std::vector<GaugeHistory> gauges;
    std::vector<ParticleSnapshot> snapshots;  // at def.snapshot_times; displacements from the pulse start
    std::vector<std::string> warnings;
};

// Throws InputError naming the field.
void validate(const WaveDef& def);
// Rough size of a run [particle-steps] from its definition alone, without genesis (for the
// server's job-size cap): the disks a packing of this porosity holds, times the steps of the
// probe pass (when one is needed), the settling and the pulse, at the timestep
// estimate_critical_timestep gives for the smallest disk with five bonded neighbours.
double estimate_wave_cost(const WaveDef& def);
WaveResult run_wave(const WaveDef& def, const RunContext& ctx);

}  // namespace demcal
