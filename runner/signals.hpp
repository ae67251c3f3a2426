// SIGINT / SIGTERM: ask every running job to checkpoint and stop. The flag is
// the one piece of process-wide state in the runner; a signal handler can
// reach nothing else.
#pragma once

namespace granstudy::runner {

void install_stop_handlers();
void restore_default_handlers();
// 0 while running; the signal number once SIGINT or SIGTERM arrived.
int stop_signal();
// For tests and callers that stop a sweep themselves.
void request_stop(int signo);
void clear_stop();

}  // namespace granstudy::runner
