#include "client/cli_output.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <vector>

#include "client/params.h"

namespace demcal::client {

using nlohmann::json;

std::string str(const json& j, const char* key) {
    auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

namespace {
constexpr std::pair<JobState, const char*> job_state_names[] = {
    {JobState::accepted, "accepted"}, {JobState::running, "running"},     {JobState::successful, "successful"},
    {JobState::failed, "failed"},     {JobState::dismissed, "dismissed"},
};
}  // namespace

JobState parse_job_state(const std::string& status) {
    for (const auto& [s, name] : job_state_names)
        if (status == name) return s;
    return JobState::unknown;
}

const char* to_string(JobState s) {
    for (const auto& [k, name] : job_state_names)
        if (k == s) return name;
    return "unknown";
}

bool is_final(JobState s) { return s == JobState::successful || s == JobState::failed || s == JobState::dismissed; }

bool is_final_status(const std::string& status) { return is_final(parse_job_state(status)); }

std::string status_line(const json& s) {
    std::ostringstream line;
    line << str(s, "jobID") << "  " << str(s, "processID") << "  " << str(s, "status") << "  "
         << s.value("progress", 0) << "%";
    if (auto m = str(s, "message"); !m.empty()) line << "  " << m;
    if (s.contains("dem:children"))
        line << "  (children " << s["dem:children"].value("done", 0) << "/" << s["dem:children"].value("total", 0)
             << ")";
    return line.str();
}

void draw_bar(std::ostream& err, const json& s) {
    const int p = std::clamp(s.value("progress", 0), 0, 100);
    const int width = 30;
    const int filled = p * width / 100;
    std::string msg = str(s, "message");
    if (msg.size() > 40) msg = msg.substr(0, 37) + "...";
    err << "\r\033[K" << str(s, "status") << " [" << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << p << "% " << msg << std::flush;
}

const json& at_path(const json& root, const std::string& path) {
    const json* node = &root;
    std::size_t start = 0;
    auto is_index = [](const std::string& part) {
        return !part.empty() &&
               std::all_of(part.begin(), part.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
    };
    while (start <= path.size() && !path.empty()) {
        const auto dot = path.find('.', start);
        const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (node->is_object() && node->contains(part))
            node = &(*node)[part];
        else if (node->is_array() && is_index(part) && std::stoul(part) < node->size())
            node = &(*node)[std::stoul(part)];
        else
            throw UsageError("the result has no \"" + path + "\"");
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    return *node;
}

std::string cell(const json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.5g", v.get<double>());
        return buf;
    }
    return v.dump();
}

void print_table(std::ostream& out, const TextTable& t) {
    std::vector<std::size_t> width(t.columns.size());
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
        width[c] = t.columns[c].size();
        for (const auto& row : t.rows) width[c] = std::max(width[c], cell(row[c]).size());
    }
    auto line = [&](auto get) {
        std::string l;
        for (std::size_t c = 0; c < t.columns.size(); ++c) {
            std::string x = get(c);
            l += x + std::string(width[c] - x.size() + (c + 1 < t.columns.size() ? 2 : 0), ' ');
        }
        while (!l.empty() && l.back() == ' ') l.pop_back();
        out << l << '\n';
    };
    line([&](std::size_t c) { return t.columns[c]; });
    for (const auto& row : t.rows) line([&](std::size_t c) { return cell(row[c]); });
}

std::optional<TextTable> as_table(const json& v, std::string* why) {
    TextTable t;
    if (v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const json& r) { return r.is_object(); })) {
        for (const auto& row : v)
            for (const auto& [k, x] : row.items())
                if (std::find(t.columns.begin(), t.columns.end(), k) == t.columns.end() && !x.is_structured())
                    t.columns.push_back(k);
        for (const auto& row : v) {
            std::vector<json> cells;
            for (const auto& c : t.columns) cells.push_back(row.value(c, json()));
            t.rows.push_back(std::move(cells));
        }
        return t;
    }
    // A column object: {"axial_strain": [...], "axial_stress_pa": [...]}.
    if (v.is_object() && !v.empty()) {
        std::size_t n = 0;
        for (const auto& [k, x] : v.items()) {
            if (!x.is_array() || std::any_of(x.begin(), x.end(), [](const json& e) { return e.is_structured(); })) {
                if (why) *why = "\"" + k + "\" is not a list of numbers (a table is a list of objects or an object of equal-length lists; pick a part with --get)";
                return std::nullopt;
            }
            if (t.columns.empty()) n = x.size();
            if (x.size() != n) {
                if (why) *why = "its columns differ in length (\"" + t.columns.front() + "\" has " + std::to_string(n) +
                                " values, \"" + k + "\" " + std::to_string(x.size()) + ")";
                return std::nullopt;
            }
            t.columns.push_back(k);
        }
        for (std::size_t r = 0; r < n; ++r) {
            std::vector<json> cells;
            for (const auto& [k, x] : v.items()) cells.push_back(x[r]);
            t.rows.push_back(std::move(cells));
        }
        return t;
    }
    if (why) *why = v.is_array() ? "an empty list or a list of scalars" : "a single value";
    return std::nullopt;
}

