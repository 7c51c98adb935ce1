#include "core/engine/plausibility.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace demcal {

namespace {

std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// Rock's ranges: moduli 1e8 ... 1e12 Pa, strengths 1e5 ... 1e9 Pa.
constexpr double rock_modulus_lo = 1e8, rock_modulus_hi = 1e12;
constexpr double rock_strength_lo = 1e5, rock_strength_hi = 1e9;

}  // namespace

std::string likely_pascal_unit(double value, double lo, double hi) {
    struct Unit {
        const char* name;
        double factor;
    };
    for (const Unit u : {Unit{"GPa", 1e9}, Unit{"MPa", 1e6}, Unit{"kPa", 1e3}}) {
        const double pa = value * u.factor;
        if (pa >= lo && pa <= hi) return num(value) + " " + u.name + " = " + num(pa);
    }
    return "";
}

void check_plausible_modulus(double value, const std::string& field, UnusualInputs& out) {
    if (!(value < min_plausible_modulus)) return;
    const std::string name = field.substr(field.find_last_of('/') + 1);
    const std::string unit = likely_pascal_unit(value, rock_modulus_lo, rock_modulus_hi);
    out.push_back({field, name + " = " + num(value) + " Pa is implausible for rock (a modulus below " +
                              num(min_plausible_modulus) + " Pa)" +
                              (unit.empty() ? std::string(": moduli are in Pa") : ": did you mean " + unit + "?")});
}

void check_plausible_strength(double value, const std::string& field, UnusualInputs& out) {
    if (!(value < min_plausible_strength)) return;
    const std::string name = field.substr(field.find_last_of('/') + 1);
    const std::string unit = likely_pascal_unit(value, rock_strength_lo, rock_strength_hi);
    out.push_back({field, name + " = " + num(value) + " Pa is implausible for rock (a strength below " +
                              num(min_plausible_strength) + " Pa)" +
                              (unit.empty() ? std::string(": strengths are in Pa") : ": did you mean " + unit + "?")});
}

UnusualInputs unusual_model_inputs(const ContactModelDef& m, const std::string& p) {
    UnusualInputs out;
    check_plausible_modulus(m.linear.emod, p + "/emod", out);
    if (m.kind != ContactModelKind::linearpbond) return out;
    check_plausible_modulus(m.bond.pb_emod, p + "/pb_emod", out);
    check_plausible_strength(m.bond.pb_ten, p + "/pb_ten", out);
    check_plausible_strength(m.bond.pb_coh, p + "/pb_coh", out);
    const double hi = std::max(m.linear.emod, m.bond.pb_emod), lo = std::min(m.linear.emod, m.bond.pb_emod);
    if (lo > 0.0 && hi / lo > max_plausible_modulus_ratio) {
        const bool emod_low = m.linear.emod < m.bond.pb_emod;
        out.push_back({p + (emod_low ? "/emod" : "/pb_emod"),
                       "emod = " + num(m.linear.emod) + " Pa and pb_emod = " + num(m.bond.pb_emod) + " Pa differ by " +
                           num(hi / lo) + "x (more than " + num(max_plausible_modulus_ratio) +
                           "x; they describe the same grains): is one of them in GPa or MPa instead of Pa?"});
    }
    return out;
}

void check_plausible_confinement(double stress, const std::string& field, const ContactModelDef& m,
                                 UnusualInputs& out) {
    const double limit = max_plausible_confinement * m.linear.emod;
    if (!(stress > limit)) return;
    const std::string name = field.substr(field.find_last_of('/') + 1);
    out.push_back({field, name + " = " + num(stress) + " Pa exceeds " + num(max_plausible_confinement) +
                              " x emod = " + num(limit) + " Pa: the packing would be squeezed by more than ~0.1 %; "
                              "check the units (stresses and moduli in Pa: 10 MPa = 1e7, 55 GPa = 5.5e10)"});
}

std::string likely_blowup_cause(const ContactModelDef& model, double dt, double dt_critical, bool overridden) {
    if (dt_critical > 0.0 && dt > dt_critical)
        return std::string("likely cause: the timestep ") + num(dt) + " s exceeds the stability estimate " +
               num(dt_critical) + " s" + (overridden ? " (the timestep override is too large: remove it or lower it)" : "");
    const UnusualInputs unusual = unusual_model_inputs(model, "");
    if (!unusual.empty()) return "likely cause: a unit mistake: " + unusual.front().message;
    return "likely cause: a stiffness the timestep estimate does not see (overlapping disks, a wall or platen "
           "driven into the packing, a stiff wall modulus); lower timestep_safety";
}

}  // namespace demcal
