// Composite `calibrate_static`: see scene_calibrate_static.h for the method.
//
// Design note. calibrate_static_plan replays the outcomes into trials (each trial's children are
// a fixed list, so the outcomes split into trials by count), then asks next_step() for the next
// parameter set. Everything is in log-parameters; the Jacobian is re-estimated from all trials at
// every step (no hidden state between calls: the server may call the plan in another process).

#include "core/scenes/scene_calibrate_static.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/validation.h"

namespace demcal {

namespace {

using check::num;
using check::require;

// One row per property: its name and whether it is fitted in log (strengths, E) or linear.
struct PropertyRow {
    StaticProperty property;
    const char* name;
    bool log_scale;
    double default_tolerance;
    StaticTest test;
};
constexpr std::array<PropertyRow, static_property_count> properties = {{
    {StaticProperty::ucs_pa, "ucs_pa", true, 0.02, StaticTest::ucs},
    {StaticProperty::youngs_pa, "youngs_pa", true, 0.02, StaticTest::ucs},
    {StaticProperty::poisson, "poisson", false, 0.01, StaticTest::ucs},
    {StaticProperty::friction_angle_deg, "friction_angle_deg", false, 1.0, StaticTest::biaxial},
    {StaticProperty::tensile_strength_pa, "tensile_strength_pa", true, 0.02, StaticTest::brazilian},
}};

const PropertyRow& row(StaticProperty p) { return properties[static_cast<std::size_t>(p)]; }

constexpr std::array<const char*, micro_parameter_count> parameter_names = {"emod",   "kratio", "pb_ten",
                                                                            "pb_coh", "pb_fa",  "fric"};

double get(const ContactModelDef& m, MicroParameter p) {
    switch (p) {
        case MicroParameter::emod: return m.linear.emod;
        case MicroParameter::kratio: return m.linear.kratio;
        case MicroParameter::pb_ten: return m.bond.pb_ten;
        case MicroParameter::pb_coh: return m.bond.pb_coh;
        case MicroParameter::pb_fa: return m.bond.pb_fa;
        case MicroParameter::fric: return m.linear.fric;
    }
    return 0.0;
}

// Sets p to v, moving its companions by the same factor (see the header).
void set(ContactModelDef& m, const ContactModelDef& base, MicroParameter p, double v) {
    const double f = v / get(base, p);
    switch (p) {
        case MicroParameter::emod: m.linear.emod = v; m.bond.pb_emod = base.bond.pb_emod * f; break;
        case MicroParameter::kratio: m.linear.kratio = v; m.bond.pb_kratio = base.bond.pb_kratio * f; break;
        case MicroParameter::pb_ten: m.bond.pb_ten = v; m.bond.pb_ten_sd = base.bond.pb_ten_sd * f; break;
        case MicroParameter::pb_coh: m.bond.pb_coh = v; m.bond.pb_coh_sd = base.bond.pb_coh_sd * f; break;
        case MicroParameter::pb_fa: m.bond.pb_fa = v; break;
        case MicroParameter::fric: m.linear.fric = v; break;
    }
}

const ContactModelDef& base_model(const CalibrateStaticDef& d) { return d.ucs.specimen.model; }

std::vector<std::uint64_t> seeds_of(const CalibrateStaticDef& d) {
    return d.seeds.empty() ? std::vector<std::uint64_t>{d.ucs.specimen.seed} : d.seeds;
}

bool wants(const CalibrateStaticDef& d, StaticTest t) {
    for (const auto& g : d.targets)
        if (row(g.property).test == t) return true;
    return false;
}

std::vector<StaticChild> trial_children(const CalibrateStaticDef& d, const std::vector<double>& x) {
    const ContactModelDef model = trial_model(d, x);
    std::vector<StaticChild> out;
    for (std::uint64_t seed : seeds_of(d)) {
        if (wants(d, StaticTest::ucs)) {
            StaticChild c;
            c.test = StaticTest::ucs;
            c.ucs = d.ucs;
            c.ucs.specimen.model = model;
            c.ucs.specimen.seed = seed;
            c.ucs.seeds.clear();
            c.ucs.packing = Packing::reference;
            out.push_back(c);
        }
        if (wants(d, StaticTest::biaxial)) {
            StaticChild c;
            c.test = StaticTest::biaxial;
            c.biaxial = d.biaxial;
            c.biaxial.specimen = d.ucs.specimen;
            c.biaxial.specimen.model = model;
            c.biaxial.specimen.seed = seed;
            c.biaxial.seeds.clear();
            c.biaxial.packing = Packing::reference;
            out.push_back(c);
        }
        if (wants(d, StaticTest::brazilian)) {
            StaticChild c;
            c.test = StaticTest::brazilian;
            c.brazilian = d.brazilian;
            c.brazilian.specimen = d.ucs.specimen;
            c.brazilian.specimen.width = c.brazilian.specimen.height = d.brazilian.diameter;
            c.brazilian.specimen.model = model;
            c.brazilian.specimen.seed = seed;
            c.brazilian.seeds.clear();
            c.brazilian.packing = Packing::reference;
            out.push_back(c);
        }
    }
    return out;
}

// The mean (and sd) over a trial's seeds of what its children measured.
StaticMeasurement measurement_of(const std::vector<StaticOutcome>& outcomes) {
    std::array<std::vector<double>, static_property_count> v;
    for (const auto& o : outcomes) {
        switch (o.test) {
            case StaticTest::ucs:
                v[0].push_back(o.ucs_pa);
                v[1].push_back(o.youngs_pa);
                v[2].push_back(o.poisson);
                break;
            case StaticTest::biaxial:
                if (o.friction_angle_deg) v[3].push_back(*o.friction_angle_deg);
                break;
            case StaticTest::brazilian: v[4].push_back(o.tensile_strength_pa); break;
        }
    }
    StaticMeasurement m;
    for (std::size_t k = 0; k < static_property_count; ++k) {
        if (v[k].empty()) continue;
        const Spread s = spread_of(v[k]);
        m.value[k] = s.mean;
        if (s.n > 1) m.sd[k] = s.sd;
    }
    return m;
}

// ---- the step ---------------------------------------------------------------------------------

struct Problem {
    const CalibrateStaticDef& def;
    std::size_t n_targets, n_params;
    Eigen::VectorXd y_target, weight;   // transformed target, 1 / tolerance (transformed)
    Eigen::VectorXd x_lo, x_hi;         // ln bounds
};

double transform(StaticProperty p, double v) { return row(p).log_scale ? std::log(std::max(v, 1e-300)) : v; }

Problem problem_of(const CalibrateStaticDef& d) {
    Problem pr{d, d.targets.size(), d.free.size(), {}, {}, {}, {}};
    pr.y_target.resize(static_cast<Eigen::Index>(pr.n_targets));
    pr.weight.resize(static_cast<Eigen::Index>(pr.n_targets));
    for (std::size_t i = 0; i < pr.n_targets; ++i) {
        const StaticTarget& t = d.targets[i];
        const auto e = static_cast<Eigen::Index>(i);
        pr.y_target(e) = transform(t.property, t.value);
        pr.weight(e) = 1.0 / (row(t.property).log_scale ? std::log1p(t.tolerance) : t.tolerance);
    }
    pr.x_lo.resize(static_cast<Eigen::Index>(pr.n_params));
    pr.x_hi.resize(static_cast<Eigen::Index>(pr.n_params));
    for (std::size_t j = 0; j < pr.n_params; ++j) {
        pr.x_lo(static_cast<Eigen::Index>(j)) = std::log(d.free[j].min);
        pr.x_hi(static_cast<Eigen::Index>(j)) = std::log(d.free[j].max);
    }
    return pr;
}

Eigen::VectorXd x_of(const StaticTrial& t) {
    Eigen::VectorXd x(static_cast<Eigen::Index>(t.parameters.size()));
    for (std::size_t j = 0; j < t.parameters.size(); ++j) x(static_cast<Eigen::Index>(j)) = std::log(t.parameters[j]);
    return x;
}

// Transformed measurement minus target; nullopt when a targeted property was not measured.
std::optional<Eigen::VectorXd> residual_of(const Problem& pr, const StaticTrial& t) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(pr.n_targets));
    for (std::size_t i = 0; i < pr.n_targets; ++i) {
        const StaticProperty p = pr.def.targets[i].property;
        const auto& v = t.measured.value[static_cast<std::size_t>(p)];
        if (!v || !std::isfinite(*v) || (row(p).log_scale && !(*v > 0.0))) return std::nullopt;
        r(static_cast<Eigen::Index>(i)) = transform(p, *v) - pr.y_target(static_cast<Eigen::Index>(i));
    }
    return r;
}

