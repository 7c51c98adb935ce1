// fake_runner: a stand-in for demcal-run with the same command line, exit codes and stderr
// protocol, whose behaviour is chosen by the job's "steps" so server tests can exercise success,
// failure, crashes and cancellation in milliseconds and independently of the engine:
//   sleeps steps/10 ms (a wave job: $DEMCAL_FAKE_WAVE_MS if set), printing progress lines, then
//   steps % 10 == 1 -> "run failed: fake failure", exit 1
//   steps % 10 == 2 -> abort() (SIGABRT)
//   steps % 10 == 3 -> "invalid input: /steps: fake rejection", exit 2
//   steps % 10 == 4 -> sends SIGTERM to its parent (the server), then succeeds
//   steps % 10 == 5 -> a result holding a non-finite number ("energy": 1e999 as text)
//   otherwise       -> {"fake": true, "scene": ..., "steps": ...} on stdout, exit 0 (a wave job
//                      also gets eta = 0.01 + 0.05 dp_nratio, so sweeps and calibrations can finish)
// SIGTERM -> "run failed: run cancelled", exit 1. With DEMCAL_FAKE_LOG set, appends
// "start <job file name>" and "term <job file name>" lines to that file (one write each).

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

namespace {

std::atomic<bool> g_term{false};
void on_term(int) { g_term.store(true); }

void log_line(const std::string& line) {
    const char* path = std::getenv("DEMCAL_FAKE_LOG");
    if (!path) return;
    const int fd = ::open(path, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) return;
    const std::string l = line + "\n";
    [[maybe_unused]] auto n = ::write(fd, l.data(), l.size());
    ::close(fd);
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGTERM, on_term);
    if (argc < 2) {
        std::cerr << "invalid input: /: no job file\n";
        return 2;
    }
    const std::string path = argv[1];
    const std::string name = path.substr(path.find_last_of('/') + 1);
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    const auto job = nlohmann::json::parse(ss.str(), nullptr, false);
    if (job.is_discarded()) {
        std::cerr << "invalid input: /: malformed JSON\n";
        return 2;
    }
    log_line("start " + name);
    const auto params = job.value("params", nlohmann::json::object());
    const long long steps = params.value("steps", 0LL);
    // DEMCAL_FAKE_WAVE_MS: a wave job (a sweep's child) takes this long, so a test can catch a
    // sweep half done.
    const char* wave_ms = std::getenv("DEMCAL_FAKE_WAVE_MS");
    const auto total = std::chrono::milliseconds(job.value("scene", "") == "wave" && wave_ms ? std::atoll(wave_ms)
                                                                                            : steps / 10);
    const auto start = std::chrono::steady_clock::now();
    std::cerr << "fake runner: " << name << " for " << total.count() << " ms\n";
    while (std::chrono::steady_clock::now() - start < total) {
        if (g_term.load()) {
            log_line("term " + name);
            std::cerr << "run failed: run cancelled\n";
            return 1;
        }
        const double frac = std::chrono::duration<double>(std::chrono::steady_clock::now() - start) / total;
        std::cerr << nlohmann::json{{"progress", frac}, {"message", "fake step"}}.dump() << std::endl;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    switch (steps % 10) {
        case 1: std::cerr << "run failed: fake failure\n"; return 1;
        case 2: std::abort();
        case 3: std::cerr << "invalid input: /steps: fake rejection\n"; return 2;
        case 4: ::kill(::getppid(), SIGTERM); break;
        case 5: std::cout << "{\"fake\": true, \"energy\": {\"kinetic_j\": 1e999}}\n"; return 0;
        default: break;
    }
    nlohmann::json out{{"fake", true}, {"scene", job.value("scene", "")}, {"steps", steps}};
    if (out["scene"] == "wave") {
        // Enough of a wave result for the sweep and calibrate plans: eta rising with dp_nratio.
        const double beta = params.value("dp_nratio", 0.0);
        out["dp_nratio"] = beta;
        out["eta_peak_mean"] = out["eta_energy_mean"] = 0.01 + 0.05 * beta;
        out["cp_m_s"] = out["boundary_cp_m_s"] = 5000.0;
        out["mean_spacing_m"] = 1.0;
    }
    std::cout << out.dump(1) << '\n';
    log_line("done " + name);
    return 0;
}
