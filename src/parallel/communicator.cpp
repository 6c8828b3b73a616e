#include "coralsph/parallel/communicator.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#ifdef CORALSPH_WITH_MPI
// The C API only: the C++ bindings (deprecated) need a library of their own.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace coralsph {

namespace {
// The run's processes: set once by start_processes, read by world().
Communicator& the_world() {
  static Communicator c;
  return c;
}
#ifdef CORALSPH_WITH_MPI
bool started_mpi = false;

// mpirun (Open MPI, MPICH) and srun set these for each process they start;
// without them coralsph does not initialise MPI, so that a plain run never
// depends on an MPI runtime's set-up.
bool started_by_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_STEP_NUM_TASKS"})
    if (std::getenv(v)) return true;
  return false;
}
#endif
}  // namespace

int launched_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* n = std::getenv(v)) return std::max(1, std::atoi(n));
  return 1;
}

bool built_with_mpi() {
#ifdef CORALSPH_WITH_MPI
  return true;
#else
  return false;
#endif
}

Communicator start_processes(int* argc, char*** argv) {
#ifdef CORALSPH_WITH_MPI
  if (started_by_launcher()) {
    int provided = 0;
    // Only the master thread calls MPI (between OpenMP regions).
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    started_mpi = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &the_world().rank);
    MPI_Comm_size(MPI_COMM_WORLD, &the_world().size);
  }
#else
  (void)argc;
  (void)argv;
#endif
  return the_world();
}

void stop_processes() {
#ifdef CORALSPH_WITH_MPI
  if (started_mpi) MPI_Finalize();
  started_mpi = false;
#endif
}

Communicator world() { return the_world(); }

int processes_on_this_machine() {
#ifdef CORALSPH_WITH_MPI
  if (!started_mpi) return 1;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int size = 1;
  MPI_Comm_size(node, &size);
  MPI_Comm_free(&node);
  return size;
#else
  return 1;
#endif
}

