#pragma once
// The minimum image of a separation along a periodic direction: d - period * round(d / period).

#include <cmath>

namespace demcal {

// Bit for bit d - period * std::round(d / period), without the call to round for the |d/period|
// < 1.5 of every separation of wrapped positions (round was 3 % of a periodic wave strip's
// step): for those, round(q) is 0 or +-1 and d - period * (+-1) is exactly d -+ period.
inline double min_image(double d, double period) {
    const double q = d / period;
    if (q < 0.5 && q > -0.5) return d + 0.0;  // round(q) = +-0: d, and +0 for d = -0, as the formula
    if (q < 1.5 && q > -1.5) return q > 0.0 ? d - period : d + period;
    return d - period * std::round(q);
}

// min_image as selects, for the vectorised loops (pair_geometry.cpp, body_update.cpp): every case
// is computed and one kept, and round (half away from zero) comes from trunc, which is an
// instruction: q - trunc(q) is exact, and so is trunc(q) +- 1. The same bits as min_image for
// every d (tests/core/test_min_image.cpp).
inline double min_image_select(double d, double period) {
    const double q = d / period;
    const double t = std::trunc(q);
    const double rounded = std::abs(q - t) >= 0.5 ? t + std::copysign(1.0, q) : t;
    const double far = d - period * rounded;
    const bool near = (q < 0.5) & (q > -0.5);
    const bool within = (q < 1.5) & (q > -1.5);
    return near ? d + 0.0 : within ? (q > 0.0 ? d - period : d + period) : far;
}

}  // namespace demcal