namespace {

json percent(const json& v) { return v.is_number() ? json(100.0 * v.get<double>()) : v; }

// The job id of row k from the server's child_jobs (empty when run by demcal-run).
json child_job(const json& result, std::size_t k) {
    const auto it = result.find("child_jobs");
    return it != result.end() && it->is_array() && k < it->size() ? (*it)[k] : json("");
}

}  // namespace

TextTable sweep_table(const json& r) {
    TextTable t;
    t.columns = {"beta_n", "eta_peak [%]", "eta_energy [%]", "eq_2_13 [%]", "eq_3_6 [%]",
                 "consistency_2_13", "consistency_3_6", "kv_eta_energy [%]", "kv_consistency", "job"};
    const json rows = r.value("rows", json::array());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const json& x = rows[k];
        t.rows.push_back({x.value("dp_nratio", json()), percent(x.value("eta_peak", json())),
                          percent(x.value("eta_energy", json())), percent(x.value("paper_eq_2_13", json())),
                          percent(x.value("paper_eq_3_6", json())), x.value("consistency_2_13", json()),
                          x.value("consistency_3_6", json()), percent(x.value("kv_eta_energy", json())),
                          x.value("kv_consistency", json()), child_job(r, k)});
    }
    return t;
}

TextTable calibrate_table(const json& r) {
    TextTable t;
    t.columns = {"beta_n", "eta [%]", "job"};
    const json h = r.value("history", json::array());
    for (std::size_t k = 0; k < h.size(); ++k)
        t.rows.push_back({h[k].value("dp_nratio", json()), percent(h[k].value("eta", json())), child_job(r, k)});
    return t;
}

void print_value(std::ostream& out, const json& v, bool table) {
    if (table) {
        std::string why;
        auto t = as_table(v, &why);
        if (!t) throw UsageError("--table: not a table: " + why);
        print_table(out, *t);
        return;
    }
    if (v.is_primitive()) {
        out << cell(v) << '\n';
        return;
    }
    out << v.dump(2) << '\n';
}

namespace {

const json* find_path(const json& root, const std::string& path) {
    const json* node = &root;
    std::size_t start = 0;
    for (;;) {
        const auto dot = path.find('.', start);
        const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (!node->is_object() || !node->contains(part)) return nullptr;
        node = &(*node)[part];
        if (dot == std::string::npos) return node;
        start = dot + 1;
    }
}

}  // namespace

json key_results(const std::string& process, const json& result) {
    // One row per process: the numbers a user runs it for.
    static const std::vector<std::pair<std::string, std::vector<std::string>>> keys = {
        {"genesis", {"specimen.particles", "specimen.porosity", "specimen.coordination", "specimen.bonds"}},
        {"ucs", {"ucs_pa", "youngs_pa", "poisson", "peak_strain", "cracks"}},
        {"biaxial", {"cohesion_pa", "friction_angle_deg"}},
        {"brazilian", {"tensile_strength_pa", "peak_force_n_per_m"}},
        {"calibrate_static", {"status", "iterations"}},
        {"wave", {"eta_peak_mean", "eta_energy_mean", "cp_m_s", "cs_m_s"}},
        {"sweep", {"eta0_peak", "eta0_energy", "cp_m_s", "points_done", "points_total"}},
        {"calibrate", {"status", "beta_n", "eta_achieved", "best_beta_n", "best_eta", "eta_target", "iterations"}},
        {"wave_knobs", {"runs_done", "runs_total"}},
        {"custom", {"steps", "time_s"}},
    };
    json out = json::object();
    for (const auto& [p, names] : keys) {
        if (p != process) continue;
        for (const auto& n : names)
            if (const json* v = find_path(result, n); v && !v->is_structured()) out[n] = *v;
    }
    return out;
}

std::vector<std::string> result_warnings(const json& result) {
    std::vector<std::string> out;
    for (const char* key : {"warnings", "specimen_warnings"}) {
        const auto it = result.find(key);
        if (it == result.end() || !it->is_array()) continue;
        for (const auto& w : *it)
            if (w.is_string()) out.push_back((std::string(key) == "specimen_warnings" ? "specimen: " : "") + w.get<std::string>());
    }
    return out;
}

}  // namespace demcal::client
