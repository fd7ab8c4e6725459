#pragma once

// The processes of one `mjls` run. One process unless main() was started by an
// MPI launcher (mpirun, srun) in a build with MJLS_WITH_MPI (mpi_session.h);
// then `analyze` and `tune` split their studies over the processes
// (core::Communicator), every process runs the same command on the same input,
// and only rank 0 reports: it prints and writes files, the others are silent.

#include <functional>

#include "mjls/core/distribution.h"

namespace mjls::apps {

/// nullptr for a one-process run. Set once by main().
core::Communicator* Processes();
void SetProcesses(core::Communicator* processes);

/// Whether this process prints and writes files (rank 0, or the only one).
bool Reports();

/// Study threads per process when --threads is not given: the hardware
/// concurrency, or 1 under MPI (one process per core is the usual layout).
int DefaultThreads();

/// The value of every command's --threads: 0 (the default) is DefaultThreads();
/// a count above the hardware's is capped there, with a warning on stderr
/// (more threads than cores only slow the work and can exhaust the address
/// space); negative throws BadInput. Work splitters cap it further at the work
/// (core::ParallelFor: at most one thread per item).
int ResolveThreads(int requested);

/// Thrown on the processes that do not report when a step that only the
/// reporting process runs failed there: main() exits with `code`, silently.
struct SilentExit {
  int code;
};

/// Runs `step` (e.g. opening or appending to an output file) on the reporting
/// process only and makes its outcome known to all (a collective): when it
/// throws there, the exception is rethrown there and the other processes throw
/// SilentExit with the same exit code, so no process waits for one that stopped.
void OnReportingProcess(const std::function<void()>& step);

}  // namespace mjls::apps
