// How a calibration ended (or that it has not): one enum for the wave calibration (calibrate)
// and the static one (calibrate_static), spelled in results as to_string gives it.
#pragma once

namespace demcal {

enum class CalibrationStatus {
    running,      // more runs are planned
    converged,    // the best run meets the target within the tolerance: an answer
    exhausted,    // the run budget ended first; the best run so far is reported, not an answer
    unreachable,  // the model cannot reach the target within the parameters' bounds
    failed,       // a simulated value was not finite
};

constexpr const char* to_string(CalibrationStatus s) {
    switch (s) {
        case CalibrationStatus::running: return "running";
        case CalibrationStatus::converged: return "converged";
        case CalibrationStatus::exhausted: return "exhausted";
        case CalibrationStatus::unreachable: return "unreachable";
        case CalibrationStatus::failed: return "failed";
    }
    return "running";
}

}  // namespace demcal
