#include "client/params.h"

#include <algorithm>
#include <string>

namespace demcal::client {

nlohmann::json parse_value(std::string_view text) {
    // Depth-limited: a value typed on a command line has no business nesting deeper than this.
    int max_depth = 0;
    nlohmann::json::parser_callback_t cb = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        max_depth = std::max(max_depth, depth);
        return depth < 64;
    };
    auto j = nlohmann::json::parse(text.begin(), text.end(), cb, false);
    if (j.is_discarded() || max_depth >= 64) return std::string(text);
    return j;
}

void apply_set(nlohmann::json& inputs, std::string_view assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw UsageError("--set expects key=value (e.g. --set contact.emod=1e8), got \"" + std::string(assignment) + "\"");
    const std::string_view key = assignment.substr(0, eq);
    nlohmann::json* node = &inputs;
    std::size_t start = 0;
    std::string walked;
    while (true) {
        const auto dot = key.find('.', start);
        const std::string part(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (part.empty()) throw UsageError("--set: empty key segment in \"" + std::string(key) + "\"");
        if (!node->is_object()) {
            if (!node->is_null()) throw UsageError("--set " + std::string(key) + ": " + walked + " is not an object");
            *node = nlohmann::json::object();
        }
        walked += (walked.empty() ? "" : ".") + part;
        node = &(*node)[part];
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }
    *node = parse_value(assignment.substr(eq + 1));
}

}  // namespace demcal::client
