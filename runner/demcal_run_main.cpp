// demcal-run: the engine's own runner. One job's JSON in (file argument or stdin), its result JSON
// out on stdout, log lines on stderr. No server, no database: this is what a worker runs as a child
// process, what a cluster node runs, and what a user puts in a batch script.
//
// Exit codes: 0 success; 2 invalid input (one line naming the field, value and range); 1 the run
// failed (NaN, blow-up, cancelled by SIGTERM/SIGINT).
//
// With --progress, progress is written to stderr as one JSON object a line:
//   {"progress": 0.42, "message": "step 4200 of 10000"}
// so a parent process can parse it; every other stderr line is a plain log line.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "io/failure_class.h"
#include "io/job.h"
#include "io/scene_registry.h"
#include "omp_wait_policy.h"

namespace {

std::atomic<bool> g_cancel{false};

void on_signal(int) { g_cancel.store(true); }

std::string read_all(std::istream& in) {
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
    demcal::use_passive_omp_wait(argv);
    CLI::App app{"demcal-run: run one demcal job (JSON in, result JSON out)"};
    std::string input = "-";
    bool progress = false;
    int threads = 0;
    std::string cache_dir;
    app.add_option("job", input, "job JSON file ({\"scene\":..., \"params\":{...}}), - for stdin");
    app.add_flag("--progress", progress, "write JSON progress lines to stderr");
    app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 1024));
    app.add_option("--cache-dir", cache_dir, "directory for reusable specimens (default: none)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }

    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);

    std::mutex err_mutex;
    demcal::RunContext ctx;
    ctx.cancel = &g_cancel;
    ctx.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    ctx.cache_dir = cache_dir;
    ctx.log = [&](demcal::LogLevel level, std::string_view msg) {
        std::lock_guard lock(err_mutex);
        std::cerr << (level == demcal::LogLevel::warn ? "warning: " : "") << msg << '\n';
    };
    auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    if (progress) {
        ctx.progress = [&](double f, std::string_view msg) {
            auto now = std::chrono::steady_clock::now();
            if (now - last < std::chrono::milliseconds(200) && f < 1.0) return;
            last = now;
            std::lock_guard lock(err_mutex);
            std::cerr << nlohmann::json{{"progress", f}, {"message", msg}}.dump() << std::endl;
        };
    }

    std::string text;
    if (input == "-") {
        text = read_all(std::cin);
    } else {
        std::ifstream f(input);
        if (!f) {
            std::cerr << "error: cannot open job file " << input << '\n';
            return 2;
        }
        text = read_all(f);
    }

    try {
        demcal::io::Job job = demcal::io::parse_job(text);
        nlohmann::json result = demcal::io::run_job(job, ctx);
        std::cout << result.dump(1) << '\n';
        return 0;
    } catch (const demcal::InputError& e) {
        std::cerr << demcal::io::failure_message(demcal::io::FailureClass::invalid_input, e.what()) << '\n';
        return 2;
    } catch (const std::exception& e) {  // RunError and the rest
        std::cerr << demcal::io::failure_message(demcal::io::FailureClass::run_failed, e.what()) << '\n';
        return 1;
    }
}
