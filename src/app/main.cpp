// coralsph command line: parses arguments and dispatches; no physics here.
// The same file is coralsph (2D) and coralsph-3d (CMakeLists.txt); coralsph
// hands a case that declares `dimensions: 3` to coralsph-3d beside it.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/parallel/communicator.hpp"

namespace {

const char* kUsage =
    "usage: coralsph CASE.yaml [--output DIR] [--set KEY=VALUE ...] [--threads N] [--quiet]\n"
    "                [--restart SNAPSHOT.h5|latest] [--overwrite] [--ignore-memory-limit]\n"
    "       coralsph check CASE.yaml [--set KEY=VALUE ...] [--ignore-memory-limit]\n"
    "       coralsph keys            print every case key with its unit, default and range\n"
    "       coralsph --help | --version\n"
    "\n"
    "A case with `dimensions: 3` runs in coralsph-3d, the 3D build beside coralsph\n"
    "(coralsph starts it with the same arguments; `coralsph-3d keys`: the 3D keys).\n"
    "Runs a weakly compressible SPH case (Wendland kernel, Verlet/Euler, density\n"
    "smoothing, Skillen-Lind shifting, dynamic boundaries) and writes HDF5 snapshots,\n"
    "an XDMF index and run.log into DIR (default out/<case name>/).\n"
    "A case whose estimated memory exceeds the memory available is refused\n"
    "(exit 2) before anything is allocated; --ignore-memory-limit runs it anyway.\n"
    "Exit codes: 0 success, 1 simulation failed (NaN, particle left the domain,\n"
    "time step collapsed), 2 bad input or too large for the memory, 3 output error\n"
    "(directory not writable, holding a run, or in use by another run), 4\n"
    "interrupted by SIGINT/SIGTERM (resumable).\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "error: %s\n\n%s", message.c_str(), kUsage);
  return coralsph::exit_bad_input;
}

// check or run. An allocation that failed where they do not catch it (while
// reading the case): bad input, exit 2; run_case catches its own while
// building (2) and while running (3).
int dispatch(const std::string& command, const coralsph::RunOptions& o) {
  try {
    if (command == "check") return coralsph::check_case(o);
    return coralsph::run_case(o);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: %s: out of memory while reading the case\n", o.case_path.c_str());
  } catch (const std::length_error& e) {
    std::fprintf(stderr, "error: %s: out of memory while reading the case (%s)\n", o.case_path.c_str(), e.what());
  }
  return coralsph::exit_bad_input;
}

// The 2D program runs a 3D case (`dimensions: 3`) with coralsph-3d, found
// next to its own executable, with the same arguments; only returns when it
// cannot start it.
int run_in_3d(char** argv) {
  std::vector<char> self(4096);
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  std::string program = n > 0 ? std::string(self.data(), static_cast<std::size_t>(n)) : std::string(argv[0]);
  program = program.substr(0, program.find_last_of('/') + 1) + "coralsph-3d";
  argv[0] = program.data();
  execv(program.c_str(), argv);
  std::fprintf(stderr, "error: the case declares dimensions: 3, and the 3D program %s cannot be started: %s\n",
               program.c_str(), std::strerror(errno));
  return coralsph::exit_bad_input;
}

// A run, on every process mpirun started (one without it); the root alone
// prints and writes (the others' output: CORALSPH_RANK_OUTPUT=1).
int run_on_processes(const coralsph::RunOptions& o, int argc, char** argv) {
  if (!coralsph::built_with_mpi() && coralsph::launched_processes() > 1) {
    std::fprintf(stderr, "error: this coralsph was built without MPI, so its %d processes would each run the whole "
                 "case: rebuild it with Open MPI installed (scripts/setup.sh installs it), or run it without mpirun\n",
                 coralsph::launched_processes());
    return coralsph::exit_bad_input;
  }
  const coralsph::Communicator comm = coralsph::start_processes(&argc, &argv);
  if (!comm.root() && !std::getenv("CORALSPH_RANK_OUTPUT")) {
    (void)std::freopen("/dev/null", "w", stdout);
    (void)std::freopen("/dev/null", "w", stderr);
  }
  const int code = dispatch("run", o);
  coralsph::stop_processes();
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("no case file given");
  std::string command = "run";
  std::size_t i = 0;
  if (args[0] == "--help" || args[0] == "-h") {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args[0] == "--version") {
    std::printf("coralsph%s %s (mixed-precision pair loop: %d lanes)\n", coralsph::kDimension == 3 ? "-3d" : "",
                CORALSPH_VERSION, coralsph::kPairLanes);
    return 0;
  }
  if (args[0] == "keys") {
    std::printf("%s", coralsph::schema_markdown().c_str());
    return 0;
  }
  if (args[0] == "check") {
    command = "check";
    i = 1;
  }
  coralsph::RunOptions o;
  try {
    for (; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&](const char* flag) -> const std::string& {
        if (i + 1 >= args.size()) throw coralsph::CaseError(std::string(flag) + " needs a value");
        return args[++i];
      };
      if (a == "--output" || a == "-o") o.output_dir = value("--output");
      else if (a == "--set") o.overrides.push_back(coralsph::parse_override(value("--set")));
      else if (a.rfind("--set=", 0) == 0) o.overrides.push_back(coralsph::parse_override(a.substr(6)));
      else if (a == "--threads") {
        const std::string& v = value("--threads");
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (end == v.c_str() || *end != 0 || n < 1 || n > 1024)
          throw coralsph::CaseError("--threads: expected an integer in [1, 1024], got '" + v + "'");
        o.threads = static_cast<int>(n);
      } else if (a == "--quiet" || a == "-q") o.quiet = true;
      else if (a == "--restart") o.restart = value("--restart");
      else if (a == "--overwrite") o.overwrite = true;
      else if (a == "--ignore-memory-limit") o.ignore_memory_limit = true;
      else if (a == "--help" || a == "-h") {
        std::printf("%s", kUsage);
        return 0;
      } else if (!a.empty() && a[0] == '-') throw coralsph::CaseError("unknown option '" + a + "'");
      else if (o.case_path.empty()) o.case_path = a;
      else throw coralsph::CaseError("more than one case file given ('" + o.case_path + "' and '" + a + "')");
    }
  } catch (const coralsph::CaseError& e) {
    return usage_error(e.what());
  }
  if (o.case_path.empty()) return usage_error("no case file given");
  if (coralsph::kDimension == 2 && coralsph::declared_dimensions(o.case_path, o.overrides) == 3) return run_in_3d(argv);
  if (command == "check") return dispatch(command, o);
  return run_on_processes(o, argc, argv);
}
