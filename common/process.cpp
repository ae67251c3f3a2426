#include "common/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace granstudy::common {

namespace {

// The caller's environment with `extra` set over it.
std::vector<std::string> environment_with(const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& [name, value] : extra) replaced = replaced || entry.rfind(name + "=", 0) == 0;
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [name, value] : extra) env.push_back(name + "=" + value);
  return env;
}

std::vector<char*> c_strings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const auto& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

// Reads both pipes until both close (a full pipe would block the child);
// a stream with no pipe (-1) is skipped.
void drain(int out_fd, int err_fd, ProcessResult& r) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = (out_fd >= 0) + (err_fd >= 0);
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
}

}  // namespace

std::optional<std::string> find_program(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) == 0) return name;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = dirs.find(':', start);
    const std::string dir = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const std::string full = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(full.c_str(), X_OK) == 0) return full;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return std::nullopt;
}

ProcessResult run_program(const std::vector<std::string>& argv, const ProgramOptions& options) {
  ProcessResult r;
  if (argv.empty()) return r;
  auto exe = find_program(argv[0]);
  if (!exe) {
    r.err = argv[0] + ": not found on PATH";
    return r;
  }
  // The child changes directory first: every path it is handed is made absolute here.
  namespace fs = std::filesystem;
  *exe = fs::absolute(*exe).string();
  const std::string out_file = options.stdout_path.empty() ? "" : fs::absolute(options.stdout_path).string();
  const std::string err_file = options.stderr_path.empty() ? "" : fs::absolute(options.stderr_path).string();
  int out_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1};
  if ((out_file.empty() && ::pipe(out_pipe) != 0) || (err_file.empty() && ::pipe(err_pipe) != 0)) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1]})
      if (fd >= 0) ::close(fd);
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!options.working_directory.empty())
    posix_spawn_file_actions_addchdir_np(&fa, options.working_directory.c_str());
  const int flags = O_WRONLY | O_CREAT | O_TRUNC;
  if (out_file.empty()) {
    posix_spawn_file_actions_adddup2(&fa, out_pipe[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  } else {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_file.c_str(), flags, 0644);
  }
  if (err_file.empty()) {
    posix_spawn_file_actions_adddup2(&fa, err_pipe[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  } else {
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_file.c_str(), flags, 0644);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  if (!options.sigterm_as_caller) sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGUSR1);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const std::vector<std::string> env = environment_with(options.extra_environment);
  std::vector<char*> args = c_strings(argv), envp = c_strings(env);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe->c_str(), &fa, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  for (int fd : {out_pipe[1], err_pipe[1]})
    if (fd >= 0) ::close(fd);
  if (rc != 0) {
    for (int fd : {out_pipe[0], err_pipe[0]})
      if (fd >= 0) ::close(fd);
    r.err = argv[0] + ": cannot start" +
            (options.working_directory.empty() ? "" : " in " + options.working_directory) + ": " + std::strerror(rc);
    return r;
  }
  drain(out_pipe[0], err_pipe[0], r);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.exit_status = 128 + WTERMSIG(status);
  return r;
}

}  // namespace granstudy::common
