#pragma once
// RunContext: everything a scene needs from its host, passed in rather than reached for.
//
// The core is a guest: it never spawns threads on its own, never prints and never exits. The host
// (demcal-run, a server worker, a test, a benchmark) decides where log lines and progress go,
// whether the run should stop, and how many OpenMP threads the force loop may use.

#include <atomic>
#include <functional>
#include <string>
#include <string_view>

namespace demcal {

enum class LogLevel { debug, info, warn };

struct RunContext {
    // Log sink; null means "discard".
    std::function<void(LogLevel, std::string_view)> log;
    // Progress in [0, 1] with a short human message; called at most a few times per second.
    std::function<void(double fraction, std::string_view message)> progress;
    // Set by the host to ask the run to stop; scenes poll it every few hundred steps.
    const std::atomic<bool>* cancel = nullptr;
    // OpenMP threads for the force loop (results are bit-identical for any value, see world.h).
    int threads = 1;
    // Directory for reusable artifacts (generated specimens); empty = in-memory cache only.
    std::string cache_dir;

    void info(std::string_view msg) const { if (log) log(LogLevel::info, msg); }
    void warn(std::string_view msg) const { if (log) log(LogLevel::warn, msg); }
    void report(double fraction, std::string_view msg) const { if (progress) progress(fraction, msg); }
    bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

}  // namespace demcal