#ifdef CORALSPH_WITH_MPI
double max_over_ranks(const Communicator& c, double value) {
  if (!c.parallel()) return value;
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

std::uint64_t min_over_ranks(const Communicator& c, std::uint64_t value) {
  if (!c.parallel()) return value;
  unsigned long long in = value, out = value;
  MPI_Allreduce(&in, &out, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

bool any_over_ranks(const Communicator& c, bool value) {
  if (!c.parallel()) return value;
  int in = value ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return out != 0;
}

void sum_over_ranks(const Communicator& c, std::vector<std::uint64_t>& values) {
  if (!c.parallel() || values.empty()) return;
  static_assert(sizeof(unsigned long long) == sizeof(std::uint64_t));
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_UNSIGNED_LONG_LONG, MPI_SUM,
                MPI_COMM_WORLD);
}

void exchange_known_bytes(const Communicator& c, const std::vector<std::vector<char>>& send,
                          std::vector<std::vector<char>>& receive) {
  receive.resize(static_cast<std::size_t>(c.size));
  std::vector<MPI_Request> requests;
  requests.reserve(2 * static_cast<std::size_t>(c.size));
  for (int q = 0; q < c.size; ++q) {
    if (q == c.rank || receive[q].empty()) continue;
    requests.emplace_back();
    MPI_Irecv(receive[q].data(), static_cast<int>(receive[q].size()), MPI_BYTE, q, 7, MPI_COMM_WORLD,
              &requests.back());
  }
  for (int q = 0; q < c.size; ++q) {
    if (q == c.rank || send[q].empty()) continue;
    requests.emplace_back();
    MPI_Isend(send[q].data(), static_cast<int>(send[q].size()), MPI_BYTE, q, 7, MPI_COMM_WORLD, &requests.back());
  }
  receive[c.rank] = send[c.rank];
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

void exchange_bytes(const Communicator& c, const std::vector<std::vector<char>>& send,
                    std::vector<std::vector<char>>& receive) {
  if (!c.parallel()) {
    receive = send;
    return;
  }
  std::vector<long long> out(static_cast<std::size_t>(c.size)), in(static_cast<std::size_t>(c.size));
  for (int q = 0; q < c.size; ++q) out[q] = static_cast<long long>(send[q].size());
  MPI_Alltoall(out.data(), 1, MPI_LONG_LONG, in.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
  receive.assign(static_cast<std::size_t>(c.size), {});
  for (int q = 0; q < c.size; ++q) receive[q].resize(static_cast<std::size_t>(in[q]));
  exchange_known_bytes(c, send, receive);
}

std::vector<std::vector<char>> gather_bytes(const Communicator& c, const std::vector<char>& bytes) {
  if (!c.parallel()) return {bytes};
  long long size = static_cast<long long>(bytes.size());
  std::vector<long long> sizes(static_cast<std::size_t>(c.size));
  MPI_Gather(&size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<std::vector<char>> out;
  if (!c.root()) {
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, 8, MPI_COMM_WORLD);
    return out;
  }
  out.resize(static_cast<std::size_t>(c.size));
  out[0] = bytes;
  for (int q = 1; q < c.size; ++q) {
    out[q].resize(static_cast<std::size_t>(sizes[q]));
    MPI_Recv(out[q].data(), static_cast<int>(sizes[q]), MPI_BYTE, q, 8, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return out;
}

void broadcast_bytes(const Communicator& c, std::vector<char>& bytes) {
  if (!c.parallel()) return;
  long long size = static_cast<long long>(bytes.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(size));
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
}

std::string broadcast_text(const Communicator& c, const std::string& text, int from) {
  if (!c.parallel()) return text;
  long long size = static_cast<long long>(text.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, from, MPI_COMM_WORLD);
  std::string out = c.rank == from ? text : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(out.data(), static_cast<int>(size), MPI_CHAR, from, MPI_COMM_WORLD);
  return out;
}

std::vector<double> all_doubles(const Communicator& c, const std::vector<double>& values) {
  if (!c.parallel()) return values;
  const std::vector<int> counts = all_ints(c, static_cast<int>(values.size()));
  std::vector<int> at(counts.size(), 0);
  for (std::size_t q = 1; q < counts.size(); ++q) at[q] = at[q - 1] + counts[q - 1];
  std::vector<double> out(static_cast<std::size_t>(at.back() + counts.back()));
  MPI_Allgatherv(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, out.data(), counts.data(), at.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  return out;
}

std::vector<int> all_ints(const Communicator& c, int value) {
  std::vector<int> out(static_cast<std::size_t>(c.size), value);
  if (c.parallel()) MPI_Allgather(&value, 1, MPI_INT, out.data(), 1, MPI_INT, MPI_COMM_WORLD);
  return out;
}

void barrier(const Communicator& c) {
  if (c.parallel()) MPI_Barrier(MPI_COMM_WORLD);
}

std::vector<double> pass_along_ranks(const Communicator& c, std::vector<double> values,
                                     const std::function<void(std::vector<double>&)>& step) {
  const int n = static_cast<int>(values.size());
  if (c.rank > 0) MPI_Recv(values.data(), n, MPI_DOUBLE, c.rank - 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  step(values);
  if (c.rank + 1 < c.size) MPI_Send(values.data(), n, MPI_DOUBLE, c.rank + 1, 0, MPI_COMM_WORLD);
  if (c.parallel()) MPI_Bcast(values.data(), n, MPI_DOUBLE, c.size - 1, MPI_COMM_WORLD);
  return values;
}
#else
double max_over_ranks(const Communicator&, double value) { return value; }
std::uint64_t min_over_ranks(const Communicator&, std::uint64_t value) { return value; }
bool any_over_ranks(const Communicator&, bool value) { return value; }
void sum_over_ranks(const Communicator&, std::vector<std::uint64_t>&) {}
void exchange_known_bytes(const Communicator&, const std::vector<std::vector<char>>& send,
                          std::vector<std::vector<char>>& receive) {
  receive = send;
}
void exchange_bytes(const Communicator&, const std::vector<std::vector<char>>& send,
                    std::vector<std::vector<char>>& receive) {
  receive = send;
}
std::vector<std::vector<char>> gather_bytes(const Communicator&, const std::vector<char>& bytes) { return {bytes}; }
void broadcast_bytes(const Communicator&, std::vector<char>&) {}
std::string broadcast_text(const Communicator&, const std::string& text, int) { return text; }
std::vector<double> all_doubles(const Communicator&, const std::vector<double>& values) { return values; }
std::vector<int> all_ints(const Communicator&, int value) { return {value}; }
void barrier(const Communicator&) {}
std::vector<double> pass_along_ranks(const Communicator&, std::vector<double> values,
                                     const std::function<void(std::vector<double>&)>& step) {
  step(values);
  return values;
}
#endif

std::string agreed_refusal(const Communicator& c, const std::string& mine, const std::string& elsewhere) {
  if (!c.parallel()) return mine;
  if (!any_over_ranks(c, !mine.empty())) return "";
  const std::string root = broadcast_text(c, mine);
  return !root.empty() ? root : !mine.empty() ? mine : elsewhere;
}

std::vector<std::uint64_t> places_in_id_order(const Communicator& comm, const std::vector<std::uint64_t>& ids,
                                              bool& unique) {
  // The id range cut into one bucket a rank; each bucket's ids go to its
  // rank, which sorts them and sends each id's place back (its bucket's
  // offset plus its place there).
  const int ranks = comm.size;
  const double largest = max_over_ranks(comm, ids.empty() ? 0.0 : static_cast<double>(ids.back()));
  const std::uint64_t width = static_cast<std::uint64_t>(largest) / static_cast<std::uint64_t>(ranks) + 1;
  std::vector<std::vector<char>> send(static_cast<std::size_t>(ranks)), receive;
  for (std::uint64_t id : ids) {
    std::vector<char>& to = send[static_cast<std::size_t>(id / width)];
    to.insert(to.end(), reinterpret_cast<const char*>(&id), reinterpret_cast<const char*>(&id) + sizeof id);
  }
  exchange_bytes(comm, send, receive);
  std::vector<std::uint64_t> bucket;
  for (const std::vector<char>& r : receive)
    for (std::size_t k = 0; k < r.size(); k += sizeof(std::uint64_t)) {
      std::uint64_t id = 0;
      std::memcpy(&id, r.data() + k, sizeof id);
      bucket.push_back(id);
    }
  std::sort(bucket.begin(), bucket.end());
  unique = !any_over_ranks(comm, std::adjacent_find(bucket.begin(), bucket.end()) != bucket.end());
  std::vector<std::uint64_t> before(static_cast<std::size_t>(ranks), 0);  // the ids of the buckets before each
  for (int q = comm.rank + 1; q < ranks; ++q) before[q] = bucket.size();
  sum_over_ranks(comm, before);
  // Each source's ids come back as rows, in the order it sent them.
  std::vector<std::vector<char>> rows_out(static_cast<std::size_t>(ranks)), rows_in;
  for (int q = 0; q < ranks; ++q)
    for (std::size_t k = 0; k < receive[q].size(); k += sizeof(std::uint64_t)) {
      std::uint64_t id = 0;
      std::memcpy(&id, receive[q].data() + k, sizeof id);
      const std::uint64_t row =
          before[comm.rank] + static_cast<std::uint64_t>(std::lower_bound(bucket.begin(), bucket.end(), id) - bucket.begin());
      rows_out[q].insert(rows_out[q].end(), reinterpret_cast<const char*>(&row),
                         reinterpret_cast<const char*>(&row) + sizeof row);
    }
  exchange_bytes(comm, rows_out, rows_in);
  std::vector<std::uint64_t> rows;
  for (const std::vector<char>& r : rows_in)  // buckets in rank order: this rank's ids ascending
    for (std::size_t k = 0; k < r.size(); k += sizeof(std::uint64_t)) {
      std::uint64_t row = 0;
      std::memcpy(&row, r.data() + k, sizeof row);
      rows.push_back(row);
    }
  return rows;
}

}  // namespace coralsph
