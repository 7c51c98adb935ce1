#pragma once
// The demcal command line: subcommands as functions of (arguments, output streams) so tests can
// run them in-process. Exit codes (stable, for scripts):
//   0  the job (or the request) succeeded
//   1  the job failed or was dismissed
//   2  usage error, or the server refused the request (4xx: validation, unknown id, ...)
//   3  the server could not be reached (or answered 5xx)

#include <iosfwd>

namespace demcal::client {

inline constexpr int exit_ok = 0;
inline constexpr int exit_job_failed = 1;
inline constexpr int exit_usage = 2;
inline constexpr int exit_unreachable = 3;

struct Console {
    std::ostream& out;
    std::ostream& err;
    bool err_is_tty = false;  // progress bars only on a terminal
};

int run_cli(int argc, const char* const* argv, Console console);

}  // namespace demcal::client
