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
/// For a process started by a supervisor (the drones of `swarmplan launch`): asks the kernel to
/// send SIGTERM when the supervisor `parent` dies (PR_SET_PDEATHSIG), so the stop handler ends
/// the run cleanly instead of flying on unobserved. When `parent` is already gone (it died
/// before this call: getppid() differs), requests the stop at once and returns false. Call after
/// installStopHandlers().
bool stopWhenParentDies(int parent);

}  // namespace swarmplan::runtime