// max_i |r_i| / tol_i: <= 1 means every target is within its tolerance.
double misfit(const Problem& pr, const Eigen::VectorXd& r) { return (r.array() * pr.weight.array()).abs().maxCoeff(); }

bool within(const CalibrateStaticDef& d, const StaticTrial& t) {
    for (const auto& g : d.targets) {
        const auto& v = t.measured.value[static_cast<std::size_t>(g.property)];
        if (!v) return false;
        const double err = row(g.property).log_scale ? std::abs(*v - g.value) / g.value : std::abs(*v - g.value);
        if (!(err <= g.tolerance)) return false;
    }
    return true;
}

// The scaling laws of the header as a Jacobian d y / d ln p at the parameters x.
Eigen::MatrixXd prior_jacobian(const Problem& pr, const Eigen::VectorXd& x) {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(pr.n_targets), static_cast<Eigen::Index>(pr.n_params));
    auto col = [&](MicroParameter p) -> Eigen::Index {
        for (std::size_t k = 0; k < pr.n_params; ++k)
            if (pr.def.free[k].parameter == p) return static_cast<Eigen::Index>(k);
        return -1;
    };
    const Eigen::Index c_emod = col(MicroParameter::emod), c_kr = col(MicroParameter::kratio),
                       c_ten = col(MicroParameter::pb_ten), c_coh = col(MicroParameter::pb_coh),
                       c_fa = col(MicroParameter::pb_fa), c_fric = col(MicroParameter::fric);
    const double kappa = c_kr >= 0 ? std::exp(x(c_kr)) : get(base_model(pr.def), MicroParameter::kratio);
    const double fa = c_fa >= 0 ? std::exp(x(c_fa)) : get(base_model(pr.def), MicroParameter::pb_fa);
    for (std::size_t i = 0; i < pr.n_targets; ++i) {
        const auto r = static_cast<Eigen::Index>(i);
        switch (pr.def.targets[i].property) {
            case StaticProperty::youngs_pa:
                if (c_emod >= 0) j(r, c_emod) = 1.0;
                if (c_kr >= 0) j(r, c_kr) = -0.2;  // softer shear springs, softer assembly
                break;
            case StaticProperty::ucs_pa: {
                const double share = (c_ten >= 0 && c_coh >= 0) ? 0.5 : 1.0;
                if (c_ten >= 0) j(r, c_ten) = share;
                if (c_coh >= 0) j(r, c_coh) = share;
                break;
            }
            case StaticProperty::poisson:
                if (c_kr >= 0) j(r, c_kr) = std::max(0.05, 4.0 * kappa / ((3.0 * kappa + 1.0) * (3.0 * kappa + 1.0)));
                break;
            case StaticProperty::friction_angle_deg:
                // Measured on the fast specimen over 1-20 MPa (tests/core/test_static.cpp): where
                // bonds fail in shear pb_fa 10 -> 50 deg moved phi 20.0 -> 28.6 deg (~0.2 deg/deg;
                // where they fail in tension, ~0: the runs correct it). The cohesion / tension
                // ratio decides which failure governs: ratio 2.1 (Table 3.1) gave 37.8 deg, ratio
                // 0.29 ~24 deg at pb_fa 30 (interpolated), ~6.7 deg per unit of ln ratio.
                if (c_fa >= 0) j(r, c_fa) = 0.2 * fa;
                if (c_fric >= 0) j(r, c_fric) = 5.0;
                if (c_coh >= 0) j(r, c_coh) = 6.0;
                if (c_ten >= 0) j(r, c_ten) = -6.0;
                break;
            case StaticProperty::tensile_strength_pa:
                if (c_ten >= 0) j(r, c_ten) = 1.0;
                break;
        }
    }
    return j;
}

