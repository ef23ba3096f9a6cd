#include "engine/stop_signals.h"

#include <signal.h>

#include <csignal>
#include <cstring>

namespace a3d {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
struct sigaction g_before_int {};
struct sigaction g_before_term {};

}  // namespace

StopSignals::StopSignals() {
  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = [](int signal) { g_stop_signal = signal; };
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &g_before_int);
  ::sigaction(SIGTERM, &action, &g_before_term);
}

StopSignals::~StopSignals() {
  ::sigaction(SIGINT, &g_before_int, nullptr);
  ::sigaction(SIGTERM, &g_before_term, nullptr);
}

int stop_signal() {
  return g_stop_signal;
}

std::string signal_text(int signal) {
  const char* name = ::strsignal(signal);
  return std::string(name ? name : "signal") + " (signal " + std::to_string(signal) + ")";
}

}  // namespace a3d
