// The handler only sets a flag and restores the default action, so a second signal kills.
#include "pipeline/stop_request.hpp"

#include <csignal>

namespace meniscus::pipeline {
namespace {

volatile std::sig_atomic_t stop_flag = 0;

extern "C" void on_stop_signal(int sig) {
  stop_flag = 1;
  std::signal(sig, SIG_DFL);
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() { return stop_flag != 0; }

}  // namespace meniscus::pipeline
