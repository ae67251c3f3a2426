// Who runs a job, and where: the build recorded with every run, and the
// owner identity behind a lease (host, process, its start time) with the
// liveness test that lets another process take over a dead owner's job.
#pragma once

#include <string>

namespace granstudy::db {

// Where and by what a run happened (the `runs` table).
struct BuildInfo {
  std::string host, version, git_rev, compiler, build_type;
};
BuildInfo this_build();

// A process identity for leases: host:pid:start:nonce (start: the process's
// start time from /proc, so that a reused PID is not taken for the owner).
std::string make_owner_id();
// True if owner names a process on this host that no longer exists, is a
// zombie (killed, not yet reaped), or whose PID now belongs to a process
// started at another time.
bool owner_is_dead(const std::string& owner);

}  // namespace granstudy::db
