// Flights across processes: `mpirun -np N tvc-tune evaluate|<tuning>|...` (Open MPI, or srun under
// Slurm) splits every Monte Carlo set over N processes, each with its OpenMP threads (hybrid).
//
// Every process runs the whole command: it reads the same inputs, draws the same flight set and
// takes the same decisions; only the flights are divided. FlyAll (montecarlo.cpp) flies flight k
// on process k mod N and gathers every flight's metrics to every process in flight order, so each
// process holds the full result and every statistic, score and optimiser step is the same as in
// a single process, bit for bit, for any N and any thread count. Process 0 alone writes files and
// prints to standard output (the others' stdout goes to /dev/null; their stderr stays).
//
// Without an MPI launcher (no OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the environment) or
// in a build without MPI (TVC_WITH_MPI off or MPI not found), MPI is never initialised: one
// process, rank 0 of 1.
#pragma once

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace tvc::tuner {

class DistributedSession {
 public:
  // Initialises MPI when launched by an MPI launcher (MPI_THREAD_FUNNELED: only the main thread
  // calls MPI); silences standard output on processes other than 0.
  DistributedSession(int* argc, char*** argv);
  // Finalises MPI. Call Finish(exit_code) before: a process that fails (any exit status but 0 and
  // 3, the tuner's validated refusal) aborts the whole job, so no process waits for it in a
  // collective.
  ~DistributedSession();
  void Finish(int exit_code);
  DistributedSession(const DistributedSession&) = delete;
  DistributedSession& operator=(const DistributedSession&) = delete;
};

int ProcessRank();       // 0 without MPI
int ProcessCount();      // 1 without MPI
bool IsOutputProcess();  // rank 0: the process that writes files
bool BuiltWithMpi();

// All-gather of raw bytes: `local` holds this process's block; `counts[r]` the byte count of
// process r's block. Returns the blocks of processes 0..N-1, concatenated.
std::vector<unsigned char> AllGatherBytes(const std::vector<unsigned char>& local,
                                          const std::vector<int>& counts);

// The items of a set of n split round-robin: process r holds items r, r + N, r + 2N, ... of the
// set in `local`, in order. Returns all n items in set order, on every process.
template <typename T>
std::vector<T> GatherRoundRobin(std::vector<T> local, int n) {
  static_assert(std::is_trivially_copyable_v<T>, "gathered items travel as bytes");
  const int size = ProcessCount();
  if (size == 1) return local;
  std::vector<int> counts(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) {
    const int items = n / size + (r < n % size ? 1 : 0);
    counts[static_cast<std::size_t>(r)] = items * static_cast<int>(sizeof(T));
  }
  std::vector<unsigned char> bytes(local.size() * sizeof(T));
  if (!bytes.empty()) std::memcpy(bytes.data(), local.data(), bytes.size());
  const std::vector<unsigned char> all = AllGatherBytes(bytes, counts);
  std::vector<T> out(static_cast<std::size_t>(n));
  std::size_t offset = 0;
  for (int r = 0; r < size; ++r) {
    for (int k = r; k < n; k += size) {
      std::memcpy(&out[static_cast<std::size_t>(k)], all.data() + offset, sizeof(T));
      offset += sizeof(T);
    }
  }
  if (offset != all.size()) throw std::logic_error("GatherRoundRobin: block sizes disagree");
  return out;
}

}  // namespace tvc::tuner
