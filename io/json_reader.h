#pragma once
// Strict reading of a JSON object into a Def: every key must be known (a typo is an error, not
// silently ignored), every number finite and of the right kind. Errors are InputErrors whose
// field is the JSON pointer of the offending value.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace demcal::io {

class ObjectReader {
public:
    // Throws InputError(pointer) if `object` is not a JSON object.
    ObjectReader(const nlohmann::json& object, std::string pointer);

    // Marks a key as known even if absent (for keys handled elsewhere).
    void allow(const std::string& key);
    bool has(const std::string& key) const;
    // The raw value (marks the key known), or nullptr when absent.
    const nlohmann::json* get(const std::string& key);

    double number(const std::string& key, double fallback);
    std::optional<double> optional_number(const std::string& key);
    std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, const std::string& fallback);
    std::string pointer(const std::string& key) const { return pointer_ + "/" + key; }

    // Throws InputError naming the first unknown key.
    void finish() const;

private:
    const nlohmann::json& object_;
    std::string pointer_;
    std::set<std::string> known_;
};

// The value as a finite double, or InputError(pointer).
double as_number(const nlohmann::json& v, const std::string& pointer);

}  // namespace demcal::io
