// The biaxial and Brazilian scenes on the fast specimens. The *Slow* cases run in one process
// (ONE_PROCESS in CMakeLists.txt) so that the runs below are shared between the tests that read them.
//
// Loading at strain_rate 1 1/s instead of the paper's 0.05: on the fast UCS specimen the peak and
// E change by < 0.1 % between the two rates (measured: 121.0 vs 121.0 MPa, 76.65 vs 76.63 GPa),
// and every test checks the kinetic / strain energy ratio at the peak, so the runs are
// quasi-static at a twentieth of the cost.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/scenes/scene_biaxial.h"
#include "core/scenes/scene_brazilian.h"
#include "core/scenes/scene_ucs.h"

using namespace demcal;

namespace {

BiaxialDef fast_biaxial() {
    BiaxialDef d = biaxial_preset(Fidelity::fast);
    d.strain_rate = 1.0;
    d.confining_pa = {1e6, 10e6};
    return d;
}

// Runs shared between tests, by a name for the variant.
const BiaxialResult& biaxial(const std::string& variant) {
    static std::map<std::string, BiaxialResult> runs;
    auto it = runs.find(variant);
    if (it != runs.end()) return it->second;
    BiaxialDef d = fast_biaxial();
    // Shear-governed bonds (cohesion well below the tensile strength), confinements far apart:
    // the bond friction angle pb_fa then sets how the strength grows with sigma_3.
    if (variant.starts_with("shear")) {
        d.specimen.model.bond.pb_coh = 20e6;
        d.confining_pa = {1e6, 20e6};
        d.specimen.model.bond.pb_fa = variant == "shear pb_fa 10" ? 10.0 : 50.0;
    }
    // Table 3.1's tension-governed bonds (pb_coh / pb_ten = 2.1, pb_fa 30) over the shear
    // variants' confinements.
    if (variant == "tension") d.confining_pa = {1e6, 20e6};
    // Unbonded (granular): the contact friction alone holds the assembly together.
    if (variant.starts_with("granular")) {
        d.specimen.model.kind = ContactModelKind::linear;
        d.confining_pa = {1e6, 5e6};
        d.max_strain = 0.01;
        d.specimen.model.linear.fric = variant == "granular fric 0.2" ? 0.2 : 0.8;
    }
    const BiaxialResult r = run_biaxial(d, RunContext{});
    for (const auto& t : r.tests)
        std::printf("[ report ] biaxial %s, sigma_3 %.0f MPa: peak q %.2f MPa, E %.2f GPa, nu %.3f, sigma_3 error %.3f %%, "
                    "KE/SE %.2g, %llu + %llu steps, stop %s\n",
                    variant.c_str(), t.confining_pa * 1e-6, t.peak_deviator_pa * 1e-6, t.youngs_pa * 1e-9, t.poisson,
                    100 * t.sigma3_max_error, t.quasi_static_ratio, static_cast<unsigned long long>(t.confine_steps),
                    static_cast<unsigned long long>(t.steps), t.stop_reason.c_str());
    if (r.fit)
        std::printf("[ report ] biaxial %s: c %.2f MPa, phi %.2f deg, residual %.3g Pa\n", variant.c_str(),
                    r.fit->cohesion_pa * 1e-6, r.fit->friction_angle_deg, r.fit->residual_pa);
    return runs.emplace(variant, r).first->second;
}

double r_squared(const std::vector<double>& x, const std::vector<double>& y, std::size_t from) {
    double mx = 0, my = 0;
    const auto n = static_cast<double>(x.size() - from);
    for (std::size_t k = from; k < x.size(); ++k) {
        mx += x[k];
        my += y[k];
    }
    mx /= n;
    my /= n;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t k = from; k < x.size(); ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
        syy += (y[k] - my) * (y[k] - my);
    }
    return sxy * sxy / (sxx * syy);
}

