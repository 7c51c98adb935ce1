#include "client/cli.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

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

struct Session {
    HttpClient client;
    Console con;
    bool json_output = false;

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
};

std::string str(const json& j, const char* key) {
    auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

int report_failure(const Console& con, const HttpFailure& f) {
    std::string line = "demcal: error " + std::to_string(f.status);
    if (auto t = str(f.problem, "title"); !t.empty()) line += " " + t;
    if (auto d = str(f.problem, "detail"); !d.empty()) line += ": " + d;
    con.err << line << '\n';
    if (str(f.problem, "type") == "urn:demcal:problem:job-failed" || f.status == 410) return exit_job_failed;
    return f.status >= 500 ? exit_unreachable : exit_usage;
}

int exit_for_status(const std::string& status) {
    if (status == "successful") return exit_ok;
    if (status == "failed" || status == "dismissed") return exit_job_failed;
    return exit_ok;
}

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

bool is_final(const std::string& status) {
    return status == "successful" || status == "failed" || status == "dismissed";
}

// Polls until the job is final; progress on stderr (a bar on a terminal, lines otherwise).
json wait_for(Session& s, const std::string& id, double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    std::string last_status;
    std::string last_message;
    int last_progress = -100;
    auto last_line = start;
    auto interval = std::chrono::milliseconds(200);
    int busy = 0;
    while (true) {
        json st;
        try {
            st = s.call("GET", "/jobs/" + id);
            busy = 0;
        } catch (const HttpFailure& f) {
            // 503 (the job store was busy, Retry-After): transient while the server is loaded
            if (f.status != 503 || ++busy > 20) throw;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            continue;
        }
        const std::string status = str(st, "status");
        const int progress = st.value("progress", 0);
        const auto now = std::chrono::steady_clock::now();
        if (s.con.err_is_tty) {
            draw_bar(s.con.err, st);
        } else if (status != last_status || progress >= last_progress + 10 ||
                   (str(st, "message") != last_message && now - last_line > std::chrono::seconds(5))) {
            s.con.err << status_line(st) << '\n';
            last_status = status;
            last_progress = progress;
            last_message = str(st, "message");
            last_line = now;
        }
        if (is_final(status)) {
            if (s.con.err_is_tty) s.con.err << '\n';
            return st;
        }
        if (timeout_s > 0 && now - start > std::chrono::duration<double>(timeout_s))
            throw UsageError("timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s waiting for job " + id);
        std::this_thread::sleep_for(interval);
        interval = std::min(interval * 3 / 2, std::chrono::milliseconds(2000));
    }
}

int finish_wait(Session& s, const json& st) {
    if (s.json_output)
        s.con.out << st.dump(2) << '\n';
    else
        s.con.out << status_line(st) << '\n';
    return exit_for_status(str(st, "status"));
}

// "rows.0.eta_peak" -> r["rows"][0]["eta_peak"]; throws UsageError when absent.
const json& at_path(const json& root, const std::string& path) {
    const json* node = &root;
    std::size_t start = 0;
    while (start <= path.size() && !path.empty()) {
        const auto dot = path.find('.', start);
        const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (node->is_object() && node->contains(part)) {
            node = &(*node)[part];
        } else if (node->is_array() && !part.empty() &&
                   std::all_of(part.begin(), part.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }) &&
                   std::stoul(part) < node->size()) {
            node = &(*node)[std::stoul(part)];
        } else {
            throw UsageError("the result has no \"" + path + "\"");
        }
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

// Prints a value for people: scalars bare, an array of objects as an aligned table, else JSON.
void print_value(std::ostream& out, const json& v, bool table) {
    if (table && v.is_array() && !v.empty() && v[0].is_object()) {
        std::vector<std::string> cols;
        for (const auto& row : v)
            for (const auto& [k, x] : row.items())
                if (std::find(cols.begin(), cols.end(), k) == cols.end() && !x.is_structured()) cols.push_back(k);
        std::vector<std::size_t> width(cols.size());
        for (std::size_t c = 0; c < cols.size(); ++c) {
            width[c] = cols[c].size();
            for (const auto& row : v) width[c] = std::max(width[c], cell(row.value(cols[c], json())).size());
        }
        auto line = [&](auto get) {
            std::string l;
            for (std::size_t c = 0; c < cols.size(); ++c) {
                std::string x = get(c);
                l += x + std::string(width[c] - x.size() + (c + 1 < cols.size() ? 2 : 0), ' ');
            }
            while (!l.empty() && l.back() == ' ') l.pop_back();
            out << l << '\n';
        };
        line([&](std::size_t c) { return cols[c]; });
        for (const auto& row : v) line([&](std::size_t c) { return cell(row.value(cols[c], json())); });
        return;
    }
    if (v.is_primitive()) {
        out << cell(v) << '\n';
        return;
    }
    out << v.dump(2) << '\n';
}

std::string env_or(const char* name, std::string fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : std::move(fallback);
}

}  // namespace

int run_cli(int argc, const char* const* argv, Console con) {
    CLI::App app{"demcal: submit and follow DEM calibration jobs on a demcal-server"};
    app.require_subcommand(1);
    std::string server = env_or("DEMCAL_SERVER", "http://127.0.0.1:8080");
    std::string token = env_or("DEMCAL_TOKEN", "");
    bool json_output = false;
    double timeout_s = 30;
    app.add_option("--server", server, "server URL (default: env DEMCAL_SERVER, else http://127.0.0.1:8080)");
    app.add_option("--token", token, "bearer token (default: env DEMCAL_TOKEN)");
    app.add_flag("--json", json_output, "machine-readable JSON on stdout");
    app.add_option("--http-timeout", timeout_s, "seconds to wait for each HTTP answer")->capture_default_str();

    std::string process, id, params_file, out_dir, status_filter, parent_filter, process_filter;
    std::vector<std::string> sets;
    bool wait = false;
    bool partial = false;
    double wait_timeout = 0;
    int limit = 20;

    auto* submit = app.add_subcommand("submit", "submit a job: demcal submit <process> [--set k=v]... [--wait]");
    submit->add_option("process", process, "process id (see `demcal processes`)")->required();
    submit->add_option("--set", sets, "set an input: key.path=value (JSON value, else string); repeatable");
    submit->add_option("--params", params_file, "JSON file with the inputs object (applied before --set)");
    submit->add_flag("--wait", wait, "wait for the job to finish; exit code tells how it ended");
    submit->add_option("--timeout", wait_timeout, "with --wait: give up after this many seconds (0 = never)");
    auto* status = app.add_subcommand("status", "show a job's status");
    status->add_option("id", id, "job id")->required();
    auto* waitc = app.add_subcommand("wait", "wait for a job to finish (progress bar on a terminal)");
    waitc->add_option("id", id, "job id")->required();
    waitc->add_option("--timeout", wait_timeout, "give up after this many seconds (0 = never)");
    std::string get_path;
    bool table = false;
    auto* result = app.add_subcommand("result", "print a finished job's result JSON");
    result->add_option("id", id, "job id")->required();
    result->add_option("--get", get_path, "print only this part, e.g. --get rows or --get provenance.seed");
    result->add_flag("--table", table, "print an array of objects (e.g. a sweep's rows) as a table");
    result->add_option("-o,--output", out_dir, "write <dir>/<id>.json instead of printing");
    result->add_flag("--partial", partial, "a running sweep/calibration: the results so far");
    auto* cancel = app.add_subcommand("cancel", "dismiss a job (stops it if running; removes it if finished)");
    cancel->add_option("id", id, "job id")->required();
    auto* jobs = app.add_subcommand("jobs", "list jobs, newest first");
    jobs->add_option("--status", status_filter, "accepted, running, successful, failed, dismissed (comma list)");
    jobs->add_option("--limit", limit, "at most this many")->check(CLI::Range(1, 1000))->capture_default_str();
    jobs->add_option("--parent", parent_filter, "only the children of this job");
    jobs->add_option("--process", process_filter, "only jobs of this process");
    auto* processes = app.add_subcommand("processes", "list the processes (scene kinds) the server runs");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e, con.out, con.err);
        return rc == 0 ? exit_ok : exit_usage;
    }

    auto url = parse_server_url(server);
    if (!url) {
        con.err << "demcal: error: --server must look like http://host:port, got \"" << server << "\"\n";
        return exit_usage;
    }
    Session s{HttpClient(*url, token, std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000))), con,
              json_output};
    try {
        if (*processes) {
            json list = s.call("GET", "/processes");
            if (json_output) {
                con.out << list.dump(2) << '\n';
            } else {
                for (const auto& p : list.value("processes", json::array()))
                    con.out << str(p, "id") << (p.value("dem:composite", false) ? "  (composite)  " : "  ")
                            << str(p, "title") << '\n';
            }
            return exit_ok;
        }
        if (*submit) {
            json inputs = json::object();
            if (!params_file.empty()) {
                std::ifstream f(params_file);
                if (!f) throw UsageError("cannot read " + params_file);
                std::stringstream ss;
                ss << f.rdbuf();
                inputs = json::parse(ss.str(), nullptr, false);
                if (inputs.is_discarded() || !inputs.is_object())
                    throw UsageError(params_file + " must hold a JSON object of inputs");
                if (inputs.size() == 1 && inputs.contains("inputs") && inputs["inputs"].is_object())
                    inputs = json(inputs["inputs"]);  // an execute request works too
            }
            for (const auto& a : sets) apply_set(inputs, a);
            json st = s.call("POST", "/processes/" + process + "/execution", json{{"inputs", inputs}}.dump(), 201);
            const std::string job_id = str(st, "jobID");
            if (!wait) {
                if (json_output)
                    con.out << st.dump(2) << '\n';
                else
                    con.out << job_id << '\n';
                return exit_ok;
            }
            con.err << "submitted " << job_id << '\n';
            return finish_wait(s, wait_for(s, job_id, wait_timeout));
        }
        if (*status) {
            json st = s.call("GET", "/jobs/" + id);
            if (json_output)
                con.out << st.dump(2) << '\n';
            else
                con.out << status_line(st) << '\n';
            return exit_ok;
        }
        if (*waitc) return finish_wait(s, wait_for(s, id, wait_timeout));
        if (*result) {
            json r = s.call("GET", "/jobs/" + id + "/results" + (partial ? "?partial=true" : ""));
            if (!out_dir.empty()) {
                fs::create_directories(out_dir);
                const fs::path file = fs::path(out_dir) / (id + ".json");
                std::ofstream f(file);
                f << r.dump(1) << '\n';
                if (!f) throw UsageError("cannot write " + file.string());
                con.out << file.string() << '\n';
            } else if (!get_path.empty() || table) {
                const json& part = get_path.empty() ? r : at_path(r, get_path);
                if (json_output)
                    con.out << part.dump() << '\n';
                else
                    print_value(con.out, part, table);
            } else {
                con.out << r.dump(json_output ? -1 : 2) << '\n';
            }
            return exit_ok;
        }
        if (*cancel) {
            json st = s.call("DELETE", "/jobs/" + id);
            if (json_output)
                con.out << st.dump(2) << '\n';
            else
                con.out << id << "  dismissed\n";
            return exit_ok;
        }
        if (*jobs) {
            std::string target = "/jobs?limit=" + std::to_string(limit);
            if (!status_filter.empty()) target += "&status=" + status_filter;
            if (!parent_filter.empty()) target += "&parent=" + parent_filter;
            if (!process_filter.empty()) target += "&processID=" + process_filter;
            json list = s.call("GET", target);
            if (json_output) {
                con.out << list.dump(2) << '\n';
            } else {
                for (const auto& j : list.value("jobs", json::array()))
                    con.out << str(j, "jobID") << "  " << str(j, "processID") << "  " << str(j, "status") << "  "
                            << j.value("progress", 0) << "%  " << str(j, "created") << '\n';
            }
            return exit_ok;
        }
    } catch (const ConnectError& e) {
        con.err << "demcal: error: " << e.what() << '\n';
        return exit_unreachable;
    } catch (const HttpFailure& f) {
        return report_failure(con, f);
    } catch (const UsageError& e) {
        con.err << "demcal: error: " << e.what() << '\n';
        return exit_usage;
    } catch (const std::exception& e) {
        con.err << "demcal: error: " << e.what() << '\n';
        return exit_usage;
    }
    return exit_usage;
}

}  // namespace demcal::client
