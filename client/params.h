#pragma once
// Building a job's inputs on the command line: --params file.json, then --set key=value in order.
// `--set a.b=1.5` sets inputs["a"]["b"] (objects created on the way); the value is parsed as JSON
// when it parses (1.5, true, [1,2], {"x":1}, "quoted") and is taken as a plain string otherwise.

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string_view>

namespace demcal::client {

class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

nlohmann::json parse_value(std::string_view text);
// Applies one "key.path=value" assignment; throws UsageError when malformed.
void apply_set(nlohmann::json& inputs, std::string_view assignment);

}  // namespace demcal::client
