#include "stop_request.hpp"

namespace flotsam {

namespace {
volatile std::sig_atomic_t requested = 0;

extern "C" void on_stop_signal(int signal) {
  requested = signal;
  // the next one takes the default action: a run that does not stop can still be stopped
  std::signal(signal, SIG_DFL);
}
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int stop_signal() { return requested; }

}  // namespace flotsam
