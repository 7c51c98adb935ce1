#pragma once
// The platen rig shared by the static tests (`ucs`, `biaxial`, `brazilian`): the loading world
// built from a generated specimen, the two frictionless platens, their ramped approach at a
// strain rate, and the lateral-strain instruments (gauge particles, measurement circle).
//
// Design note. Each scene writes its own loading loop (UCS stops on the stress drop, biaxial
// servoes its side walls, Brazilian watches the platen force) from these parts, so the parts
// hold no loop of their own. `Packing::reference` lets a calibration change the
// micro-parameters without re-packing: the packing is generated once with the Table 3.1 model
// (same box, disks, seed, strength scatter relative to the mean), and the wanted model is
// applied to it (contacts re-mixed, each bond's strengths scaled by wanted mean / reference
// mean). The packing's locked-in stress (sigma_0 ~ 0.1 MPa) then is that of the reference
// stiffness, a 0.1 %-of-UCS effect, while a re-pack per trial would add the packing noise of a
// new seed (several % in UCS) to every Newton step. Rejected: re-seeding bonds per trial (the
// same noise), and making it the default (a plain `ucs` reproduces genesis with its own model).

#include <cstdint>
#include <string>
#include <vector>

#include "core/run_context.h"
#include "core/validation.h"
#include "core/scenes/genesis_scene.h"
#include "core/scenes/specimen.h"
#include "core/engine/world.h"