// Brazilian runs shared between tests, by (pb_ten, seeds, rate).
const BrazilianResult& brazilian(double pb_ten, std::vector<std::uint64_t> seeds = {}, double rate = 1.0) {
    static std::map<std::tuple<double, std::vector<std::uint64_t>, double>, BrazilianResult> runs;
    const auto key = std::make_tuple(pb_ten, seeds, rate);
    if (auto it = runs.find(key); it != runs.end()) return it->second;
    BrazilianDef d = brazilian_preset(Fidelity::fast);
    d.strain_rate = rate;
    d.specimen.model.bond.pb_ten = pb_ten;
    // Cohesion far above the tensile strength: every bond fails in tension, so the strength of
    // the bonds that matter is pb_ten alone (scatter-free: pb_ten_sd = 0 by default).
    d.specimen.model.bond.pb_coh = 2e9;
    d.seeds = std::move(seeds);
    const BrazilianResult r = run_brazilian(d, RunContext{});
    std::printf("[ report ] brazilian pb_ten %.0f MPa: sigma_t %.3f MPa (F %.4g N/m, D %.2f mm, %zu disks), cracks %zu T "
                "/ %zu S (at peak %zu), KE/SE %.2g, %llu steps, stop %s\n",
                pb_ten * 1e-6, r.tensile_strength_pa * 1e-6, r.peak_force_n, r.diameter_m * 1e3, r.particles,
                r.cracks.broken_tension, r.cracks.broken_shear,
                r.cracks_at_peak.broken_tension + r.cracks_at_peak.broken_shear, r.quasi_static_ratio,
                static_cast<unsigned long long>(r.steps), r.stop_reason.c_str());
    return runs.emplace(key, r).first->second;
}

}  // namespace

TEST(Biaxial, BadParametersNameTheField) {
    BiaxialDef d = fast_biaxial();
    d.confining_pa = {1e6, -2e6};
    try {
        validate(d);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "/confining_pa/1");
    }
    d = fast_biaxial();
    d.servo_relaxation = 1.5;
    EXPECT_THROW(validate(d), InputError);
}

TEST(BiaxialSlow, SideWallsHoldSigma3Within1Percent) {
    const BiaxialResult& r = biaxial("base");
    ASSERT_EQ(r.tests.size(), 2u);
    for (const auto& t : r.tests) {
        EXPECT_LT(t.sigma3_max_error, 0.01) << "sigma_3 = " << t.confining_pa;
        EXPECT_LT(t.quasi_static_ratio, 1e-2);
        EXPECT_GT(t.peak_deviator_pa, 0.0);
    }
    // More confinement, more strength (the envelope's slope N_phi > 1).
    EXPECT_GT(r.tests[1].peak_deviator_pa + r.tests[1].confining_pa,
              r.tests[0].peak_deviator_pa + r.tests[0].confining_pa);
    ASSERT_TRUE(r.fit.has_value());
    EXPECT_GT(r.fit->friction_angle_deg, 0.0);
    EXPECT_LT(r.fit->residual_pa, 1e-6 * r.fit->ucs_pa);  // two points: the line is exact
}

TEST(BiaxialSlow, UnbreakableFrictionlessSpecimenIsElastic) {
    BiaxialDef d = fast_biaxial();
    d.confining_pa = {5e6};
    d.specimen.model.linear.fric = 0.0;
    d.specimen.model.bond.pb_ten = d.specimen.model.bond.pb_coh = 1e15;  // no bond can break
    d.max_strain = 1e-3;
    d.history_interval = 50;
    const BiaxialResult r = run_biaxial(d, RunContext{});
    const BiaxialTest& t = r.tests.at(0);
    EXPECT_EQ(t.stop_reason, "max_strain");
    EXPECT_EQ(t.cracks.broken_tension + t.cracks.broken_shear, 0u);
    // After the platen-speed ramp (1 % of the run) the deviator is a straight line in the strain.
    std::size_t from = 0;
    while (from < t.curve.axial_strain.size() && t.curve.axial_strain[from] < 0.05 * d.max_strain) ++from;
    const double r2 = r_squared(t.curve.axial_strain, t.curve.deviator_pa, from);
    std::printf("[ report ] elastic biaxial: R^2 %.6f over %zu samples, E %.2f GPa, nu %.3f, sigma_3 error %.3f %%\n", r2,
                t.curve.axial_strain.size() - from, t.youngs_pa * 1e-9, t.poisson, 100 * t.sigma3_max_error);
    EXPECT_GT(r2, 0.999);
    EXPECT_LT(t.sigma3_max_error, 0.01);
}

