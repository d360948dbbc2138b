// apps/cli/stop_signals.hpp: one handler for SIGINT and SIGTERM.
#include "apps/cli/stop_signals.hpp"

namespace primshade::cli {

namespace {

std::atomic<bool> gStop{false};  // lock-free on every target we build for
volatile std::sig_atomic_t gSignal = 0;

extern "C" void onStopSignal(int sig) {
    gSignal = sig;
    gStop.store(true);
}

}  // namespace

StopSignals::StopSignals() {
    gStop.store(false);
    gSignal = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    ::sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, &oldInt_);
    ::sigaction(SIGTERM, &sa, &oldTerm_);
}

StopSignals::~StopSignals() {
    ::sigaction(SIGINT, &oldInt_, nullptr);
    ::sigaction(SIGTERM, &oldTerm_, nullptr);
}

const std::atomic<bool>& StopSignals::requested() { return gStop; }

int StopSignals::exitCode() { return 128 + (gSignal != 0 ? static_cast<int>(gSignal) : SIGINT); }

}  // namespace primshade::cli
