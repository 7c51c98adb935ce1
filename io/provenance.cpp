#include "io/provenance.h"

#ifndef DEMCAL_VERSION
#define DEMCAL_VERSION "0.0.0"
#endif
#ifndef DEMCAL_GIT_REVISION
#define DEMCAL_GIT_REVISION "unknown"
#endif
#ifndef DEMCAL_BUILD_TYPE
#define DEMCAL_BUILD_TYPE "unknown"
#endif

namespace demcal::io {

nlohmann::json provenance(std::string_view scene, const nlohmann::json& resolved_params, int threads,
                          double wall_time_s) {
    nlohmann::json p;
    p["software"] = "demcal";
    p["version"] = DEMCAL_VERSION;
    p["git_revision"] = DEMCAL_GIT_REVISION;
    p["build_type"] = DEMCAL_BUILD_TYPE;
    p["scene"] = scene;
    p["params"] = resolved_params;
    p["seed"] = resolved_params.value("seed", nlohmann::json());
    p["threads"] = threads;
    p["wall_time_s"] = wall_time_s;
    return p;
}

}  // namespace demcal::io
