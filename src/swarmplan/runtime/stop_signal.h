// SIGINT / SIGTERM as a stop request: the handler only sets a flag that the runtime loops poll
// (async-signal-safe), so every process exits through its normal path and still writes its
// results.
#pragma once

namespace swarmplan::runtime {

/// Installs the handler for SIGINT and SIGTERM (idempotent).
void installStopHandlers();
/// True once SIGINT or SIGTERM arrived (or requestStop() was called).
[[nodiscard]] bool stopRequested();
/// The signal that asked to stop, 0 if none (or requestStop()).
[[nodiscard]] int stopSignal();
void requestStop();

}  // namespace swarmplan::runtime
