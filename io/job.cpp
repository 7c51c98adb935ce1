#include "io/job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/provenance.h"
#include "io/scene_registry.h"

namespace demcal::io {

namespace {

// A SAX pass that only tracks where it is, so a parse failure can name the JSON pointer of the
// offending value (e.g. /inputs/disks/0/radius for a 1e999 that overflows a double).
class PointerTracker : public nlohmann::json_sax<nlohmann::json> {
public:
    std::string pointer_at_error;

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(false); }
    bool start_array(std::size_t) override { return open(true); }
    bool key(string_t& k) override {
        frames_.back().key = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        for (std::size_t k = 0; k < frames_.size(); ++k) {
            const Frame& f = frames_[k];
            // The innermost array's failing element is the one after the last complete value.
            const long index = f.index + (k + 1 == frames_.size() ? 1 : 0);
            pointer_at_error.push_back('/');
            pointer_at_error.append(f.array ? std::to_string(index) : escape(f.key));
        }
        return false;
    }

private:
    struct Frame {
        bool array = false;
        long index = -1;  // arrays: the element being read
        std::string key;  // objects: the member being read
    };
    static std::string escape(const std::string& key) {
        std::string out;
        for (char ch : key) {
            if (ch == '~') out.append("~0");
            else if (ch == '/') out.append("~1");
            else out.push_back(ch);
        }
        return out;
    }
    bool value() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        return true;
    }
    bool open(bool array) {
        value();
        frames_.push_back({array, -1, {}});
        return frames_.size() <= 256;  // only called on text the capped parser accepted in depth
    }
    bool close() {
        frames_.pop_back();
        return true;
    }
    std::vector<Frame> frames_;
};

std::string pointer_of_failure(std::string_view text) {
    PointerTracker t;
    nlohmann::json::sax_parse(text.begin(), text.end(), &t, nlohmann::json::input_format_t::json, false);
    return t.pointer_at_error;
}

// Deepest bracket nesting of JSON text, counting only brackets outside strings; stops counting
// (returns max_depth + 1) as soon as the cap is passed. One pass over the bytes.
//
// Why not nlohmann's parser callback, which sees each object start with its depth: in 3.11.2 the
// callback parser, at every object end, searches the parent array for the object it just
// finished (json_sax_dom_callback_parser::end_object), which makes an array of N objects cost
// O(N^2): 290 s for a custom job of 1 M disks. This scan plus a plain parse is linear.
// Malformed text may be scanned wrongly (an unterminated string hides the rest); the parse that
// follows rejects it anyway.
int nesting_depth(std::string_view text, int max_depth) {
    int depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t k = 0; k < text.size(); ++k) {
        const char c = text[k];
        if (in_string) {
            if (c == '\\') ++k;  // the escaped character cannot end the string
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
            if (deepest > max_depth) return deepest;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

}  // namespace

nlohmann::json parse_json_capped(std::string_view text, int max_depth) {
    // A hostile body of 100 000 nested brackets is rejected before the parser sees it.
    if (nesting_depth(text, max_depth) > max_depth)
        throw InputError("/", "JSON nested deeper than " + std::to_string(max_depth) + " levels");
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError("/", std::string("malformed JSON: ") + e.what());
    } catch (const nlohmann::json::exception& e) {
        // out_of_range: a number beyond a double (1e999). Name where it is.
        const std::string pointer = pointer_of_failure(text);
        throw InputError(pointer.empty() ? "/" : pointer,
                         "number out of range: JSON numbers must be finite doubles (" + std::string(e.what()) + ")");
    }
}

Job job_from_json(const nlohmann::json& envelope) { return job_from_json(nlohmann::json(envelope)); }

Job job_from_json(nlohmann::json&& envelope) {
    if (!envelope.is_object()) throw InputError("/", "a job must be a JSON object {\"scene\":..., \"params\":{...}}");
    for (const auto& [key, value] : envelope.items()) {
        if (key != "scene" && key != "params")
            throw InputError("/" + key, "unknown key (a job has only \"scene\" and \"params\")");
    }
    if (!envelope.contains("scene") || !envelope["scene"].is_string())
        throw InputError("/scene", "missing or not a string");
    Job job;
    job.scene = envelope["scene"].get<std::string>();
    if (!find_scene(job.scene)) {
        std::string kinds;
        for (const auto& s : scene_kinds()) kinds += (kinds.empty() ? "" : ", ") + s.id;
        throw InputError("/scene", "unknown scene \"" + job.scene + "\" (known: " + kinds + ")");
    }
    if (envelope.contains("params")) {
        if (!envelope["params"].is_object()) throw InputError("/params", "must be a JSON object");
        job.params = std::move(envelope["params"]);  // no deep copy of a 1 M-disk array
    }
    return job;
}

Job parse_job(std::string_view text) { return job_from_json(parse_json_capped(text)); }

std::optional<std::string> first_non_finite(const nlohmann::json& v) {
    if (v.is_number_float()) {
        if (!std::isfinite(v.get<double>())) return std::string();
        return std::nullopt;
    }
    if (v.is_object()) {
        for (const auto& [k, x] : v.items())
            if (auto p = first_non_finite(x)) return "/" + k + *p;
    } else if (v.is_array()) {
        for (std::size_t k = 0; k < v.size(); ++k)
            if (auto p = first_non_finite(v[k])) return "/" + std::to_string(k) + *p;
    }
    return std::nullopt;
}

void require_finite_result(const nlohmann::json& result, std::string_view scene) {
    if (auto p = first_non_finite(result))
        throw RunError("the " + std::string(scene) + " result holds a non-finite number at " + *p +
                       ": the run blew up (likely an implausible input: a modulus, density, velocity or "
                       "timestep far from rock's; see the warnings and the process description's ranges)");
}

nlohmann::json run_job(const Job& job, const RunContext& ctx) {
    auto errors = validate(job.scene, job.params);
    if (!errors.empty()) throw InvalidInputs(std::move(errors));
    const std::string started = utc_now();
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json result = run_scene(job.scene, job.params, ctx);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    require_finite_result(result, job.scene);
    add_unusual_warnings(job.scene, job.params, result);
    nlohmann::json prov = provenance(job.scene, resolved_params(job.scene, job.params), ctx.threads, wall);
    prov["started"] = started;
    prov["finished"] = utc_now();
    if (auto key = specimen_cache_key(job.scene, job.params)) prov["specimen_cache_key"] = *key;
    result["provenance"] = std::move(prov);
    return result;
}

}  // namespace demcal::io
