// Ctrl-C and SIGTERM stop a run between frames: the frame being made is finished and written,
// then the run ends (exit 130). A second signal ends the process at once.
#pragma once

namespace meniscus::pipeline {

/// Installs the SIGINT and SIGTERM handlers (the command line does, tests need not).
void install_stop_handlers();
/// Whether a stop was asked for since the handlers were installed.
bool stop_requested();

}  // namespace meniscus::pipeline
