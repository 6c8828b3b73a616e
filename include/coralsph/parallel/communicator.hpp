#pragma once
// The processes of one run (MPI ranks) and the few collective operations the
// solver needs. Built without MPI (CORALSPH_MPI off), or run without mpirun,
// a run is one process: every operation is then the identity, and nothing
// of MPI is touched. Only src/parallel/communicator.cpp includes mpi.h.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace coralsph {

struct Communicator {
  int rank = 0;
  int size = 1;
  bool parallel() const { return size > 1; }
  bool root() const { return rank == 0; }
};

// Starts MPI when this process was started by mpirun (or srun) and coralsph
// was built with MPI; returns the run's communicator (one process otherwise).
Communicator start_processes(int* argc, char*** argv);
// Ends MPI where start_processes started it.
void stop_processes();
// The communicator start_processes returned (one process before it).
Communicator world();
// The run's processes on this machine (sharing its memory); 1 without mpirun.
int processes_on_this_machine();
// The processes mpirun (or srun) started for this run, from their
// environment, whether or not this build has MPI; 1 without a launcher.
int launched_processes();
// Whether this build can run on several processes.
bool built_with_mpi();

// The global reductions: exact (max, min, or, integer sums), so that every
// rank and every rank count sees the same value.
double max_over_ranks(const Communicator& c, double value);
std::uint64_t min_over_ranks(const Communicator& c, std::uint64_t value);
bool any_over_ranks(const Communicator& c, bool value);
// Element-wise sums of integers.
void sum_over_ranks(const Communicator& c, std::vector<std::uint64_t>& values);

// Each rank sends send[q] to rank q and receives what rank q sent it in
// receive[q] (sizes exchanged first); send[rank] is copied.
void exchange_bytes(const Communicator& c, const std::vector<std::vector<char>>& send,
                    std::vector<std::vector<char>>& receive);
// The same where each rank knows the sizes it receives (receive[q] sized).
void exchange_known_bytes(const Communicator& c, const std::vector<std::vector<char>>& send,
                          std::vector<std::vector<char>>& receive);
// Every rank's bytes at the root, in rank order (empty on the other ranks).
std::vector<std::vector<char>> gather_bytes(const Communicator& c, const std::vector<char>& bytes);
// The root's bytes on every rank.
void broadcast_bytes(const Communicator& c, std::vector<char>& bytes);
// The root's text on every rank.
std::string broadcast_text(const Communicator& c, const std::string& text, int from = 0);
// Every rank's values, joined in rank order, on every rank.
std::vector<double> all_doubles(const Communicator& c, const std::vector<double>& values);
// Every rank's int on every rank.
std::vector<int> all_ints(const Communicator& c, int value);
void barrier(const Communicator& c);
// values carried along the ranks in rank order: rank q applies step to what
// rank q - 1 passed on (rank 0 to values), and every rank gets the last
// rank's. A sum in one process's order over the ranks' stretches of it, to
// the bit, with a message of its own size a rank.
std::vector<double> pass_along_ranks(const Communicator& c, std::vector<double> values,
                                     const std::function<void(std::vector<double>&)>& step);

// A refusal that any rank may meet (mine: "" where this rank met none),
// the same on every rank: the root's text where it has one, else this
// rank's, else elsewhere; "" where no rank refused.
std::string agreed_refusal(const Communicator& c, const std::string& mine, const std::string& elsewhere);

// The place of each of this rank's ids (ascending) in the order of every
// rank's ids together (a collective snapshot's rows), the same as sorting
// them all, while no rank holds more than its own ids and those of its
// bucket of the id range; unique is false when an id is on two ranks.
std::vector<std::uint64_t> places_in_id_order(const Communicator& c, const std::vector<std::uint64_t>& ids,
                                              bool& unique);

}  // namespace coralsph
