#pragma once
// Composite `calibrate_static`: micro-parameters from target macro-properties (SPEC §4.6) --
// the PFC user's UCS / biaxial / Brazilian calibration loop, done by the program.
//
// Like `calibrate` (scene_calibrate.h) it is a plan over finished runs: given the measurements
// of the trials done so far it names the next trial's child runs or returns the result, so the
// same code drives it in demcal-run and on the server's worker pool. Nothing here simulates.
//
// Method. Unknowns x = ln(free parameters), equations y(x) = y* with y = (ln UCS, ln E, nu,
// phi [deg], ln sigma_t) for the targets given. Trial 0 runs the starting parameters. Each next
// trial is a damped Gauss-Newton step from the best trial so far, x_next = x_best + dx, with
//   J   the Jacobian: the scaling laws (below) as the prior, corrected by least squares to the
//       differences between the trials already run (a Broyden-like update that uses them all),
//   dx  = -(J' W J + mu I)^-1 J' W r  (W = 1/tol^2 per target, mu small: the minimum-norm step
//       when there are more parameters than targets), each |dx_j| <= ln 2, halved for every
//       trial since the best one that made things worse, and clamped to the bounds.
// Scaling laws (the prior, exact for a quasi-static bonded assembly): E ∝ emod at fixed ratios,
// strengths ∝ pb_ten, pb_coh (UCS split between them, sigma_t on pb_ten), nu from kratio by the 2D
// uniform-strain estimate d nu / d ln kappa = 4 kappa / (3 kappa + 1)^2; phi (measured slopes, not
// laws: the .cpp) rising with pb_fa, fric and the cohesion / tension ratio pb_coh / pb_ten, which
// decides whether bonds fail in tension (high phi, pb_fa inert) or in shear. So the first step is the scaling-law step, and the runs then correct what the laws miss.
// Stop: every target within its tolerance (`converged`); max_runs trials (`exhausted`); or a step
// that cannot move because every parameter the missing targets depend on sits at its bound, or
// no free parameter moves them (`unreachable`, with the reason).
// Children per trial: for each seed, a `ucs` (if UCS, E or nu is a target), a `biaxial` (phi)
// and a `brazilian` (sigma_t), all on the reference packing (platen_rig.h) so that a trial's
// change of micro-parameters is not mixed with a change of packing; targets compare against the
// mean over the seeds.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scenes/calibration_status.h"
#include "core/scenes/scene_biaxial.h"
#include "core/scenes/scene_brazilian.h"
#include "core/scenes/scene_ucs.h"

namespace demcal {

// The macro-properties a calibration can aim at (a closed set; one table in the .cpp).
enum class StaticProperty { ucs_pa, youngs_pa, poisson, friction_angle_deg, tensile_strength_pa };
constexpr std::size_t static_property_count = 5;
const char* to_string(StaticProperty p);

// The micro-parameters it can move. emod moves emod and pb_emod together, kratio kratio and
// pb_kratio, pb_ten and pb_coh their standard deviations with them (fixed scatter ratio).
enum class MicroParameter { emod, kratio, pb_ten, pb_coh, pb_fa, fric };
constexpr std::size_t micro_parameter_count = 6;
const char* to_string(MicroParameter p);

struct StaticTarget {
    StaticProperty property = StaticProperty::ucs_pa;
    double value = 0.0;      // [Pa], [-] or [deg] as the property
    double tolerance = 0.0;  // relative for ucs, E, sigma_t (0.02 = 2 %); absolute for nu and phi [deg]
};
// Defaults: 2 % for strengths and E, 0.01 for nu, 1 deg for phi.
double default_tolerance(StaticProperty p);

struct FreeParameter {
    MicroParameter parameter = MicroParameter::emod;
    double min = 0.0, max = 0.0;  // bounds, in the parameter's unit
};
// The default set (emod, kratio, pb_ten, pb_coh, pb_fa) with wide physical bounds.
std::vector<FreeParameter> default_free_parameters();

struct CalibrateStaticDef {
    UcsDef ucs;              // the UCS test; its specimen's model holds the starting micro-parameters
    BiaxialDef biaxial;      // the biaxial test for phi (its specimen is taken from ucs)
    BrazilianDef brazilian;  // the Brazilian test for sigma_t (its disks and model from ucs)
    std::vector<StaticTarget> targets;
    std::vector<FreeParameter> free = default_free_parameters();
    int max_runs = 10;       // trials (parameter sets run), the starting one included
    std::vector<std::uint64_t> seeds;  // empty = the specimen's seed
};

void validate(const CalibrateStaticDef& def);  // throws InputError naming the field

// The macro-properties one trial measured (mean over its seeds); unset = not measured.
struct StaticMeasurement {
    std::array<std::optional<double>, static_property_count> value;
    std::array<std::optional<double>, static_property_count> sd;  // over the seeds (n > 1)
};

// One child run of a trial, and what it measured.
enum class StaticTest { ucs, biaxial, brazilian };
struct StaticChild {
    StaticTest test = StaticTest::ucs;
    UcsDef ucs;
    BiaxialDef biaxial;
    BrazilianDef brazilian;
};
struct StaticOutcome {
    StaticTest test = StaticTest::ucs;
    double ucs_pa = 0.0, youngs_pa = 0.0, poisson = 0.0;  // ucs
    std::optional<double> friction_angle_deg;             // biaxial (none without an envelope)
    double tensile_strength_pa = 0.0;                     // brazilian
};

struct StaticTrial {
    std::vector<double> parameters;  // values of def.free, in order
    StaticMeasurement measured;
};


struct CalibrateStaticResult {
    CalibrationStatus status = CalibrationStatus::running;
    std::string reason;
    ContactModelDef model;               // the best trial's micro-parameters (all of them)
    std::vector<double> parameters;      // its values of def.free
    StaticMeasurement achieved;          // its macro-properties
    int iterations = 0;                  // trials measured
    int children = 0;                    // child runs finished
    std::vector<StaticTrial> history;
};

struct CalibrateStaticPlan {
    std::vector<StaticChild> next;  // child runs to start now (empty: wait, or finished)
    CalibrateStaticResult result;   // so far / final
};

// Given the outcomes of the children finished so far (in the order this function asked for them),
// the next children or the result. Deterministic: replaying the same outcomes gives the same plan.
CalibrateStaticPlan calibrate_static_plan(const CalibrateStaticDef& def, const std::vector<StaticOutcome>& done);

// The model of a trial: the starting model with the free parameters set.
ContactModelDef trial_model(const CalibrateStaticDef& def, const std::vector<double>& parameters);

}  // namespace demcal
