#pragma once
// What the HTTP layer asks of the execution side. The worker pool implements it; router tests
// use a recording fake.

#include <string>
#include <vector>

namespace demcal::server {

class JobControl {
public:
    virtual ~JobControl() = default;
    // New work was queued: wake an idle worker.
    virtual void notify_work() = 0;
    // These jobs were dismissed while running: stop their processes now (SIGTERM, then SIGKILL).
    virtual void cancel(const std::vector<std::string>& job_ids) = 0;
};

}  // namespace demcal::server