// The prior corrected by least squares to the trials' differences from the base trial b:
// per row, min sum_k (dy_k - J dx_k)^2 + lambda |J - J0|^2.
Eigen::MatrixXd fitted_jacobian(const Problem& pr, const std::vector<StaticTrial>& trials,
                                const std::vector<Eigen::VectorXd>& res, std::size_t b) {
    const Eigen::VectorXd xb = x_of(trials[b]);
    Eigen::MatrixXd j = prior_jacobian(pr, xb);
    const auto np = static_cast<Eigen::Index>(pr.n_params);
    Eigen::MatrixXd dx(0, np), dy(0, static_cast<Eigen::Index>(pr.n_targets));
    for (std::size_t k = 0; k < trials.size(); ++k) {
        if (k == b || res[k].size() == 0) continue;
        const Eigen::VectorXd d = x_of(trials[k]) - xb;
        if (d.norm() < 1e-9) continue;
        dx.conservativeResize(dx.rows() + 1, Eigen::NoChange);
        dy.conservativeResize(dy.rows() + 1, Eigen::NoChange);
        dx.row(dx.rows() - 1) = d.transpose();
        dy.row(dy.rows() - 1) = (res[k] - res[b]).transpose();
    }
    if (dx.rows() == 0) return j;
    const double lambda = 1e-4;  // trust the runs where they say something, the prior elsewhere
    const Eigen::MatrixXd a = dx.transpose() * dx + lambda * Eigen::MatrixXd::Identity(np, np);
    const Eigen::MatrixXd rhs = dx.transpose() * dy + lambda * j.transpose();
    return a.ldlt().solve(rhs).transpose();
}

