// SIGINT and SIGTERM ask a run to stop: the step in progress finishes, the run writes a final frame and
// closes its output, and the program exits with 128 + the signal's number (docs/reliability.md).
// A second signal stops the program at once (the output stays readable: docs/output.md).
#pragma once
#include <csignal>

namespace flotsam {

// Installs the handlers; stop_signal() is 0 until one arrives, then its number.
void install_stop_handlers();
int stop_signal();

}  // namespace flotsam
