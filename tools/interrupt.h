#pragma once
/// \file
/// SIGINT and SIGTERM (Ctrl-C, and the scheduler's notice before SIGKILL: Slurm, Kubernetes,
/// systemd) as a request to stop: the first one sets a flag the run or campaign polls, so that it
/// ends with status `interrupted` and writes its outputs (a campaign flushes its journal and can be
/// resumed); the handler is then reset, so a second signal ends the process at once.

#include <atomic>
#include <csignal>

namespace helisim::tools {

/// Installs the handlers for its lifetime (restoring the previous ones after). One at a time.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  /// Set when the first signal arrived (for sim::RunOptions::stop, campaign options).
  const std::atomic<bool>* flag() const;
  /// The signal received (0: none).
  int signal() const;
  /// The exit code of an interrupted command: 128 + the signal, as a shell reports a process the
  /// signal ended (130 for SIGINT, 143 for SIGTERM).
  int exit_code() const { return 128 + (signal() ? signal() : SIGINT); }

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace helisim::tools
