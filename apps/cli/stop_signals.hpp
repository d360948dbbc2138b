// SIGINT and SIGTERM as a request to stop, for the CLI's long commands (a sequence, a
// fit): while a StopSignals lives, the signals set a flag instead of killing the process,
// so the command drops or finishes what it is writing, leaves no partial file, and exits
// with 128 + the signal, as a shell expects.
#pragma once

#include <atomic>
#include <csignal>

namespace primshade::cli {

class StopSignals {
public:
    StopSignals();   // installs the handlers and clears an earlier request
    ~StopSignals();  // puts the old handlers back
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    // True once a signal arrived; a library polls it (fit::FitOptions::cancel).
    static const std::atomic<bool>& requested();
    static bool stopped() { return requested().load(); }
    // The exit status for the signal received: 128 + its number (SIGINT when none).
    static int exitCode();

private:
    struct sigaction oldInt_ {};
    struct sigaction oldTerm_ {};
};

}  // namespace primshade::cli
