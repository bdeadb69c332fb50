#pragma once
// Process-wide logging: spdlog with an asynchronous logger, so a log call on the loop thread only formats
// into a preallocated queue slot and never waits on the terminal or the journal.

#include <string>
#include <string_view>

namespace robogame::logging {

enum class Destination { kTerminal, kJournal };

// The journal when systemd started us with its stream connected (JOURNAL_STREAM is set), else the terminal.
Destination detect_destination();

// Installs the async default logger at `level` (trace, debug, info, warn, error, critical, off).
// Returns false with `error` set when the level name is unknown; the previous logger then stays in place.
bool setup_logging(std::string_view level, Destination destination, std::string& error);

// Flushes and stops the logging thread; call before exit so that the last lines are not lost.
void shutdown_logging();

}  // namespace robogame::logging