namespace demcal {

enum class Packing { own, reference };
const char* to_string(Packing p);

// Axis-aligned extent of a set of disks (their outer edges) [m].
struct Extent {
    double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
    double width() const { return x_hi - x_lo; }
    double height() const { return y_hi - y_lo; }
};
Extent extent_of(const Bodies& b);

// The specimen genesis packs for `def` under `packing` (the def itself, or the reference).
SpecimenDef packing_def(const SpecimenDef& def, Packing packing);

struct RigSpecimen {
    World world;
    SpecimenStats stats;
    double genesis_wall_s = 0.0;  // [s] 0 when the packing came from a cache
    std::vector<std::string> warnings;
};

struct RigSettings {
    double local_damping = 0.7;    // [-] alpha during loading
    double density_scale = 1.0;    // [-] mass multiplier (see UcsDef)
    double timestep_safety = 0.8;  // [-]
    Packing packing = Packing::own;
};

// The packing for `def` under `packing`, generated or from the cache, its bonds' strengths
// scaled to def's means when it is the reference packing.
struct Packed {
    Specimen specimen;
    double genesis_wall_s = 0.0;  // [s] 0 when it came from a cache
};
Packed pack_specimen(const SpecimenDef& def, Packing packing, const RunContext& ctx, double progress_lo,
                     double progress_hi);

// Generates (or fetches) the packing and builds the loading world with def.model, local damping
// and the mass scale applied. Genesis progress maps to [progress_lo, progress_hi] of ctx's.
RigSpecimen load_specimen(const SpecimenDef& def, const RigSettings& settings, const RunContext& ctx,
                          double progress_lo, double progress_hi);
// The same from a given packing (from pack_specimen, or a disk carved from one).
RigSpecimen load_specimen(const Specimen& packing, const SpecimenDef& def, const RigSettings& settings);

// Appends the bottom (index `first`) and top (first + 1) platens touching the extent: frictionless,
// of effective modulus emod, wider than the specimen by its width on each side so that its
// bulging stays on them. The caller refreshes the world.
void add_platens(World& w, const Extent& e, double emod);

// The platens' approach: each moves at half the relative speed strain_rate x h0, ramped linearly
// from zero over ramp_fraction x (max_strain / strain_rate).
struct PlatenDrive {
    double v_full = 0.0;  // [m/s] each platen
    double t_ramp = 0.0;  // [s]
    double ramp_strain = 0.0;  // [-] axial strain at the end of the ramp
    double speed(double t) const { return t_ramp > 0.0 ? v_full * std::min(1.0, t / t_ramp) : v_full; }
};
PlatenDrive platen_drive(double strain_rate, double ramp_fraction, double max_strain, double h0);
// Sets the platens' velocities (walls bottom, bottom + 1) for the next step of w, starting at t0.
void drive_platens(World& w, std::size_t bottom, const PlatenDrive& d, double t0 = 0.0);

// The checks of the platen loading every static test has: UcsDef, BiaxialDef and BrazilianDef
// hold these members under the same names (a template so that each def keeps its own flat,
// documented fields). Throws InputError naming the field.
template <class Def>
void validate_loading(const Def& d) {
    using check::require;
    check::positive(d.platen_emod, "/platen_emod");
    require(std::isfinite(d.strain_rate) && d.strain_rate > 0.0 && d.strain_rate <= 100.0, "/strain_rate",
            "must be in (0, 100] 1/s", d.strain_rate);
    require(std::isfinite(d.ramp_fraction) && d.ramp_fraction >= 0.0 && d.ramp_fraction <= 0.5, "/ramp_fraction",
            "must be in [0, 0.5]", d.ramp_fraction);
    require(std::isfinite(d.local_damping) && d.local_damping >= 0.0 && d.local_damping < 1.0, "/local_damping",
            "must be in [0, 1)", d.local_damping);
    require(std::isfinite(d.stop_fraction) && d.stop_fraction > 0.0 && d.stop_fraction < 1.0, "/stop_fraction",
            "must be in (0, 1)", d.stop_fraction);
    require(std::isfinite(d.max_strain) && d.max_strain > 0.0 && d.max_strain <= 0.2, "/max_strain",
            "must be in (0, 0.2]", d.max_strain);
    require(d.history_interval >= 1 && d.history_interval <= 100000, "/history_interval", "must be in [1, 100000]",
            d.history_interval);
    require(std::isfinite(d.density_scale) && d.density_scale >= 1.0 && d.density_scale <= 1e8, "/density_scale",
            "must be in [1, 1e8]", d.density_scale);
    require(std::isfinite(d.timestep_safety) && d.timestep_safety > 0.0 && d.timestep_safety <= 1.0,
            "/timestep_safety", "must be in (0, 1]", d.timestep_safety);
    require(d.seeds.size() <= 64, "/seeds", "at most 64 seeds", static_cast<double>(d.seeds.size()));
}

// The loading world's timestep [s], estimated before genesis for sizing jobs: the critical step
// of the specimen's smallest disk with loading_coordination bonded neighbours of its size
// (core/engine/timestep_estimate.h), its mass scaled by density_scale, times timestep_safety.
// Four neighbours: the packings' mean coordination is 3.6-4 and the smallest disks, which set
// the step, have the fewest; measured on the fast specimens (tests/core/test_static.cpp) the
// estimate is within 5 % of the world's step of ucs, biaxial and brazilian (their bigger
// neighbours are softer, their platen contacts stiffer: the two nearly cancel).
constexpr int loading_coordination = 4;
double estimate_loading_timestep(const SpecimenDef& specimen, double density_scale, double timestep_safety);
// Loading steps to reach `strain` at strain_rate, per seed, with the estimated step.
template <class Def>
double estimate_loading_steps(const Def& d, double strain) {
    return strain / d.strain_rate / estimate_loading_timestep(d.specimen, d.density_scale, d.timestep_safety);
}

// Gauge particles: the outermost disks of a mid-height band (20 % of the height) on each face.
class GaugePair {
public:
    GaugePair(const World& w, const Extent& e, double d_max);
    bool usable() const { return !left_.empty() && !right_.empty() && gauge0_ > 0.0; }
    std::size_t size_left() const { return left_.size(); }
    std::size_t size_right() const { return right_.size(); }
    double lateral_strain(const World& w) const;  // [-] extension positive

private:
    double separation(const World& w) const;
    std::vector<std::uint32_t> left_, right_;
    double gauge0_ = 0.0;
};

// The measurement circle: sym(L) integrated every step, L the least-squares velocity gradient of
// the disks inside the circle (PFC's measure logic, physics.md §4).
class MeasurementCircle {
public:
    MeasurementCircle(const World& w, Vec2 centre, double radius);
    std::size_t size() const { return members_.size(); }
    void integrate(const World& w);
    double exx() const { return exx_; }  // [-] extension positive
    double eyy() const { return eyy_; }

private:
    std::vector<std::uint32_t> members_;
    double exx_ = 0.0, eyy_ = 0.0;
};

}  // namespace demcal
