#pragma once
// The class of a failed run, as the first words of its message: the runner prints
// "<class>: <detail>" on stderr, the server stores that text as the job's message and answers a
// failed job's results with 422 (invalid input) or 500 (the others). The spelling is part of the
// stored data and of what clients read: it must not change. One table maps it both ways.
//
// Header-only and free of JSON: demcal-run, the server's executors and their tests share it.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace demcal::io {

enum class FailureClass {
    invalid_input,  // the job's inputs were refused (demcal-run exit 2)
    run_failed,     // the run started and went bad, crashed or was stopped (exit 1, a signal)
    server_error,   // the server could not run it (a worker's own error)
};

inline constexpr std::array<std::pair<FailureClass, std::string_view>, 3> failure_class_names = {{
    {FailureClass::invalid_input, "invalid input"},
    {FailureClass::run_failed, "run failed"},
    {FailureClass::server_error, "server error"},
}};

constexpr std::string_view to_string(FailureClass c) {
    for (const auto& [k, name] : failure_class_names)
        if (k == c) return name;
    return "run failed";
}

// "<class>: <detail>": the message of a failed job.
inline std::string failure_message(FailureClass c, std::string_view detail) {
    std::string m(to_string(c));
    m += ": ";
    m += detail;
    return m;
}

// The class a message starts with ("invalid input: ..."), or nullopt for free text.
constexpr std::optional<FailureClass> failure_class_of(std::string_view message) {
    for (const auto& [k, name] : failure_class_names)
        if (message.size() > name.size() && message.substr(0, name.size()) == name && message[name.size()] == ':')
            return k;
    return std::nullopt;
}

}  // namespace demcal::io
