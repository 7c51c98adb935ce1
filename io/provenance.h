#pragma once
// Provenance: what a result needs to be reproduced (version, revision, build, parameters after
// defaults, seed, threads) and what it cost (wall time).

#include <nlohmann/json.hpp>

#include <string_view>

namespace demcal::io {

nlohmann::json provenance(std::string_view scene, const nlohmann::json& resolved_params, int threads,
                          double wall_time_s);

}  // namespace demcal::io
