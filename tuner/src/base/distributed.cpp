#include "tvc/tuner/base/distributed.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>

#ifdef TVC_HAVE_MPI
#include <mpi.h>
#endif

namespace tvc::tuner {

namespace {

int g_rank = 0;
int g_size = 1;
bool g_mpi = false;

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

}  // namespace

DistributedSession::DistributedSession(int* argc, char*** argv) {
#ifdef TVC_HAVE_MPI
  if (!LaunchedByMpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  if (g_rank != 0) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      close(null);
    }
  }
#else
  (void)argc;
  (void)argv;
  (void)LaunchedByMpi;
#endif
}

void DistributedSession::Finish(int exit_code) {
#ifdef TVC_HAVE_MPI
  // 0 and 3 (a validated refusal) are outcomes every process reaches together; anything else
  // (bad input, an I/O error, an interruption) may be one process's alone: end the whole job.
  if (g_mpi && exit_code != 0 && exit_code != 3 && g_size > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#else
  (void)exit_code;
#endif
}

DistributedSession::~DistributedSession() {
#ifdef TVC_HAVE_MPI
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
#endif
}

int ProcessRank() { return g_rank; }
int ProcessCount() { return g_size; }
bool IsOutputProcess() { return g_rank == 0; }

bool BuiltWithMpi() {
#ifdef TVC_HAVE_MPI
  return true;
#else
  return false;
#endif
}

std::vector<unsigned char> AllGatherBytes(const std::vector<unsigned char>& local,
                                          const std::vector<int>& counts) {
  std::vector<int> displacements(counts.size(), 0);
  std::partial_sum(counts.begin(), counts.end() - 1, displacements.begin() + 1);
  const std::size_t total = static_cast<std::size_t>(displacements.back() + counts.back());
  if (static_cast<int>(local.size()) != counts[static_cast<std::size_t>(g_rank)]) {
    throw std::logic_error("AllGatherBytes: this process's block has the wrong size");
  }
  std::vector<unsigned char> all(total);
#ifdef TVC_HAVE_MPI
  if (g_mpi) {
    MPI_Allgatherv(local.data(), static_cast<int>(local.size()), MPI_BYTE, all.data(),
                   counts.data(), displacements.data(), MPI_BYTE, MPI_COMM_WORLD);
    return all;
  }
#endif
  all = local;
  return all;
}

namespace {
#ifdef TVC_HAVE_MPI
constexpr int kTagAsk = 7101;    // a process asks process 0 for its next chunk
constexpr int kTagGrant = 7102;  // process 0's answer: {first, end}, empty when all is dealt
#endif
}  // namespace

struct WorkDealer::Pending {
#ifdef TVC_HAVE_MPI
  MPI_Request request = MPI_REQUEST_NULL;
#endif
};

WorkDealer::WorkDealer(int n, int min_chunk)
    : n_(n), min_chunk_(std::max(1, min_chunk)), pending_(std::make_unique<Pending>()) {}

WorkDealer::~WorkDealer() = default;

std::pair<int, int> WorkDealer::Take() {
  const int left = n_ - next_;
  const int chunk = std::min(left, std::max(min_chunk_, left / (4 * g_size)));
  const std::pair<int, int> c{next_, next_ + chunk};
  next_ += chunk;
  return c;
}

std::pair<int, int> WorkDealer::Next() {
#ifdef TVC_HAVE_MPI
  if (g_mpi && g_size > 1 && g_rank != 0) {
    MPI_Request* req = &pending_->request;
    auto ask = [&] {
      int nothing = 0;
      MPI_Send(&nothing, 1, MPI_INT, 0, kTagAsk, MPI_COMM_WORLD);
      MPI_Irecv(grant_, 2, MPI_INT, 0, kTagGrant, MPI_COMM_WORLD, req);
    };
    if (finished_) return {0, 0};
    if (*req == MPI_REQUEST_NULL) ask();  // the first call: nothing asked yet
    MPI_Wait(req, MPI_STATUS_IGNORE);     // (sets *req back to MPI_REQUEST_NULL)
    const std::pair<int, int> c{grant_[0], grant_[1]};
    if (c.first < c.second) {
      ask();  // the next chunk's answer travels while this one flies
    } else {
      finished_ = true;
    }
    return c;
  }
#endif
  Serve();
  return Take();
}

void WorkDealer::Serve() {
#ifdef TVC_HAVE_MPI
  if (!g_mpi || g_size == 1 || g_rank != 0) return;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &flag, &status);
    if (flag == 0) return;
    int nothing = 0;
    MPI_Recv(&nothing, 1, MPI_INT, status.MPI_SOURCE, kTagAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const std::pair<int, int> c = Take();
    int grant[2] = {c.first, c.second};
    MPI_Send(grant, 2, MPI_INT, status.MPI_SOURCE, kTagGrant, MPI_COMM_WORLD);
    if (c.first >= c.second) ++told_done_;
  }
#endif
}

void WorkDealer::Finish() {
#ifdef TVC_HAVE_MPI
  if (!g_mpi || g_size == 1 || g_rank != 0) return;
  while (told_done_ < g_size - 1) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &status);
    Serve();
  }
#endif
}

}  // namespace tvc::tuner
