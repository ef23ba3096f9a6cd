// Ctrl-C and TERM as a request to stop, for the commands that run long (batch, render): they
// poll stop_signal() between steps, clean up (kill children, drop a half-written file) and end
// with ErrorKind::kCancelled, instead of dying mid-write on the default action.
#pragma once

#include <string>

namespace a3d {

// SIGINT and SIGTERM noted while the object lives, not restarting interrupted calls (a poll()
// returns at once); the handlers before it are given back after. One at a time per process.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// The signal that asked the work to stop since the last StopSignals began; 0 while none did.
int stop_signal();

// "Interrupt (signal 2)": strsignal's name and the number, for messages.
std::string signal_text(int signal);

}  // namespace a3d
