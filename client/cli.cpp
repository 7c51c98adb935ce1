#include "client/cli.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <optional>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "client/cli_output.h"
#include "client/http_client.h"
#include "client/params.h"

namespace demcal::client {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A request the server refused (4xx) or failed (5xx), with its problem document.
struct HttpFailure {
    int status = 0;
    json problem;
};

// --timeout ran out (exit 5) / Ctrl-C while waiting (exit 130); the job keeps running.
struct WaitTimeout {
    std::string message;
};
struct WaitInterrupted {
    std::string id;
};

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

struct Session {
    HttpClient client;
    Console con;
    bool json_output = false;
    bool bar_open = false;  // a progress bar is drawn on the current line: errors start below it

    void end_bar() {
        if (bar_open) con.err << '\n';
        bar_open = false;
    }

    json call(std::string_view method, const std::string& target, const std::string& body = {},
              int expected = 200) {
        HttpResponse r = client.request(method, target, body);
        if (r.status != expected) {
            json p = json::parse(r.body, nullptr, false);
            throw HttpFailure{r.status, p.is_discarded() ? json{{"detail", r.body.substr(0, 200)}} : p};
        }
        json j = json::parse(r.body, nullptr, false);
        if (j.is_discarded()) throw HttpFailure{r.status, {{"detail", "the server answered with invalid JSON"}}};
        return j;
    }
    // A GET whose 200 body is not JSON (CSV, VTK): the body as it came.
    std::string text(const std::string& target) {
        HttpResponse r = client.request("GET", target);
        if (r.status != 200) {
            json p = json::parse(r.body, nullptr, false);
            throw HttpFailure{r.status, p.is_discarded() ? json{{"detail", r.body.substr(0, 200)}} : p};
        }
        return r.body;
    }
};

// Every option of every subcommand; each command reads the fields it defined.
struct Args {
    std::string server, token;
    bool json_output = false;
    double http_timeout_s = 30;
    std::string process, id, params_file, out_dir, status_filter, parent_filter, process_filter, get_path;
    std::vector<std::string> sets;
    bool wait = false, partial = false, table = false, csv = false, yes = false;
    std::string part, vtk_dir;
    std::string workflow, fidelity = "standard";
    std::vector<std::string> static_sets, sweep_sets, calibrate_sets;
    double wait_timeout = 0;
    int limit = 20;
};

int report_failure(const Console& con, const HttpFailure& f) {
    std::string line = "demcal: error " + std::to_string(f.status);
    if (auto t = str(f.problem, "title"); !t.empty()) line += " " + t;
    if (auto d = str(f.problem, "detail"); !d.empty()) line += ": " + d;
    con.err << line << '\n';
    if (str(f.problem, "type") == "urn:demcal:problem:job-failed" || f.status == 410) return exit_job_failed;
    return f.status >= 500 ? exit_unreachable : exit_usage;
}

int exit_for_status(const std::string& status) {
    switch (parse_job_state(status)) {
        case JobState::failed:
        case JobState::dismissed: return exit_job_failed;
        default: return exit_ok;
    }
}

// Polls until the job is final; progress on stderr (a bar on a terminal, lines otherwise).
json wait_for(Session& s, const std::string& id, double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    std::string last_status, last_message;
    int last_progress = -100;
    auto last_line = start;
    auto interval = std::chrono::milliseconds(200);
    int busy = 0;
    auto dropped_since = std::optional<std::chrono::steady_clock::time_point>();
    while (true) {
        if (g_interrupted.load()) throw WaitInterrupted{id};
        json st;
        try {
            st = s.call("GET", "/jobs/" + id);
            busy = 0;
            dropped_since.reset();
        } catch (const HttpFailure& f) {
            // 503 (the job store was busy, Retry-After): transient while the server is loaded
            if (f.status != 503 || ++busy > 20) throw;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            continue;
        } catch (const ConnectError&) {
            // A dropped connection or a server restart: keep trying for a while (30 s).
            const auto now = std::chrono::steady_clock::now();
            if (!dropped_since) dropped_since = now;
            if (now - *dropped_since > std::chrono::seconds(30)) throw;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            continue;
        }
        const std::string status = str(st, "status");
        const int progress = st.value("progress", 0);
        const auto now = std::chrono::steady_clock::now();
        if (s.con.err_is_tty) {
            draw_bar(s.con.err, st);
            s.bar_open = true;
        } else if (status != last_status || progress >= last_progress + 10 ||
                   (str(st, "message") != last_message && now - last_line > std::chrono::seconds(5))) {
            s.con.err << status_line(st) << '\n';
            last_status = status;
            last_progress = progress;
            last_message = str(st, "message");
            last_line = now;
        }
        if (is_final_status(status)) {
            s.end_bar();
            return st;
        }
        if (timeout_s > 0 && now - start > std::chrono::duration<double>(timeout_s))
            throw WaitTimeout{"timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s waiting for job " +
                              id + " (it keeps running; reattach with: demcal wait " + id + ")"};
        std::this_thread::sleep_for(interval);
        interval = std::min(interval * 3 / 2, std::chrono::milliseconds(2000));
    }
}

// A finished calibration without an answer exits 4, whatever the job's own status.
int calibration_exit(Session& s, const std::string& process, const json& result) {
    if (process != "calibrate" || result.is_null()) return exit_ok;
    const std::string status = str(result, "status");
    if (status == "converged") return exit_ok;
    s.con.err << "demcal: calibration " << status << ": " << str(result, "reason") << '\n';
    return exit_not_converged;
}

// The end of --wait: the status, then what the job found (its key results, a sweep's table) and
// every warning (on stderr, so a pipe still gets the data). With --json: the status document
// plus "key_results" and "warnings".
int finish_wait(Session& s, const json& st) {
    const std::string process = str(st, "processID");
    json result;
    if (parse_job_state(str(st, "status")) == JobState::successful) result = s.call("GET", "/jobs/" + str(st, "jobID") + "/results");
    const std::vector<std::string> warnings = result.is_null() ? std::vector<std::string>() : result_warnings(result);
    if (s.json_output) {
        json out = st;
        if (!result.is_null()) {
            out["key_results"] = key_results(process, result);
            out["warnings"] = warnings;
        }
        s.con.out << out.dump(2) << '\n';
    } else {
        s.con.out << status_line(st) << '\n';
        if (!result.is_null()) {
            const json keys = key_results(process, result);
            for (const auto& [k, v] : keys.items()) s.con.out << "  " << k << ": " << cell(v) << '\n';
            if (process == "sweep") print_table(s.con.out, sweep_table(result));
            if (process == "calibrate") print_table(s.con.out, calibrate_table(result));
        }
    }
    for (const auto& w : warnings) s.con.err << "demcal: warning: " << w << '\n';
    const int rc = exit_for_status(str(st, "status"));
    return rc == exit_ok ? calibration_exit(s, process, result) : rc;
}

// Ctrl-C while waiting stops the waiting, not the job.
struct InterruptGuard {
    void (*previous)(int);
    InterruptGuard() : previous(std::signal(SIGINT, on_interrupt)) { g_interrupted.store(false); }
    ~InterruptGuard() { std::signal(SIGINT, previous); }
};

json read_params_file(const std::string& file) {
    std::ifstream f(file);
    if (!f) throw UsageError("cannot read " + file);
    std::stringstream ss;
    ss << f.rdbuf();
    json inputs = json::parse(ss.str(), nullptr, false);
    if (inputs.is_discarded() || !inputs.is_object()) throw UsageError(file + " must hold a JSON object of inputs");
    if (inputs.size() == 1 && inputs.contains("inputs") && inputs["inputs"].is_object())
        inputs = json(inputs["inputs"]);  // an execute request works too
    else if (inputs.contains("scene") && inputs.contains("params") && inputs["params"].is_object())
        inputs = json(inputs["params"]);  // and a demcal-run job file (examples/*.json)
    return inputs;
}

// ---- the subcommands: one definition and one function each ------------------------------------

void define_processes(CLI::App& c, Args& a) {
    c.add_option("id", a.process, "a process: list its inputs (type, unit, default, range, description)");
}
// One line per input: name, type, unit, default, range or choices, description.
int print_process_inputs(Session& s, const std::string& id) {
    json d = s.call("GET", "/processes/" + id);
    if (s.json_output) {
        s.con.out << d.dump(2) << '\n';
        return exit_ok;
    }
    s.con.out << str(d, "id") << ": " << str(d, "title") << '\n';
    json rows = json::array();
    const json inputs = d.value("inputs", json::object());
    for (const auto& [name, in] : inputs.items()) {
        const json& sc = in.value("schema", json::object());
        std::string range;
        if (sc.contains("enum")) {
            for (const auto& e : sc["enum"]) range += (range.empty() ? "" : "|") + e.get<std::string>();
        } else if (sc.contains("minimum")) {
            range = std::string(sc.value("exclusiveMinimum", false) ? "(" : "[") + cell(sc["minimum"]) + ", " +
                    cell(sc["maximum"]) + (sc.value("exclusiveMaximum", false) ? ")" : "]");
        }
        rows.push_back({{"input", name + (in.value("minOccurs", 0) > 0 ? " *" : "")},
                        {"type", sc.value("type", "")},
                        {"unit", in.value("dem:unit", "")},
                        {"default", sc.contains("default") ? cell(sc["default"]) : std::string()},
                        {"range", range},
                        {"description", in.value("description", "")}});
    }
    print_value(s.con.out, rows, true);
    return exit_ok;
}
int cmd_processes(Session& s, const Args& a) {
    if (!a.process.empty()) return print_process_inputs(s, a.process);
    json list = s.call("GET", "/processes");
    if (s.json_output) {
        s.con.out << list.dump(2) << '\n';
        return exit_ok;
    }
    for (const auto& p : list.value("processes", json::array()))
        s.con.out << str(p, "id") << (p.value("dem:composite", false) ? "  (composite)  " : "  ") << str(p, "title")
                  << '\n';
    return exit_ok;
}

void define_submit(CLI::App& c, Args& a) {
    c.add_option("process", a.process, "process id (see `demcal processes`)")->required();
    c.add_option("--set", a.sets, "set an input: key.path=value (JSON value, else string); repeatable");
    c.add_option("--params", a.params_file, "JSON file with the inputs object (applied before --set)");
    c.add_flag("--wait", a.wait, "wait for the job to finish; exit code tells how it ended");
    c.add_option("--timeout", a.wait_timeout, "with --wait: give up after this many seconds (0 = never)");
}
int cmd_submit(Session& s, const Args& a) {
    json inputs = a.params_file.empty() ? json::object() : read_params_file(a.params_file);
    for (const auto& set : a.sets) apply_set(inputs, set);
    json st = s.call("POST", "/processes/" + a.process + "/execution", json{{"inputs", inputs}}.dump(), 201);
    const std::string job_id = str(st, "jobID");
    if (!a.wait) {
        s.con.out << (s.json_output ? st.dump(2) : job_id) << '\n';
        return exit_ok;
    }
    s.con.err << "submitted " << job_id << '\n';
    InterruptGuard guard;
    return finish_wait(s, wait_for(s, job_id, a.wait_timeout));
}

void define_status(CLI::App& c, Args& a) { c.add_option("id", a.id, "job id")->required(); }
int cmd_status(Session& s, const Args& a) {
    json st = s.call("GET", "/jobs/" + a.id);
    s.con.out << (s.json_output ? st.dump(2) : status_line(st)) << '\n';
    return exit_ok;
}

void define_wait(CLI::App& c, Args& a) {
    c.add_option("id", a.id, "job id")->required();
    c.add_option("--timeout", a.wait_timeout, "give up after this many seconds (0 = never)");
}
int cmd_wait(Session& s, const Args& a) {
    InterruptGuard guard;
    return finish_wait(s, wait_for(s, a.id, a.wait_timeout));
}

void define_result(CLI::App& c, Args& a) {
    c.add_option("id", a.id, "job id")->required();
    c.add_option("--get", a.get_path, "print only this part, e.g. --get rows or --get provenance.seed");
    c.add_flag("--table", a.table, "print a list of objects or an object of columns (a curve) as a table; a "
                                   "sweep: beta_n, eta [%] and the child job per row");
    c.add_option("-o,--output", a.out_dir, "write <dir>/<id>.json instead of printing");
    c.add_flag("--partial", a.partial, "a running sweep/calibration: the results so far");
    c.add_flag("--csv", a.csv, "print one tabular part as CSV (see --part)");
    c.add_option("--part", a.part, "with --csv: the part (curve, rows, history, gauges, pairs, particles_<label>, "
                                   "bonds_<label>, summary; default: the first)");
}
// For a query value: everything but unreserved characters (RFC 3986) as %XX.
std::string percent_encode(std::string_view v) {
    static const char* hex = "0123456789ABCDEF";
    std::string out;
    for (unsigned char ch : v) {
        if (std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.' || ch == '~') {
            out += static_cast<char>(ch);
        } else {
            out += '%';
            out += hex[ch >> 4];
            out += hex[ch & 15];
        }
    }
    return out;
}

// --csv: the server's CSV of one part, printed (or written to <dir>/<id>-<part>.csv).
int result_csv(Session& s, const Args& a) {
    std::string target = "/jobs/" + a.id + "/results?f=csv";
    if (!a.part.empty()) target += "&part=" + percent_encode(a.part);
    if (a.partial) target += "&partial=true";
    const std::string csv = s.text(target);
    if (a.out_dir.empty()) {
        s.con.out << csv;
        return exit_ok;
    }
    fs::create_directories(a.out_dir);
    const fs::path file = fs::path(a.out_dir) / (a.id + "-" + (a.part.empty() ? std::string("result") : a.part) + ".csv");
    std::ofstream f(file, std::ios::binary);
    f << csv;
    if (!f) throw UsageError("cannot write " + file.string());
    s.con.out << file.string() << '\n';
    return exit_ok;
}
int cmd_result(Session& s, const Args& a) {
    if (!a.part.empty() && !a.csv) throw UsageError("--part needs --csv");
    if (a.csv) return result_csv(s, a);
    json r = s.call("GET", "/jobs/" + a.id + "/results" + (a.partial ? "?partial=true" : ""));
    if (!a.out_dir.empty()) {
        fs::create_directories(a.out_dir);
        const fs::path file = fs::path(a.out_dir) / (a.id + ".json");
        std::ofstream f(file);
        f << r.dump(1) << '\n';
        if (!f) throw UsageError("cannot write " + file.string());
        s.con.out << file.string() << '\n';
    } else if (!a.get_path.empty() || a.table) {
        const json& part = a.get_path.empty() ? r : at_path(r, a.get_path);
        const std::string scene = str(r, "scene");
        const bool rows = a.get_path.empty() || a.get_path == "rows" || a.get_path == "history";
        if (s.json_output)
            s.con.out << part.dump() << '\n';
        else if (a.table && rows && scene == "sweep")
            print_table(s.con.out, sweep_table(r));  // beta_n first, eta in %, the child jobs
        else if (a.table && rows && scene == "calibrate")
            print_table(s.con.out, calibrate_table(r));
        else
            print_value(s.con.out, part, a.table);
    } else {
        s.con.out << r.dump(s.json_output ? -1 : 2) << '\n';
    }
    return exit_ok;
}

void define_export(CLI::App& c, Args& a) {
    c.add_option("id", a.id, "job id")->required();
    c.add_option("--vtk", a.vtk_dir, "write the particle snapshots as <dir>/<label>.vtp and <dir>/particles.pvd")
        ->required();
}
// One .vtp per snapshot (the server's /particles.vtp) and the .pvd series that lists them.
int cmd_export(Session& s, const Args& a) {
    const json r = s.call("GET", "/jobs/" + a.id + "/results");
    if (!r.contains("snapshots") || !r["snapshots"].is_array() || r["snapshots"].empty())
        throw UsageError("job " + a.id + " has no particle snapshots (genesis, ucs and wave with snapshot_times do)");
    fs::create_directories(a.vtk_dir);
    auto write = [&](const std::string& name, const std::string& text) {
        const fs::path file = fs::path(a.vtk_dir) / name;
        std::ofstream f(file, std::ios::binary);
        f << text;
        if (!f) throw UsageError("cannot write " + file.string());
        s.con.out << file.string() << '\n';
    };
    const std::string pvd = s.text("/jobs/" + a.id + "/particles.pvd");
    // The .pvd names each snapshot's file; fetch them in its order.
    std::size_t at = 0, k = 0;
    for (const auto& snap : r["snapshots"]) {
        at = pvd.find("file=\"", at);
        if (at == std::string::npos) throw UsageError("the server's particles.pvd lists fewer files than snapshots");
        at += 6;
        const std::string file = pvd.substr(at, pvd.find('"', at) - at);
        const std::string label = snap.value("label", std::to_string(k + 1));
        write(file, s.text("/jobs/" + a.id + "/particles.vtp?snapshot=" + percent_encode(label)));
        ++k;
    }
    write("particles.pvd", pvd);
    return exit_ok;
}

// Cancel stops a job; it never deletes one (that is `rm`).
void define_cancel(CLI::App& c, Args& a) { c.add_option("id", a.id, "job id")->required(); }
int cmd_cancel(Session& s, const Args& a) {
    const json before = s.call("GET", "/jobs/" + a.id);
    if (is_final_status(str(before, "status"))) {
        s.con.err << "demcal: error: job " << a.id << " is already " << str(before, "status")
                  << "; cancel stops queued or running jobs. To delete it: demcal rm " << a.id << " --yes\n";
        return exit_usage;
    }
    json st = s.call("DELETE", "/jobs/" + a.id);
    s.con.out << (s.json_output ? st.dump(2) : a.id + "  dismissed") << '\n';
    return exit_ok;
}

void define_rm(CLI::App& c, Args& a) {
    c.add_option("id", a.id, "job id")->required();
    c.add_flag("--yes", a.yes, "really delete the finished job and its result");
}
int cmd_rm(Session& s, const Args& a) {
    const json before = s.call("GET", "/jobs/" + a.id);
    if (!is_final_status(str(before, "status"))) {
        s.con.err << "demcal: error: job " << a.id << " is " << str(before, "status")
                  << "; stop it first: demcal cancel " << a.id << '\n';
        return exit_usage;
    }
    if (!a.yes) {
        s.con.err << "demcal: error: rm deletes job " << a.id << " and its result for good; add --yes\n";
        return exit_usage;
    }
    json st = s.call("DELETE", "/jobs/" + a.id);
    s.con.out << (s.json_output ? st.dump(2) : a.id + "  deleted") << '\n';
    return exit_ok;
}

void define_jobs(CLI::App& c, Args& a) {
    c.add_option("--status", a.status_filter, "accepted, running, successful, failed, dismissed (comma list)");
    c.add_option("--limit", a.limit, "at most this many")->check(CLI::Range(1, 1000))->capture_default_str();
    c.add_option("--parent", a.parent_filter, "only the children of this job");
    c.add_option("--process", a.process_filter, "only jobs of this process");
}
int cmd_jobs(Session& s, const Args& a) {
    std::string target = "/jobs?limit=" + std::to_string(a.limit);
    if (!a.status_filter.empty()) target += "&status=" + a.status_filter;
    if (!a.parent_filter.empty()) target += "&parent=" + a.parent_filter;
    if (!a.process_filter.empty()) target += "&processID=" + a.process_filter;
    json list = s.call("GET", target);
    if (s.json_output) {
        s.con.out << list.dump(2) << '\n';
        return exit_ok;
    }
    for (const auto& j : list.value("jobs", json::array()))
        s.con.out << str(j, "jobID") << "  " << str(j, "processID") << "  " << str(j, "status") << "  "
                  << j.value("progress", 0) << "%  " << str(j, "created") << '\n';
    return exit_ok;
}

// `demcal workflow paper`: the paper's method end to end -- calibrate_static to Table 3.2, then a
// dp_nratio sweep and a dp_nratio calibration on the calibrated model (model_from), the two side
// by side on the pool; one summary JSON (--json) or table.
void define_workflow(CLI::App& c, Args& a) {
    c.add_option("name", a.workflow, "the workflow: paper")->required()->check(CLI::IsMember({"paper"}));
    c.add_option("--fidelity", a.fidelity, "fast, standard or paper (every stage)")->capture_default_str();
    c.add_option("--static-set", a.static_sets, "set a calibrate_static input (default targets: Table 3.2)");
    c.add_option("--sweep-set", a.sweep_sets, "set a sweep input, e.g. dp_nratio_values=[0.1,0.5]");
    c.add_option("--calibrate-set", a.calibrate_sets, "set a calibrate input (default eta_target 0.05)");
    c.add_option("--timeout", a.wait_timeout, "give up after this many seconds per stage (0 = never)");
}

json submit(Session& s, const std::string& process, const json& inputs) {
    json st = s.call("POST", "/processes/" + process + "/execution", json{{"inputs", inputs}}.dump(), 201);
    const std::string id = str(st, "jobID");
    s.con.err << process << ": " << id << '\n';
    return st;
}

json finished_result(Session& s, const std::string& process, const json& status) {
    const std::string id = str(status, "jobID");
    if (parse_job_state(str(status, "status")) != JobState::successful)
        throw UsageError(process + " job " + id + " ended " + str(status, "status") + ": " + str(status, "message"));
    return s.call("GET", "/jobs/" + id + "/results");
}

int cmd_workflow(Session& s, const Args& a) {
    json stat = {{"fidelity", a.fidelity},
                 {"targets", {{"ucs_pa", 68.6e6}, {"youngs_pa", 67.8e9}, {"poisson", 0.25}, {"friction_angle_deg", 30.0}}}};
    for (const auto& set : a.static_sets) apply_set(stat, set);
    const json st1 = submit(s, "calibrate_static", stat);
    const std::string static_id = str(st1, "jobID");
    const json r1 = finished_result(s, "calibrate_static", wait_for(s, static_id, a.wait_timeout));
    json sweep = {{"fidelity", a.fidelity}, {"model_from", static_id}};
    json cal = {{"fidelity", a.fidelity}, {"model_from", static_id}, {"eta_target", 0.05}};
    for (const auto& set : a.sweep_sets) apply_set(sweep, set);
    for (const auto& set : a.calibrate_sets) apply_set(cal, set);
    const std::string sweep_id = str(submit(s, "sweep", sweep), "jobID");
    const std::string cal_id = str(submit(s, "calibrate", cal), "jobID");
    const json r2 = finished_result(s, "sweep", wait_for(s, sweep_id, a.wait_timeout));
    const json r3 = finished_result(s, "calibrate", wait_for(s, cal_id, a.wait_timeout));
    const json summary = {
        {"workflow", "paper"},
        {"fidelity", a.fidelity},
        {"calibrate_static", {{"job", static_id}, {"status", r1.value("status", "")}, {"reason", r1.value("reason", "")},
                              {"targets", r1.value("targets", json::object())}, {"achieved", r1.value("achieved", json::object())},
                              {"free_parameters", r1.value("free_parameters", json::object())},
                              {"iterations", r1.value("iterations", 0)}}},
        {"sweep", {{"job", sweep_id}, {"eta0_peak", r2.value("eta0_peak", json())}, {"rows", r2.value("rows", json::array())}}},
        {"calibrate", {{"job", cal_id}, {"status", r3.value("status", "")}, {"reason", r3.value("reason", "")},
                       {"beta_n", r3.value("beta_n", json())}, {"eta_target", r3.value("eta_target", json())},
                       {"eta_achieved", r3.value("eta_achieved", json())}, {"best_beta_n", r3.value("best_beta_n", json())},
                       {"best_eta", r3.value("best_eta", json())}, {"iterations", r3.value("iterations", 0)}}}};
    if (s.json_output) {
        s.con.out << summary.dump(2) << '\n';
        return exit_ok;
    }
    const json& cs = summary["calibrate_static"];
    s.con.out << "calibrate_static " << static_id << ": " << str(cs, "status") << " after " << cs["iterations"]
              << " trials (" << str(cs, "reason") << ")\n";
    json rows = json::array();
    for (const auto& [k, v] : cs["targets"].items())
        rows.push_back({{"property", k}, {"target", v.value("value", 0.0)}, {"achieved", cs["achieved"].value(k, json())}});
    print_value(s.con.out, rows, true);
    s.con.out << "micro-parameters: " << cs["free_parameters"].dump() << '\n';
    s.con.out << "sweep " << sweep_id << ":\n";
    print_table(s.con.out, sweep_table(r2));
    const json& c3 = summary["calibrate"];
    if (c3["beta_n"].is_null())  // no answer: the closest run, said as such
        s.con.out << "calibrate " << cal_id << ": " << str(c3, "status") << ", no beta_n; closest run beta_n "
                  << cell(c3["best_beta_n"]) << " gave eta " << cell(c3["best_eta"]) << " (target "
                  << cell(c3["eta_target"]) << ")\n";
    else
        s.con.out << "calibrate " << cal_id << ": " << str(c3, "status") << ", beta_n " << cell(c3["beta_n"])
                  << ", eta " << cell(c3["eta_achieved"]) << " (target " << cell(c3["eta_target"]) << ")\n";
    return exit_ok;
}

struct Command {
    const char* name;
    const char* help;
    void (*define)(CLI::App&, Args&);
    int (*run)(Session&, const Args&);
};

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        {"submit", "submit a job: demcal submit <process> [--set k=v]... [--wait]", define_submit, cmd_submit},
        {"status", "show a job's status", define_status, cmd_status},
        {"wait", "wait for a job to finish (progress bar on a terminal)", define_wait, cmd_wait},
        {"result", "print a finished job's result JSON (or --csv [--part NAME])", define_result, cmd_result},
        {"export", "write a job's particle snapshots for ParaView: demcal export ID --vtk DIR", define_export, cmd_export},
        {"cancel", "stop a queued or running job (refuses a finished one: see rm)", define_cancel, cmd_cancel},
        {"rm", "delete a finished job and its result: demcal rm ID --yes", define_rm, cmd_rm},
        {"jobs", "list jobs, newest first", define_jobs, cmd_jobs},
        {"processes", "list the processes (scene kinds), or one process's inputs: demcal processes ID", define_processes,
         cmd_processes},
        {"workflow", "run a whole workflow: demcal workflow paper (calibrate_static -> sweep -> calibrate)",
         define_workflow, cmd_workflow},
    };
    return table;
}

