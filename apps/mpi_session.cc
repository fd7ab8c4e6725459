#include "mpi_session.h"

#include <cstdlib>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>
#include <vector>

#include <mpi.h>

// Every call goes through MPI's profiling entry points (PMPI_*, standard in
// every implementation): Ipopt's sequential MUMPS (libdmumps_seq) exports
// stubs of MPI_Init, MPI_Comm_rank (always 0) and MPI_Finalize for its own use,
// and, loaded before libmpi, they would shadow the real ones.

namespace mjls::apps {
namespace {

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

// MPI_COMM_WORLD. MPI's default error handler (errors are fatal) ends the job
// on a failed call, so none returns an error code here.
class MpiCommunicator final : public core::Communicator {
 public:
  MpiCommunicator() {
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void AllReduceSum(std::vector<long long>* values) override {
    PMPI_Allreduce(MPI_IN_PLACE, values->data(), Count(values->size()), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  }
  void AllReduceMax(std::vector<double>* values) override {
    PMPI_Allreduce(MPI_IN_PLACE, values->data(), Count(values->size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  }
  void AllGather(std::vector<double>* values, const std::vector<int>& counts) override {
    if (static_cast<int>(counts.size()) != size_) throw std::logic_error("AllGather: expected one count per rank");
    std::vector<int> displacements(counts.size(), 0);
    long long total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displacements[r] = Count(static_cast<std::size_t>(total));
      total += counts[r];
    }
    if (total != static_cast<long long>(values->size())) throw std::logic_error("AllGather: counts do not add up");
    PMPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values->data(), counts.data(), displacements.data(),
                   MPI_DOUBLE, MPI_COMM_WORLD);
  }

 private:
  static int Count(std::size_t n) {
    if (n > 2147483647u) throw std::length_error("MPI: more than 2^31 - 1 values in one message");
    return static_cast<int>(n);
  }
  int rank_ = 0, size_ = 1;
};

void Silence() {
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) {
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    close(null);
  }
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedByMpi()) {
    const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
    if (tasks != nullptr && std::atoi(tasks) > 1) {
      launch_error_ = std::string("srun started ") + tasks +
                      " tasks without MPI: launch with srun --mpi=pmix (see srun --mpi=list) or mpirun";
      const char* task = std::getenv("SLURM_PROCID");
      if (task != nullptr && std::atoi(task) != 0) Silence();
    }
    return;
  }
  int provided = 0;
  PMPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  auto world = std::make_unique<MpiCommunicator>();
  if (world->rank() != 0) Silence();  // only rank 0 reports: the rest goes nowhere
  if (world->size() > 1) world_ = std::move(world);
}

MpiSession::~MpiSession() {
  if (initialized_) PMPI_Finalize();
}

void MpiSession::Abort(int code) {
  PMPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return
}

}  // namespace mjls::apps
