// Who runs a job, and where: the build recorded with every run, and the
// owner identity behind a lease (host, process, its start time) with the
// liveness test that lets another process take over a dead owner's job.
#pragma once

#include <optional>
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

// Why a running job's owner is gone, or empty while it may still be alive:
// "its lease expired at 2026-12-24T18:02:11Z" (any host), "its process
// (pid 4711) is gone" (this host). The next run takes such a job over.
std::string owner_gone_why(const std::string& owner, const std::optional<double>& lease_expires, double now);

// The host an owner id names ("host:pid:start:nonce").
std::string owner_host(const std::string& owner);

}  // namespace granstudy::db
