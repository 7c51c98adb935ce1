#include "io/provenance.h"

#include <cstdio>

#ifndef DEMCAL_VERSION
#define DEMCAL_VERSION "0.0.0"
#endif
#include "demcal_git_revision.h"  // generated at build time (cmake/git_revision.cmake)
#ifndef DEMCAL_BUILD_TYPE
#define DEMCAL_BUILD_TYPE "unknown"
#endif

#include <unistd.h>

#include <chrono>
#include <ctime>

namespace demcal::io {

std::string utc_now() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    std::tm tm{};
    ::gmtime_r(&t, &tm);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
    return buf;
}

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
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) == 0) p["host"] = std::string(host);
    return p;
}

}  // namespace demcal::io