struct Step {
    Eigen::VectorXd dx;
    std::vector<std::size_t> pinned;  // parameters held at a bound
};

// The damped, weighted Gauss-Newton step from x with the parameters at a bound (and pushed
// outwards) held fixed.
Step newton_step(const Problem& pr, const Eigen::MatrixXd& j, const Eigen::VectorXd& r, const Eigen::VectorXd& x,
                 double damping) {
    const auto np = static_cast<Eigen::Index>(pr.n_params);
    std::vector<bool> fixed(pr.n_params, false);
    Step s;
    for (int pass = 0; pass < static_cast<int>(pr.n_params) + 1; ++pass) {
        Eigen::MatrixXd jw = pr.weight.asDiagonal() * j;
        for (Eigen::Index c = 0; c < np; ++c)
            if (fixed[static_cast<std::size_t>(c)]) jw.col(c).setZero();
        const Eigen::VectorXd rw = pr.weight.asDiagonal() * r;
        const Eigen::MatrixXd h = jw.transpose() * jw;
        const double mu = 1e-6 * std::max(1.0, h.diagonal().maxCoeff());
        Eigen::VectorXd dx = -(h + mu * Eigen::MatrixXd::Identity(np, np)).ldlt().solve(jw.transpose() * rw);
        const double big = dx.cwiseAbs().maxCoeff();
        if (big > std::log(2.0)) dx *= std::log(2.0) / big;
        dx *= damping;
        bool changed = false;
        for (Eigen::Index c = 0; c < np; ++c) {
            const auto k = static_cast<std::size_t>(c);
            if (fixed[k]) {
                dx(c) = 0.0;
                continue;
            }
            const double to = x(c) + dx(c);
            if (to > pr.x_hi(c) + 1e-12 || to < pr.x_lo(c) - 1e-12) {
                const bool at_bound = std::abs(x(c) - (to > pr.x_hi(c) ? pr.x_hi(c) : pr.x_lo(c))) < 1e-9;
                if (at_bound) {
                    fixed[k] = true;
                    changed = true;
                } else {
                    dx(c) = std::clamp(to, pr.x_lo(c), pr.x_hi(c)) - x(c);
                }
            }
        }
        s.dx = dx;
        if (!changed) break;
    }
    for (std::size_t k = 0; k < pr.n_params; ++k)
        if (fixed[k]) s.pinned.push_back(k);
    return s;
}

std::string describe_unreachable(const Problem& pr, const StaticTrial& best, const Eigen::MatrixXd& j,
                                 const Step& s) {
    std::string why;
    for (std::size_t i = 0; i < pr.n_targets; ++i) {
        const StaticTarget& t = pr.def.targets[i];
        const double v = *best.measured.value[static_cast<std::size_t>(t.property)];
        const double err = row(t.property).log_scale ? std::abs(v - t.value) / t.value : std::abs(v - t.value);
        if (err <= t.tolerance) continue;
        if (!why.empty()) why += "; ";
        why += std::string(row(t.property).name) + " = " + num(t.value) + " not reachable: best " + num(v);
        std::string movers;
        for (std::size_t k = 0; k < pr.n_params; ++k) {
            if (std::abs(j(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k))) < 1e-6) continue;
            const bool pinned = std::find(s.pinned.begin(), s.pinned.end(), k) != s.pinned.end();
            const FreeParameter& f = pr.def.free[k];
            movers += std::string(movers.empty() ? "" : ", ") + parameter_names[static_cast<std::size_t>(f.parameter)] +
                      " = " + num(best.parameters[k]) +
                      (pinned ? (std::abs(best.parameters[k] - f.max) <= 1e-9 * f.max ? " (its upper bound)"
                                                                                         : " (its lower bound)")
                              : "");
        }
        why += movers.empty() ? " (no free parameter moves it)" : " at " + movers;
    }
    return why;
}

