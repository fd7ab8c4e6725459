#pragma once

// MPI for the `mjls` executable (built only with MJLS_WITH_MPI; no MPI header
// here). MPI is initialized only when an MPI launcher started this process,
// so that a plain `mjls` in an MPI build runs exactly as in a build without.

#include <memory>
#include <string>

#include "mjls/core/distribution.h"

namespace mjls::apps {

class MpiSession {
 public:
  /// Under a launcher (OMPI_COMM_WORLD_SIZE from Open MPI's mpirun, PMIX_RANK
  /// from a PMIx launcher such as `srun --mpi=pmix`, PMI_RANK/PMI_SIZE from
  /// MPICH's Hydra or `srun --mpi=pmi2`): MPI_Init_thread (funneled: only the
  /// main thread calls MPI; the study's worker threads do not), and on ranks
  /// other than 0, stdout and stderr to /dev/null.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();  ///< MPI_Finalize, if initialized
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  /// MPI_COMM_WORLD when initialized with more than one process, else nullptr.
  core::Communicator* world() { return world_.get(); }
  /// Non-empty when Slurm started several tasks without an MPI launch (plain
  /// `srun` without `--mpi=pmix`): each would run the whole command alone and
  /// write the same files, so main() refuses (exit 2; task 0 prints it).
  const std::string& launch_error() const { return launch_error_; }
  /// Ends every process with `code` (MPI_Abort): for an error that may have
  /// left other processes waiting in a collective operation.
  [[noreturn]] void Abort(int code);

 private:
  bool initialized_ = false;
  std::string launch_error_;
  std::unique_ptr<core::Communicator> world_;
};

}  // namespace mjls::apps
