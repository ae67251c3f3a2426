// SIGINT / SIGTERM / SIGUSR1: ask every running job to checkpoint and stop.
// SIGUSR1 is Slurm's warning before a time limit (sbatch --signal=B:USR1@S):
// the sweep stops the same way and its caller may requeue itself. The flag is
// the one piece of process-wide state in the runner; a signal handler can
// reach nothing else.
#pragma once

namespace granstudy::runner {

void install_stop_handlers();
void restore_default_handlers();
// 0 while running; the signal number once SIGINT, SIGTERM or SIGUSR1 arrived.
int stop_signal();

}  // namespace granstudy::runner