std::string env_or(const char* name, std::string fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : std::move(fallback);
}

// Runs one command, mapping every failure to its exit code and one line on stderr.
int run_guarded(const Command& cmd, Session& s, const Args& a) {
    try {
        return cmd.run(s, a);
    } catch (const WaitTimeout& t) {
        s.end_bar();
        s.con.err << "demcal: " << t.message << '\n';
        return exit_timeout;
    } catch (const WaitInterrupted& i) {
        s.end_bar();
        s.con.err << "demcal: interrupted; job " << i.id << " keeps running on the server. Reattach: demcal wait "
                  << i.id << "; stop it: demcal cancel " << i.id << '\n';
        return exit_interrupted;
    } catch (const ConnectError& e) {
        s.end_bar();
        s.con.err << "demcal: error: " << e.what() << '\n';
        return exit_unreachable;
    } catch (const HttpFailure& f) {
        s.end_bar();
        return report_failure(s.con, f);
    } catch (const std::exception& e) {
        s.end_bar();
        s.con.err << "demcal: error: " << e.what() << '\n';
        return exit_usage;
    }
}

}  // namespace

int run_cli(int argc, const char* const* argv, Console con) {
    CLI::App app{"demcal: submit and follow DEM calibration jobs on a demcal-server"};
    app.require_subcommand(1);
    app.fallthrough();  // --json, --server, --token also after the subcommand
    Args a;
    a.server = env_or("DEMCAL_SERVER", "http://127.0.0.1:8080");
    a.token = env_or("DEMCAL_TOKEN", "");
    app.add_option("--server", a.server, "server URL (default: env DEMCAL_SERVER, else http://127.0.0.1:8080)");
    app.add_option("--token", a.token, "bearer token (default: env DEMCAL_TOKEN)");
    app.add_flag("--json", a.json_output, "machine-readable JSON on stdout");
    app.add_option("--http-timeout", a.http_timeout_s, "seconds to wait for each HTTP answer")->capture_default_str();
    std::vector<std::pair<CLI::App*, const Command*>> subs;
    for (const Command& cmd : commands()) {
        CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
        cmd.define(*sub, a);
        subs.emplace_back(sub, &cmd);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e, con.out, con.err);
        return rc == 0 ? exit_ok : exit_usage;
    }
    auto url = parse_server_url(a.server);
    if (!url) {
        con.err << "demcal: error: --server must look like http://host:port, got \"" << a.server << "\"\n";
        return exit_usage;
    }
    Session s{HttpClient(*url, a.token, std::chrono::milliseconds(static_cast<long long>(a.http_timeout_s * 1000))),
              con, a.json_output};
    for (const auto& [sub, cmd] : subs)
        if (sub->parsed()) return run_guarded(*cmd, s, a);
    return exit_usage;
}

}  // namespace demcal::client