// On Table 3.1's bonds (tension-governed: pb_coh / pb_ten = 2.1, every UCS crack tensile) the peak
// envelope barely depends on fric or pb_fa; measured on the fast specimen at 1 and 10 MPa, fric 0.8
// gave phi 26.0 deg and pb_fa 50 gave 29.6 deg against 31.6 deg (previous engine; now 36.1 deg), inside the two-point envelope's
// noise (a 2 % change of one peak moves phi by ~3 deg). So each parameter is tested where it
// governs the peak: pb_fa on shear-governed bonds, fric on an unbonded assembly.
TEST(BiaxialSlow, FrictionAngleRisesWithPbFaWhereBondsFailInShear) {
    const BiaxialResult& lo = biaxial("shear pb_fa 10");
    const BiaxialResult& hi = biaxial("shear pb_fa 50");
    ASSERT_TRUE(lo.fit && hi.fit);
    // Noise floor of a two-point envelope over 1-20 MPa: a 2 % change of the 20 MPa peak
    // (~1.9 MPa) moves N_phi by 0.1 and phi by ~0.7 deg; measured: 20.0 -> 28.6 deg (31.6 -> 34.1
    // with the previous engine).
    EXPECT_GT(hi.fit->friction_angle_deg, lo.fit->friction_angle_deg + 1.0);
    EXPECT_GT(hi.tests[1].cracks_at_peak.broken_shear, 0u);  // shear failure is what pb_fa acts on
}

// Issue 11, Table 3.2: on Table 3.1's bonds phi came out ~36 deg and pb_fa barely moves it, since
// the bonds fail in tension. Why the cohesion / tension ratio moves it instead: a bond fails in
// shear when tau >= c - sigma tan(pb_fa), in tension when sigma >= pb_ten. With c >> pb_ten
// (ratio 2.1) tension governs; confinement closes the lateral tensile cracks that make the peak,
// so sigma_1 rises steeply with sigma_3 (high phi). Lowering c towards pb_ten brings shear
// failure in, whose strength rises with compression only by tan(pb_fa): phi falls towards what
// pb_fa sets. So phi is moved by the ratio (and then by pb_fa), and the ratio's direction is
// tested here: Table 3.1's ratio 2.1 at pb_fa 30 against ratio 0.29 at the larger pb_fa 50,
// both over 1-20 MPa (envelope noise ~0.7 deg, see above).
TEST(BiaxialSlow, FrictionAngleFallsWithTheCohesionToTensionRatio) {
    const BiaxialResult& tension = biaxial("tension");
    const BiaxialResult& shear = biaxial("shear pb_fa 50");
    ASSERT_TRUE(tension.fit && shear.fit);
    EXPECT_GT(tension.fit->friction_angle_deg, shear.fit->friction_angle_deg + 1.0);
    const BondCounts& t = tension.tests[1].cracks_at_peak;
    EXPECT_GT(t.broken_tension, t.broken_shear);  // tension governs Table 3.1's bonds
}

