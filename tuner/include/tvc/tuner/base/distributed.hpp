// Flights across processes: `mpirun -np N tvc-tune evaluate|<tuning>|...` (Open MPI, or srun under
// Slurm) splits every Monte Carlo set over N processes, each with its OpenMP threads (hybrid).
//
// Every process runs the whole command: it reads the same inputs, draws the same flight set and
// takes the same decisions; only the flights are divided. FlyAll (montecarlo.cpp) deals the
// flights on demand (WorkDealer: process 0 hands out chunks, so a faster process flies more of
// them) and gathers every flight's metrics to every process in flight order (GatherByIndex), so
// each process holds the full result and every statistic, score and optimiser step is the same as
// in a single process, bit for bit, for any N, any thread count and any dealing. Process 0 alone
// writes files and prints to standard output (the others' stdout goes to /dev/null; their stderr
// stays).
//
// Without an MPI launcher (no OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the environment) or
// in a build without MPI (TVC_WITH_MPI off or MPI not found), MPI is never initialised: one
// process, rank 0 of 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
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

// The items [0, n) of a set dealt to the processes on demand. Process 0 keeps the count of what is
// dealt and answers the others' requests; each process asks for its next chunk while it flies the
// current one, so the answer is there when it is done. Chunks shrink as the set runs out
// (a quarter of what is left per process, at least `min_chunk`), so the processes end together.
// Main thread only (MPI_THREAD_FUNNELED). Process 0 must call Serve() now and then while it works
// (FlyAll does before each of its main thread's items), and every process Finish() at the end.
// Without MPI, or on one process, every chunk goes to this process.
class WorkDealer {
 public:
  WorkDealer(int n, int min_chunk);
  ~WorkDealer();
  WorkDealer(const WorkDealer&) = delete;
  WorkDealer& operator=(const WorkDealer&) = delete;
  // The next chunk [first, second) for this process; empty once the set is dealt.
  std::pair<int, int> Next();
  // Process 0: answers the requests that have arrived (does nothing elsewhere).
  void Serve();
  // Process 0: answers until every other process has been told the set is dealt.
  void Finish();

 private:
  std::pair<int, int> Take();
  int n_;
  int min_chunk_;
  int next_ = 0;       // process 0: the first item not yet dealt
  int told_done_ = 0;  // process 0: processes told the set is dealt
  bool finished_ = false;
  int grant_[2] = {0, 0};
  struct Pending;  // others: the receive of the answer (an MPI_Request)
  std::unique_ptr<Pending> pending_;
};

// All-gather of the items each process holds as (index, item) pairs, any number per process;
// every index of [0, n) must be held by exactly one process. Returns the n items in index order,
// on every process.
template <typename T>
std::vector<T> GatherByIndex(const std::vector<std::pair<int, T>>& local, int n) {
  static_assert(std::is_trivially_copyable_v<T>, "gathered items travel as bytes");
  constexpr std::size_t kRecord = sizeof(std::int32_t) + sizeof(T);
  const int size = ProcessCount();
  std::vector<unsigned char> count_bytes(sizeof(std::int32_t));
  const auto mine = static_cast<std::int32_t>(local.size());
  std::memcpy(count_bytes.data(), &mine, sizeof mine);
  const std::vector<unsigned char> all_counts = AllGatherBytes(
      count_bytes, std::vector<int>(static_cast<std::size_t>(size), sizeof(std::int32_t)));
  std::vector<int> counts(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) {
    std::int32_t c = 0;
    std::memcpy(&c, all_counts.data() + static_cast<std::size_t>(r) * sizeof c, sizeof c);
    counts[static_cast<std::size_t>(r)] = static_cast<int>(c * static_cast<std::int32_t>(kRecord));
  }
  std::vector<unsigned char> bytes(local.size() * kRecord);
  for (std::size_t i = 0; i < local.size(); ++i) {
    const auto index = static_cast<std::int32_t>(local[i].first);
    std::memcpy(bytes.data() + i * kRecord, &index, sizeof index);
    std::memcpy(bytes.data() + i * kRecord + sizeof index, &local[i].second, sizeof(T));
  }
  const std::vector<unsigned char> all = AllGatherBytes(bytes, counts);
  std::vector<T> out(static_cast<std::size_t>(n));
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  if (all.size() != static_cast<std::size_t>(n) * kRecord)
    throw std::logic_error("GatherByIndex: the processes hold other than n items");
  for (std::size_t off = 0; off < all.size(); off += kRecord) {
    std::int32_t index = 0;
    std::memcpy(&index, all.data() + off, sizeof index);
    if (index < 0 || index >= n || seen[static_cast<std::size_t>(index)])
      throw std::logic_error("GatherByIndex: an index missing or held twice");
    seen[static_cast<std::size_t>(index)] = true;
    std::memcpy(&out[static_cast<std::size_t>(index)], all.data() + off + sizeof index, sizeof(T));
  }
  return out;
}

}  // namespace tvc::tuner
