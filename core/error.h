#pragma once
// The three tiers of error (STYLE §9):
//   - programmer bugs: assert();
//   - bad input: a Def is validated once at the boundary; InputError names the field, the value
//     and the valid range (demcal-run exits 2, the server answers 422);
//   - a run that goes bad (NaN, energy blow-up, cancelled): RunError says what happened and what
//     to change (demcal-run exits 1, the job fails with that message).

#include <stdexcept>
#include <string>

namespace demcal {

class InputError : public std::runtime_error {
public:
    // field: a JSON-pointer-like path, e.g. "/dp_nratio"
    InputError(std::string field, const std::string& message)
        : std::runtime_error(field + ": " + message), field_(std::move(field)), message_(message) {}
    const std::string& field() const { return field_; }
    const std::string& message() const { return message_; }

private:
    std::string field_;
    std::string message_;
};

class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Cancelled : public RunError {
public:
    Cancelled() : RunError("run cancelled") {}
};

}  // namespace demcal