void finish(CalibrateStaticPlan& plan, const CalibrateStaticDef& d, const StaticTrial& best, CalibrationStatus st,
            std::string reason) {
    CalibrateStaticResult& r = plan.result;
    r.status = st;
    r.reason = std::move(reason);
    r.parameters = best.parameters;
    r.model = trial_model(d, best.parameters);
    r.achieved = best.measured;
    plan.next.clear();
}

// The next trial's parameters, or the end of the calibration (plan.result.status set).
std::optional<std::vector<double>> next_parameters(const CalibrateStaticDef& d, const std::vector<StaticTrial>& trials,
                                                   CalibrateStaticPlan& plan) {
    const Problem pr = problem_of(d);
    std::vector<Eigen::VectorXd> res(trials.size());
    std::optional<std::size_t> best;
    for (std::size_t k = 0; k < trials.size(); ++k) {
        if (auto r = residual_of(pr, trials[k])) res[k] = *r;
        if (res[k].size() == 0) continue;
        if (!best || misfit(pr, res[k]) < misfit(pr, res[*best])) best = k;
    }
    if (!best) {
        finish(plan, d, trials.front(), CalibrationStatus::unreachable,
               "the starting parameters measured no value for a target (e.g. no Mohr-Coulomb envelope: the peak "
               "stress did not rise with the confinement)");
        return std::nullopt;
    }
    const StaticTrial& b = trials[*best];
    if (within(d, b)) {
        finish(plan, d, b, CalibrationStatus::converged, "every target within its tolerance");
        return std::nullopt;
    }
    if (static_cast<int>(trials.size()) >= d.max_runs) {
        finish(plan, d, b, CalibrationStatus::exhausted,
               "max_runs = " + std::to_string(d.max_runs) + " trials ran out; the best trial is reported");
        return std::nullopt;
    }
    // Damping: halve the step for every trial since the best one (they made things worse).
    const double damping = std::pow(0.5, static_cast<double>(trials.size() - 1 - *best));
    const Eigen::MatrixXd j = fitted_jacobian(pr, trials, res, *best);
    const Eigen::VectorXd xb = x_of(b);
    const Step s = newton_step(pr, j, res[*best], xb, damping);
    const Eigen::VectorXd predicted = res[*best] + j * s.dx;
    if (s.dx.cwiseAbs().maxCoeff() < 1e-4 || (!s.pinned.empty() && misfit(pr, predicted) > 1.0 &&
                                              s.dx.cwiseAbs().maxCoeff() < 1e-2)) {
        finish(plan, d, b, CalibrationStatus::unreachable, describe_unreachable(pr, b, j, s));
        return std::nullopt;
    }
    std::vector<double> x(pr.n_params);
    for (std::size_t k = 0; k < pr.n_params; ++k) {
        const auto c = static_cast<Eigen::Index>(k);
        x[k] = std::exp(std::clamp(xb(c) + s.dx(c), pr.x_lo(c), pr.x_hi(c)));
    }
    return x;
}

}  // namespace

const char* to_string(StaticProperty p) { return row(p).name; }
const char* to_string(MicroParameter p) { return parameter_names[static_cast<std::size_t>(p)]; }
double default_tolerance(StaticProperty p) { return row(p).default_tolerance; }

std::vector<FreeParameter> default_free_parameters() {
    return {{MicroParameter::emod, 1e9, 1e12},
            {MicroParameter::kratio, 0.5, 10.0},
            {MicroParameter::pb_ten, 1e5, 1e10},
            {MicroParameter::pb_coh, 1e5, 1e10},
            {MicroParameter::pb_fa, 1.0, 85.0}};
}

