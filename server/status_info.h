#pragma once
// JobRecord -> OGC API - Processes statusInfo JSON (1.0 field names), with demcal's namespaced
// extras: "dem:attempt", "dem:children" (composites), "dem:parent".

#include <nlohmann/json.hpp>

#include "server/job_store.h"

namespace demcal::server {

nlohmann::json status_info(const JobRecord& job);

}  // namespace demcal::server
