#include "io/json_reader.h"

#include <cmath>

#include "core/error.h"

namespace demcal::io {

ObjectReader::ObjectReader(const nlohmann::json& object, std::string pointer)
    : object_(object), pointer_(std::move(pointer)) {
    if (!object_.is_object()) throw InputError(pointer_.empty() ? "/" : pointer_, "must be a JSON object");
}

void ObjectReader::allow(const std::string& key) { known_.insert(key); }

bool ObjectReader::has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json* ObjectReader::get(const std::string& key) {
    known_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
}

double as_number(const nlohmann::json& v, const std::string& pointer) {
    if (!v.is_number()) throw InputError(pointer, "must be a number (got " + v.dump() + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(pointer, "must be a finite number");
    return d;
}

double ObjectReader::number(const std::string& key, double fallback) {
    const auto* v = get(key);
    return v ? as_number(*v, pointer(key)) : fallback;
}

std::optional<double> ObjectReader::optional_number(const std::string& key) {
    const auto* v = get(key);
    if (!v || v->is_null()) return std::nullopt;
    return as_number(*v, pointer(key));
}

std::int64_t ObjectReader::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                                   std::int64_t max) {
    const auto* v = get(key);
    if (!v) return fallback;
    const double d = as_number(*v, pointer(key));
    if (d != std::floor(d))
        throw InputError(pointer(key), "must be a whole number (got " + v->dump() + ")");
    if (d < static_cast<double>(min) || d > static_cast<double>(max))
        throw InputError(pointer(key), "must be in [" + std::to_string(min) + ", " + std::to_string(max) +
                                           "] (got " + v->dump() + ")");
    return static_cast<std::int64_t>(d);
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
    const auto* v = get(key);
    if (!v) return fallback;
    if (!v->is_boolean()) throw InputError(pointer(key), "must be true or false (got " + v->dump() + ")");
    return v->get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
    const auto* v = get(key);
    if (!v) return fallback;
    if (!v->is_string()) throw InputError(pointer(key), "must be a string (got " + v->dump() + ")");
    return v->get<std::string>();
}

void ObjectReader::finish() const {
    for (const auto& [key, value] : object_.items()) {
        if (!known_.count(key)) throw InputError(pointer(key), "unknown key");
    }
}

}  // namespace demcal::io