ContactModelDef trial_model(const CalibrateStaticDef& d, const std::vector<double>& x) {
    ContactModelDef m = base_model(d);
    for (std::size_t k = 0; k < d.free.size() && k < x.size(); ++k) set(m, base_model(d), d.free[k].parameter, x[k]);
    return m;
}

void validate(const CalibrateStaticDef& d) {
    validate(d.ucs);
    require(!d.targets.empty(), "/targets", "needs at least one target");
    for (std::size_t i = 0; i < d.targets.size(); ++i) {
        const StaticTarget& t = d.targets[i];
        const std::string p = std::string("/targets/") + row(t.property).name;
        require(std::isfinite(t.value), p, "must be a finite number", t.value);
        if (t.property == StaticProperty::friction_angle_deg)
            require(t.value > 0.0 && t.value < 90.0, p, "must be in (0, 90) degrees", t.value);
        else if (t.property == StaticProperty::poisson)
            require(t.value > -1.0 && t.value < 1.0, p, "must be in (-1, 1) (2D)", t.value);
        else
            require(t.value > 0.0, p, "must be > 0", t.value);
        const std::string tp = std::string("/tolerances/") + row(t.property).name;
        require(std::isfinite(t.tolerance) && t.tolerance > 0.0, tp, "must be > 0", t.tolerance);
        for (std::size_t k = 0; k < i; ++k)
            require(d.targets[k].property != t.property, p, "is given twice");
    }
    require(!d.free.empty(), "/free", "needs at least one free parameter");
    for (std::size_t k = 0; k < d.free.size(); ++k) {
        const FreeParameter& f = d.free[k];
        const std::string p = std::string("/free/") + parameter_names[static_cast<std::size_t>(f.parameter)];
        require(std::isfinite(f.min) && f.min > 0.0, p + "/min", "must be > 0 (the parameters move in log)", f.min);
        require(std::isfinite(f.max) && f.max > f.min, p + "/max", "must be > min = " + num(f.min), f.max);
        const double v = get(base_model(d), f.parameter);
        require(v >= f.min && v <= f.max, p, "the starting value " + num(v) + " must lie within the bounds", v);
        for (std::size_t j = 0; j < k; ++j) require(d.free[j].parameter != f.parameter, p, "is given twice");
    }
    require(d.max_runs >= 1 && d.max_runs <= 100, "/max_runs", "must be in [1, 100]", d.max_runs);
    require(d.seeds.size() <= 16, "/seeds", "at most 16 seeds", static_cast<double>(d.seeds.size()));
    if (wants(d, StaticTest::biaxial)) {
        BiaxialDef b = d.biaxial;
        b.specimen = d.ucs.specimen;
        validate(b);
        require(b.confining_pa.size() >= 2, "/confining_pa", "needs >= 2 confinements for a friction angle",
                static_cast<double>(b.confining_pa.size()));
    }
    if (wants(d, StaticTest::brazilian)) {
        BrazilianDef z = d.brazilian;
        z.specimen = d.ucs.specimen;
        validate(z);
    }
}

CalibrateStaticPlan calibrate_static_plan(const CalibrateStaticDef& d, const std::vector<StaticOutcome>& done) {
    CalibrateStaticPlan plan;
    CalibrateStaticResult& r = plan.result;
    r.children = static_cast<int>(done.size());
    std::vector<StaticTrial> trials;
    std::vector<double> x;
    for (const auto& f : d.free) x.push_back(get(base_model(d), f.parameter));
    std::size_t used = 0;
    for (;;) {
        const std::vector<StaticChild> children = trial_children(d, x);
        if (done.size() - used < children.size()) {
            // This trial's children are outstanding: start them (none done yet) or wait.
            if (done.size() == used) plan.next = children;
            r.parameters = trials.empty() ? x : trials.back().parameters;
            r.model = trial_model(d, r.parameters);
            if (!trials.empty()) r.achieved = trials.back().measured;
            return plan;
        }
        const std::vector<StaticOutcome> mine(done.begin() + static_cast<std::ptrdiff_t>(used),
                                              done.begin() + static_cast<std::ptrdiff_t>(used + children.size()));
        used += children.size();
        trials.push_back({x, measurement_of(mine)});
        r.history = trials;
        r.iterations = static_cast<int>(trials.size());
        auto next = next_parameters(d, trials, plan);
        if (!next) return plan;
        x = *next;
    }
}

}  // namespace demcal
