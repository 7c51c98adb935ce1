#pragma once
// Plausibility of a rock model's inputs (issue 15): values a validator accepts (they are finite,
// positive and inside the hard bounds of the descriptor tables) but that no rock has, and that
// almost always mean a unit mistake -- `emod: 55` meant as GPa runs silently, because the bonds'
// 55 GPa carry the packing, and `pb_ten: 70` meant as MPa gives a UCS of a few kPa.
//
// The checks are pure functions over the core's definitions; the io layer refuses a job with
// findings (HTTP 422, demcal-run exit 2) unless it sets `allow_unusual`, and then copies them to
// the result's warnings. Thresholds (issue 15): moduli < 1e6 Pa (the softest rocks are ~1e8 Pa),
// strengths < 1e4 Pa (weak rocks hold ~1e5 Pa), emod and pb_emod more than 1e3 x apart (the two
// carry the same grains), a confining stress above 1e-3 x the contact modulus (the packing would
// be squeezed by more than ~0.1 %).
//
// Not applied to the `custom` scene: it is the engine's verification scene, where toy materials
// are the point.

#include <string>
#include <vector>

#include "core/engine/contact_model.h"

namespace demcal {

struct UnusualInput {
    std::string field;    // JSON-pointer-like path, e.g. "/emod"
    std::string message;  // the value, why it is unusual, and the likely mistake
};
using UnusualInputs = std::vector<UnusualInput>;

inline constexpr double min_plausible_modulus = 1e6;      // [Pa]
inline constexpr double min_plausible_strength = 1e4;     // [Pa]
inline constexpr double max_plausible_modulus_ratio = 1e3;  // [-] emod vs pb_emod
inline constexpr double max_plausible_confinement = 1e-3;   // [-] confining stress / modulus

// "55 GPa = 5.5e+10" when value [Pa] read in a larger unit lands in [lo, hi] Pa; "" otherwise.
std::string likely_pascal_unit(double value, double lo, double hi);

// A modulus [Pa] (emod, pb_emod, a platen's) below min_plausible_modulus.
void check_plausible_modulus(double value, const std::string& field, UnusualInputs& out);
// A strength [Pa] (pb_ten, pb_coh) below min_plausible_strength.
void check_plausible_strength(double value, const std::string& field, UnusualInputs& out);
// The contact model: its moduli, strengths (bonded models) and emod vs pb_emod.
UnusualInputs unusual_model_inputs(const ContactModelDef& model, const std::string& prefix);
// A confining stress [Pa] above max_plausible_confinement x the model's linear modulus.
void check_plausible_confinement(double stress, const std::string& field, const ContactModelDef& model,
                                 UnusualInputs& out);

// Why an explicit run blew up, from what the world knows: the timestep against its stability
// estimate, implausible moduli (a unit mistake), else the stiffness of overlapping disks or a
// wall driven into the packing. One sentence for a RunError.
std::string likely_blowup_cause(const ContactModelDef& model, double dt, double dt_critical,
                                bool timestep_overridden);

}  // namespace demcal