TEST(BiaxialSlow, FrictionAngleRisesWithFricInAnUnbondedAssembly) {
    const BiaxialResult& lo = biaxial("granular fric 0.2");
    const BiaxialResult& hi = biaxial("granular fric 0.8");
    ASSERT_TRUE(lo.fit && hi.fit);
    // Measured: 17.0 -> 33.3 deg (22.0 -> 31.6 with the previous engine), far above the envelope's noise (~1 deg, see above).
    EXPECT_GT(hi.fit->friction_angle_deg, lo.fit->friction_angle_deg + 3.0);
    EXPECT_LT(std::abs(lo.fit->cohesion_pa), 0.5e6);  // no bonds: (almost) no cohesion
}

// The disks a cut leaves hanging: one bond or none, a bonded chain that hangs on by one, and a
// bonded cluster apart from the main one. Only the four disks held by two or more bonds to the
// main cluster stay, with every contact among them (bonded or not), renumbered and sorted.
TEST(Brazilian, CutDiskDropsTheDisksHeldByFewerThanTwoBonds) {
    Specimen s;
    for (int k = 0; k < 10; ++k) s.bodies.add(0.01 * k, 0.0, 0.004, 2500.0);
    auto contact = [&](std::uint64_t i, std::uint64_t j, bool bonded) {
        s.contacts.key.push_back((i << 32) | j);
        s.contacts.config.emplace_back();
        ContactState st;
        if (bonded) st.bond = BondState::bonded;
        s.contacts.state.push_back(st);
    };
    // keys in ascending order, as a specimen keeps them
    contact(0, 1, true);
    contact(0, 2, true);
    contact(0, 3, true);
    contact(0, 4, true);   // 4 hangs on 0 and holds 9, which hangs on 4 alone
    contact(1, 2, true);
    contact(1, 3, false);  // unbonded, between kept disks: kept
    contact(1, 5, false);  // 5: no bond at all
    contact(2, 3, true);
    contact(4, 9, true);
    contact(6, 7, true);   // 6-7-8: every disk has two bonds, but a cluster apart
    contact(6, 8, true);
    contact(7, 8, true);
    const double x3 = s.bodies.x[3];
    EXPECT_EQ(drop_hanging_disks(s), 6u);
    ASSERT_EQ(s.bodies.size(), 4u);
    EXPECT_EQ(s.bodies.x[3], x3);
    EXPECT_EQ(s.stats.particles, 4u);
    const std::vector<std::uint64_t> keys = {1, 2, 3, (1ull << 32) | 2, (1ull << 32) | 3, (2ull << 32) | 3};
    EXPECT_EQ(s.contacts.key, keys);
    EXPECT_FALSE(s.contacts.bonded(4));  // the 1-3 contact, still unbonded
    EXPECT_EQ(drop_hanging_disks(s), 0u);  // nothing left to drop
}

TEST(Brazilian, BadParametersNameTheField) {
    BrazilianDef d = brazilian_preset(Fidelity::fast);
    d.diameter = 0.01;
    try {
        validate(d);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "/diameter");
    }
}

