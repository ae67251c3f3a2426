#include "db/host.hpp"

#include <ctime>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

namespace granstudy::db {

namespace {

std::string hostname() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

BuildInfo this_build() {
  BuildInfo b;
  b.host = hostname();
#ifdef GRANSTUDY_VERSION
  b.version = GRANSTUDY_VERSION;
#endif
#ifdef GRANSTUDY_GIT_REV
  b.git_rev = GRANSTUDY_GIT_REV;
#endif
#ifdef GRANSTUDY_BUILD_TYPE
  b.build_type = GRANSTUDY_BUILD_TYPE;
#endif
  // The compiler that built this binary, as it names itself.
#if defined(__clang__)
  b.compiler = std::string("clang++ ") + __clang_version__;
#elif defined(__GNUC__)
  b.compiler = std::string("g++ ") + __VERSION__;
#else
  b.compiler = "unknown compiler";
#endif
  return b;
}


namespace {

// Field 3 (state) and field 22 (start time, clock ticks since boot) of
// /proc/PID/stat; false if the process does not exist (or there is no /proc).
// The command name (field 2) may hold spaces and parentheses: fields are
// counted from the last ')'.
bool proc_stat(long pid, char& state, unsigned long long& start_ticks) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return false;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  const char* p = std::strrchr(buf, ')');
  if (!p) return false;
  if (std::sscanf(p + 1, " %c", &state) != 1) return false;
  // After ") S" come fields 4..: skip 18 of them to reach field 22.
  const char* q = p + 1;
  for (int field = 2; field < 22 && *q; ++q)
    if (*q == ' ') ++field;
  return std::sscanf(q, "%llu", &start_ticks) == 1;
}

}  // namespace

std::string make_owner_id() {
  std::random_device rd;
  char state = 0;
  unsigned long long start = 0;
  const long pid = ::getpid();
  if (!proc_stat(pid, state, start)) start = 0;
  // host:pid:start:nonce — the start time tells a reused PID from the owner.
  return hostname() + ":" + std::to_string(pid) + ":" + std::to_string(start) + ":" + std::to_string(rd());
}

bool owner_is_dead(const std::string& owner) {
  const auto a = owner.find(':');
  const auto b = owner.find(':', a == std::string::npos ? a : a + 1);
  if (a == std::string::npos || b == std::string::npos) return false;
  if (owner.substr(0, a) != hostname()) return false;  // another host: trust the lease
  const long pid = std::strtol(owner.substr(a + 1, b - a - 1).c_str(), nullptr, 10);
  if (pid <= 0) return false;
  if (pid == ::getpid()) return false;  // ourselves (an earlier claim of this process)
  char state = 0;
  unsigned long long start = 0;
  if (proc_stat(pid, state, start)) {
    if (state == 'Z' || state == 'X') return true;  // killed, not yet reaped: it will never renew its lease
    // host:pid:start:nonce (older ids are host:pid:nonce, without a start time).
    const auto c = owner.find(':', b + 1);
    if (c != std::string::npos) {
      const unsigned long long owner_start = std::strtoull(owner.substr(b + 1, c - b - 1).c_str(), nullptr, 10);
      if (owner_start != 0 && owner_start != start) return true;  // the PID now belongs to another process
    }
    return false;
  }
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

std::string owner_host(const std::string& owner) { return owner.substr(0, owner.find(':')); }

std::string owner_gone_why(const std::string& owner, const std::optional<double>& lease_expires, double now) {
  if (!lease_expires || *lease_expires < now) {
    if (!lease_expires) return "it holds no lease";
    const auto t = static_cast<std::time_t>(*lease_expires);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return std::string("its lease expired at ") + buf;
  }
  if (owner_is_dead(owner)) {
    const auto a = owner.find(':');
    const auto b = owner.find(':', a + 1);
    return "its process (pid " + owner.substr(a + 1, b - a - 1) + ") is gone";
  }
  return "";
}

}  // namespace granstudy::db
