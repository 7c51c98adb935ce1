#include "io/model_json.h"

namespace demcal::io {

void read_model_params(ObjectReader& r, ContactModelDef& m) {
    LinearDef& l = m.linear;
    l.emod = r.number("emod", l.emod);
    l.kratio = r.number("kratio", l.kratio);
    l.fric = r.number("fric", l.fric);
    l.dp_nratio = r.number("dp_nratio", l.dp_nratio);
    l.dp_sratio = r.number("dp_sratio", l.dp_sratio);
    l.dp_mode = static_cast<int>(r.integer("dp_mode", l.dp_mode, 0, 3));
    l.lin_mode = static_cast<int>(r.integer("lin_mode", l.lin_mode, 0, 1));
    BondDef& b = m.bond;
    b.pb_emod = r.number("pb_emod", b.pb_emod);
    b.pb_kratio = r.number("pb_kratio", b.pb_kratio);
    b.pb_rmul = r.number("pb_rmul", b.pb_rmul);
    b.pb_mcf = r.number("pb_mcf", b.pb_mcf);
    b.pb_ten = r.number("pb_ten", b.pb_ten);
    b.pb_ten_sd = r.number("pb_ten_sd", b.pb_ten_sd);
    b.pb_coh = r.number("pb_coh", b.pb_coh);
    b.pb_coh_sd = r.number("pb_coh_sd", b.pb_coh_sd);
    b.pb_fa = r.number("pb_fa", b.pb_fa);
}

void write_model_params(const ContactModelDef& m, nlohmann::json& o) {
    o["emod"] = m.linear.emod;
    o["kratio"] = m.linear.kratio;
    o["fric"] = m.linear.fric;
    o["dp_nratio"] = m.linear.dp_nratio;
    o["dp_sratio"] = m.linear.dp_sratio;
    o["dp_mode"] = m.linear.dp_mode;
    o["lin_mode"] = m.linear.lin_mode;
    if (m.kind == ContactModelKind::linearpbond) {
        o["pb_emod"] = m.bond.pb_emod;
        o["pb_kratio"] = m.bond.pb_kratio;
        o["pb_rmul"] = m.bond.pb_rmul;
        o["pb_mcf"] = m.bond.pb_mcf;
        o["pb_ten"] = m.bond.pb_ten;
        o["pb_ten_sd"] = m.bond.pb_ten_sd;
        o["pb_coh"] = m.bond.pb_coh;
        o["pb_coh_sd"] = m.bond.pb_coh_sd;
        o["pb_fa"] = m.bond.pb_fa;
    }
}

void read_wall_material(ObjectReader& r, WallMaterial& m) {
    m.emod = r.number("emod", m.emod);
    m.kratio = r.number("kratio", m.kratio);
    m.fric = r.number("fric", m.fric);
    m.dp_nratio = r.number("dp_nratio", m.dp_nratio);
    m.dp_sratio = r.number("dp_sratio", m.dp_sratio);
}

}  // namespace demcal::io