TEST(BrazilianSlow, TensileStrengthIsProportionalToPbTen) {
    // Proportional in the quasi-static limit: every force scales with the strengths, displacements
    // with strength / stiffness. What does not scale is the inertia (the platens keep their speed,
    // so the weaker disk fails twice as fast; at 1 1/s the ratio came out 2.16) and the packing's
    // locked-in stress (0.1 MPa, ~1 % of sigma_t here): hence a quarter of the rate.
    const BrazilianResult& a = brazilian(35e6, {}, 0.25);
    const BrazilianResult& b = brazilian(70e6, {}, 0.25);
    ASSERT_GT(a.tensile_strength_pa, 0.0);
    EXPECT_EQ(a.stop_reason, "post_peak");
    EXPECT_EQ(a.cracks.broken_shear, 0u);  // tension governs, as designed
    EXPECT_LT(a.quasi_static_ratio, 1e-2);
    EXPECT_LT(b.quasi_static_ratio, 1e-2);
    // A split. A crack across the diameter breaks about 0.6 bonds per mm here (Buffon: bonds per
    // area x mean bond length x 2/pi), some 23 over D; when the force has halved it has run from
    // the centre over half of D at least, past a bond per largest disk there: D / (2 d_max) = 7.5.
    // (A test loaded through a disk that one bond held stopped after breaking it: genesis version
    // 4's seed 1 before drop_hanging_disks, 1 crack and sigma_t 0.8 / 1.6 MPa.)
    const double d_max = brazilian_preset(Fidelity::fast).specimen.d_max;
    for (const BrazilianResult* r : {&a, &b}) {
        EXPECT_EQ(r->stop_reason, "post_peak");
        EXPECT_GE(static_cast<double>(r->cracks.broken_tension + r->cracks.broken_shear), 0.5 * r->diameter_m / d_max);
    }
    const double ratio = b.tensile_strength_pa / a.tensile_strength_pa;
    std::printf("[ report ] brazilian: doubling pb_ten multiplies sigma_t by %.4f\n", ratio);
    EXPECT_NEAR(ratio, 2.0, 0.05 * 2.0);
    // sigma_t = 2 F / (pi D t) with the measured F and D.
    EXPECT_NEAR(a.tensile_strength_pa, 2.0 * a.peak_force_n / (3.14159265358979 * a.diameter_m), 1e-9 * a.tensile_strength_pa);
}

TEST(BrazilianSlow, SeedSpreadIsTheMeanOfTheSeeds) {
    const BrazilianResult& both = brazilian(20e6, {1, 2});
    const BrazilianResult& two = brazilian(20e6, {2});
    ASSERT_TRUE(both.spread.has_value());
    EXPECT_EQ(both.spread->n, 2u);
    // The full result is the first seed's: with it and seed 2's alone the spread is exact (were it
    // seed 2's, the mean would differ unless the seeds agree, which they do not).
    ASSERT_NE(both.tensile_strength_pa, two.tensile_strength_pa);
    EXPECT_NEAR(both.spread->mean, 0.5 * (both.tensile_strength_pa + two.tensile_strength_pa), 1e-9 * two.tensile_strength_pa);
    EXPECT_NEAR(both.spread->sd, std::abs(both.tensile_strength_pa - two.tensile_strength_pa) / std::sqrt(2.0),
                1e-9 * two.tensile_strength_pa);
}

// The loading steps the job-size estimates count come from estimate_loading_timestep
// (platen_rig.h): within 5 % of the world's own step -- the measured spread over the three rigs
// was -1 % to +3 % -- where the hand formula it replaced was 57 % long.
TEST(StaticTimestepSlow, EstimateAgreesWithTheWorldsStep) {
    auto check = [](const char* what, const SpecimenDef& s, double actual) {
        const double est = estimate_loading_timestep(s, 1.0, 0.8);
        std::printf("[ report ] timestep %s: estimate %.4g s, world %.4g s (%+.1f %%)\n", what, est, actual,
                    100.0 * (est / actual - 1.0));
        EXPECT_NEAR(est, actual, 0.05 * actual) << what;
    };
    // The UCS rig: the fast packing with its platens (the loading world before the first step).
    const UcsDef u = ucs_preset(Fidelity::fast);
    RigSpecimen rig = load_specimen(u.specimen, RigSettings{}, RunContext{}, 0.0, 1.0);
    add_platens(rig.world, extent_of(rig.world.bodies()), u.platen_emod);
    rig.world.refresh();
    check("ucs", u.specimen, rig.world.timestep());
    check("biaxial", fast_biaxial().specimen, biaxial("base").timestep_s);
    check("brazilian", brazilian_preset(Fidelity::fast).specimen, brazilian(20e6, {1, 2}).timestep_s);
    // The mass scale: the step grows as its square root.
    EXPECT_NEAR(estimate_loading_timestep(u.specimen, 4.0, 0.8), 2.0 * estimate_loading_timestep(u.specimen, 1.0, 0.8),
                1e-12);
}
