#pragma once
// Helpers for validating a Def once at the boundary (STYLE §9): each throws InputError naming
// the field, saying what is wanted and what was given.

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace demcal::check {

inline std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

inline void require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw InputError(field, what);
}

inline void require(bool ok, const std::string& field, const std::string& what, double value) {
    if (!ok) throw InputError(field, what + " (got " + num(value) + ")");
}

inline void finite(double v, const std::string& field) { require(std::isfinite(v), field, "must be a finite number", v); }

inline void positive(double v, const std::string& field) {
    finite(v, field);
    require(v > 0.0, field, "must be > 0", v);
}

inline void non_negative(double v, const std::string& field) {
    finite(v, field);
    require(v >= 0.0, field, "must be >= 0", v);
}

}  // namespace demcal::check
