#include "server/run_output.h"

#include <nlohmann/json.hpp>

#include "io/failure_class.h"

#include <algorithm>
#include <cmath>

namespace demcal::server {

std::optional<ProgressLine> parse_progress_line(const std::string& line) {
    if (line.empty() || line.front() != '{') return std::nullopt;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("progress") || !j["progress"].is_number()) return std::nullopt;
    const double f = j["progress"].get<double>();
    ProgressLine p;
    p.percent = std::isfinite(f) ? static_cast<int>(std::clamp(f, 0.0, 1.0) * 100.0) : 0;
    if (j.contains("message") && j["message"].is_string()) p.message = j["message"];
    return p;
}

std::string explain_failure(const std::deque<std::string>& lines) {
    for (auto it = lines.rbegin(); it != lines.rend(); ++it)
        if (io::failure_class_of(*it)) return *it;
    return lines.empty() ? std::string() : lines.back();
}

}  // namespace demcal::server
