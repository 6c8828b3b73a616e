// coralsph_bench: the throughput benchmark.
//
// A periodic shear-flow box: fluid between a bottom wall at rest and a top wall
// moving at 1 m/s (three layers of dynamic boundary particles each), periodic
// in x (and y in 3D), started from the steady linear Couette profile. Every
// part of the solver is on: continuity, Tait pressure, Morris viscosity with
// ghost no-slip walls, density smoothing (default period), shifting, Verlet
// with an Euler step every 50. One source for both dimensions: coralsph_bench
// (2D) runs a YAML string given to parse_case, so it is exactly what
// `coralsph run` would run; coralsph_bench_3d, whose case layers are 2D only,
// builds the same box, a cube, on the lattice itself with the same settings
// (shear_box_3d). `--dimensions 2|3` runs the other binary beside this one.
//
// For each size: build the state, take the warm-up steps, then time --reps
// blocks of N steps at each thread count (interleaved) and report the median.
//
//   coralsph_bench [--sizes 10000,40000,160000,640000] [--threads 1,2]
//                  [--steps N] [--warmup N] [--reps R] [--csv FILE] [--json FILE]
//   coralsph_bench --smoke     (ctest: ~2000 particles, a few steps, exit 0 if sane)
//   coralsph_bench --dimensions 3 [options]   (runs coralsph_bench_3d beside it)
#include <omp.h>
#include <sys/resource.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/fluid/solver.hpp"
#if CORALSPH_DIMENSION == 2
// The case layers (config/, setup/) are built in 2D only.
#include "coralsph/config/case_config.hpp"
#include "coralsph/setup/solver_setup.hpp"
#endif

using namespace coralsph;

namespace {

constexpr double kLidSpeed = 1.0;       // m/s, top wall
constexpr double kHeight = 1.0;         // m, fluid layer between the wall faces
constexpr double kAspect = 1.0;         // box width / height
constexpr int kWallLayers = 3;
constexpr double kTargetSeconds = 1.5;  // aim of one timed block when --steps is not given

struct Options {
  std::vector<long> sizes{10000, 40000, 160000, 640000};
  std::vector<int> threads;  // empty: the OpenMP default
  long steps = 0;            // 0: chosen so that a block lasts ~kTargetSeconds
  long warmup = 20;
  int reps = 3;
  std::string csv, json;
  bool smoke = false;
  bool transport = false;  // --scheme transport: extrapolated wall pressure + transport velocity
  // --shifting on|off: Skillen-Lind shifting (Eq. 8-10); -1: the scheme's own,
  // on for the paper's (the coral cases), off for the transport velocity's (the
  // cavity cases, whose background pressure regularises the particles instead).
  int shifting = -1;
  bool food = false;       // --food: the food field on (diffusion in the pair loop, a relaxation zone)
  std::string skin;        // --skin: numerics.neighbour_skin (empty: the case default)
  bool sizes_given = false, steps_given = false, warmup_given = false, reps_given = false;
};

struct Result {
  long requested = 0;
  std::size_t particles = 0;
  int rows = 0;  // fluid rows across the gap (dx = H / rows)
  int threads = 0;
  long steps = 0;
  int reps = 0;
  double median_seconds = 0;          // one block of `steps` steps
  double particle_steps_per_s = 0;    // median
  double pairs_per_s = 0;             // median
  double neighbours_per_particle = 0;
  double peak_bytes_per_particle = 0;     // VmHWM increase over the build + run
  double resident_bytes_per_particle = 0; // VmRSS increase, state fully allocated
  double dt = 0;                          // last time step, s
  PhaseTimes phases;                      // summed over the timed blocks
  double timed_seconds = 0;               // sum of the timed blocks
  double load_average = -1;               // 1-minute load average after the run
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "coralsph_bench: %s\n(try --help)\n", message.c_str());
  std::exit(2);
}

void print_usage() {
  std::printf(
      "usage: coralsph_bench [options]\n"
      "  --sizes LIST    total particle counts (fluid + wall), default 10000,40000,160000,640000\n"
      "  --threads LIST  thread counts, each size runs at each, default: OpenMP default (%d)\n"
      "  --steps N       timed steps per repetition (default: ~%.1f s per repetition,\n"
      "                  a multiple of the density smoothing period)\n"
      "  --warmup N      untimed steps before the first repetition (default 20)\n"
      "  --reps R        repetitions, the median is reported (default 3)\n"
      "  --csv FILE      write the results as CSV\n"
      "  --json FILE     write the results as JSON\n"
      "  --scheme S      paper (default: dynamic boundary particles, the paper's scheme) or\n"
      "                  transport (extrapolated wall pressure + transport velocity, the cavity cases)\n"
      "  --shifting S    on or off: particle shifting (Eq. 8-10, A = 2); default: the scheme's own,\n"
      "                  on for paper (the coral cases), off for transport (the cavity cases)\n"
      "  --skin S        the neighbour grid's skin / h (numerics.neighbour_skin; 0: sorted every step)\n"
      "  --food          the food field on: its diffusion (D = nu) in the pair loop and a\n"
      "                  relaxation zone over the left tenth of the box (docs/food.md)\n"
      "  --dimensions D  2 or 3: run the benchmark of that dimension (coralsph_bench or\n"
      "                  coralsph_bench_3d, beside this binary); this one is %dD\n"
      "  --smoke         tiny run for ctest (~2000 particles, 10 steps, 1 rep, 1 thread);\n"
      "                  exit 0 when it ran and the throughput is positive and finite\n"
      "  --help          this text\n"
      "exit status: 0 ok, 1 a step failed or a result is not sane, 2 bad options\n",
      omp_get_max_threads(), kTargetSeconds, kDimension);
}

long parse_integer(const std::string& text, const std::string& option, long min, long max) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE)
    usage_error(option + ": '" + text + "' is not an integer");
  if (v < min || v > max)
    usage_error(option + ": " + text + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

std::vector<long> parse_list(const std::string& text, const std::string& option, long min, long max) {
  std::vector<long> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(parse_integer(item, option, min, max));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Applies option arg to o, next() giving its value; false for an unknown option.
template <class Next>
bool apply_option(Options& o, const std::string& arg, Next next) {
  if (arg == "--help" || arg == "-h") {
    print_usage();
    std::exit(0);
  } else if (arg == "--smoke") {
    o.smoke = true;
  } else if (arg == "--sizes") {
    o.sizes = parse_list(next(), arg, 500, 100000000);
    o.sizes_given = true;
  } else if (arg == "--threads") {
    std::vector<long> t = parse_list(next(), arg, 1, 4096);
    o.threads.assign(t.begin(), t.end());
  } else if (arg == "--steps") {
    o.steps = parse_integer(next(), arg, 1, 100000000);
    o.steps_given = true;
  } else if (arg == "--warmup") {
    o.warmup = parse_integer(next(), arg, 0, 100000000);
    o.warmup_given = true;
  } else if (arg == "--reps") {
    o.reps = static_cast<int>(parse_integer(next(), arg, 1, 1000));
    o.reps_given = true;
  } else if (arg == "--scheme") {
    const std::string scheme = next();
    if (scheme != "paper" && scheme != "transport") usage_error("--scheme: expected paper or transport, got '" + scheme + "'");
    o.transport = scheme == "transport";
  } else if (arg == "--shifting") {
    const std::string v = next();
    if (v != "on" && v != "off") usage_error("--shifting: expected on or off, got '" + v + "'");
    o.shifting = v == "on" ? 1 : 0;
  } else if (arg == "--food") {
    o.food = true;
  } else if (arg == "--skin") {
    o.skin = next();
    char* end = nullptr;
    const double v = std::strtod(o.skin.c_str(), &end);
    if (o.skin.empty() || *end != '\0' || !(v >= 0.0 && v <= 1.0))
      usage_error("--skin: expected a number in [0, 1], got '" + o.skin + "'");
  } else if (arg == "--csv") {
    o.csv = next();
  } else if (arg == "--json") {
    o.json = next();
  } else {
    return false;
  }
  return true;
}

// --smoke's defaults for what the command line left out, and the thread count's.
void apply_defaults(Options& o) {
  if (o.smoke) {
    if (!o.sizes_given) o.sizes = {2000};
    if (!o.steps_given) o.steps = 10;
    if (!o.warmup_given) o.warmup = 3;
    if (!o.reps_given) o.reps = 1;
    // One thread: under ctest -j the cores are shared, and a team of threads
    // waiting at barriers for a descheduled member can take seconds.
    if (o.threads.empty()) o.threads.push_back(1);
  }
  if (o.threads.empty()) o.threads.push_back(omp_get_max_threads());
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i], value;
    bool has_value = false;
    const std::size_t eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_value = true;
    }
    auto next = [&]() -> std::string {
      if (has_value) return value;
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (!apply_option(o, arg, next)) usage_error("unknown option '" + std::string(argv[i]) + "'");
    if (has_value && (arg == "--smoke" || arg == "--help")) usage_error(arg + " takes no value");
  }
  apply_defaults(o);
  return o;
}

// --- the case ---------------------------------------------------------------

// Particles of a box with `rows` fluid rows: rows x columns (x columns in 3D)
// fluid plus the two walls.
std::size_t particle_count(int rows) {
  const long columns = std::lround(kAspect * rows);
  std::size_t n = static_cast<std::size_t>(rows + 2 * kWallLayers);
  for (int d = 0; d < kDimension - 1; ++d) n *= static_cast<std::size_t>(columns);
  return n;
}

// The number of fluid rows whose total particle count is nearest the target.
int rows_for(long target) {
  int rows = 8;  // a periodic axis needs at least three cells of 2h
  while (particle_count(rows + 1) <= static_cast<std::size_t>(target)) ++rows;
  const long below = target - static_cast<long>(particle_count(rows));
  const long above = static_cast<long>(particle_count(rows + 1)) - target;
  return above < below ? rows + 1 : rows;
}

// Whether the run shifts particles: --shifting, or the scheme's own.
bool shifting_on(const Options& o) { return o.shifting < 0 ? !o.transport : o.shifting == 1; }

#if CORALSPH_DIMENSION == 2
// The food block of --food: on, D = nu, a relaxation zone over the left tenth.
std::string food_yaml(double width) {
  return "food:\n  enabled: true\n  relaxation_zones: [{min: [0.0, 0.0], max: [" + std::to_string(0.1 * width) + ", " +
         std::to_string(kHeight) + "]}]\n";
}

// The shear box's case text for the options' scheme, shifting, food and skin.
std::string shear_box_yaml(int rows, const Options& o) {
  std::string numerics;
  if (o.transport) numerics += "wall_pressure: extrapolated, transport_velocity: {enabled: true}";
  if (!shifting_on(o)) numerics += (numerics.empty() ? "" : ", ") + std::string("shifting: {coefficient: 0}");
  if (!o.skin.empty()) numerics += (numerics.empty() ? "" : ", ") + std::string("neighbour_skin: ") + o.skin;
  if (!numerics.empty()) numerics = "numerics: {" + numerics + "}\n";
  const double dx = kHeight / rows;
  const double width = kAspect * kHeight;
  const double margin = (kWallLayers + 1) * dx;
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "name: bench_shear_%d\n"
                "particles:\n"
                "  spacing: %.17g\n"
                "  smoothing_ratio: 1.3\n"
                "domain:\n"
                "  min: [0.0, %.17g]\n"
                "  max: [%.17g, %.17g]\n"
                "  periodic: [true, false]\n"
                "geometry:\n"
                "  fluid:\n"
                "    - {min: [0.0, 0.0], max: [%.17g, %.17g], velocity_gradient: [%.17g, 0.0]}\n"
                "  walls:\n"
                "    - {side: below, from: [0.0, 0.0], to: [%.17g, 0.0], layers: %d}\n"
                "    - {side: above, from: [0.0, %.17g], to: [%.17g, %.17g], layers: %d, velocity: [%.17g, 0.0]}\n"
                "%s"
                "fluid:\n"
                "  density: 1000.0\n"
                "  viscosity: 1.0          # Pa s: nu = 1e-3 m^2/s, viscous dt limit >= 9x the acoustic one\n"
                "  reference_speed: %.17g\n"
                "  sound_speed_factor: 10  # c = 10 m/s: the time step is acoustic-limited\n"
                "time:\n"
                "  end: 1000.0\n"
                "output:\n"
                "  every: 1000.0\n"
                "%s",
                rows, dx, -margin, width, kHeight + margin, width, kHeight, kLidSpeed / kHeight, width,
                kWallLayers, kHeight, width, kHeight, kWallLayers, kLidSpeed,
                numerics.c_str(),
                kLidSpeed, o.food ? food_yaml(width).c_str() : "");
  return buf;
}

// The 2D box: the case, parsed before the memory is measured, and its solver.
using BoxCase = CaseConfig;
BoxCase box_case(int rows, const Options& o) { return parse_case(shear_box_yaml(rows, o), "bench_shear"); }
SolverState box_solver(const BoxCase& c) { return make_solver(c); }
#else
// The 3D box: the 2D case's settings (make_solver_settings of its YAML, the
// schema's defaults) and particles (build_particles: the lattice at
// (i + 1/2) dx, three wall layers below and above), by hand, a cube periodic
// in x and y.
struct BoxCase {
  SolverSettings settings;
  int rows = 0;
};

BoxCase box_case(int rows, const Options& o) {
  BoxCase c;
  c.rows = rows;
  SolverSettings& s = c.settings;
  const double dx = kHeight / rows, width = kAspect * kHeight, margin = (kWallLayers + 1) * dx;
  s.kernel = make_wendland_kernel(1.3 * dx);
  s.fluid.reference_density = 1000.0;
  s.fluid.dynamic_viscosity = 1.0;   // Pa s: nu = 1e-3 m^2/s
  s.fluid.sound_speed = 10.0 * kLidSpeed;  // the time step is acoustic-limited
  s.neighbour_skin = (o.skin.empty() ? 0.2 : std::strtod(o.skin.c_str(), nullptr)) * s.kernel.smoothing_length;
  for (int d = 0; d < kDimension; ++d) {
    s.domain.min[d] = d == kUp ? -margin : 0.0;
    s.domain.max[d] = d == kUp ? kHeight + margin : width;
    s.domain.periodic[d] = d != kUp;
  }
  if (!shifting_on(o)) s.numerics.shifting_coefficient = 0.0;
  if (o.transport) {  // numerics.wall_pressure: extrapolated, transport_velocity (p_b = rho0 c^2)
    s.boundary_model.extrapolate_pressure = true;
    s.background_pressure = s.fluid.reference_density * s.fluid.sound_speed * s.fluid.sound_speed;
  }
  if (o.food) {  // D = nu, a relaxation zone over the left tenth
    s.food.enabled = true;
    s.food.diffusivity = s.fluid.kinematic_viscosity();
    Box zone;
    zone.max = Vec::Constant(width);
    zone.max[0] = 0.1 * width;
    zone.max[kUp] = kHeight;
    s.food.relaxation_zones.push_back(zone);
    s.food.diffusion_scale = lattice_laplacian_scale(s.kernel, dx);
  }
  return c;
}

// The fluid on the lattice with the linear profile u = lid z / H, then the
// wall below and the lid above.
ParticleSet shear_box_particles(int rows) {
  const double dx = kHeight / rows, rho0 = 1000.0, mass = rho0 * dx * dx * dx;
  const int columns = static_cast<int>(std::lround(kAspect * rows));
  ParticleSet p;
  for (int part = 0; part < 3; ++part) {  // fluid, wall below, lid
    const int layers = part == 0 ? rows : kWallLayers;
    for (int k = 0; k < layers; ++k)
      for (int j = 0; j < columns; ++j)
        for (int i = 0; i < columns; ++i) {
          const double z = part == 0 ? (k + 0.5) * dx : (part == 1 ? -(k + 0.5) * dx : kHeight + (k + 0.5) * dx);
          const Vec r((i + 0.5) * dx, (j + 0.5) * dx, z);
          const double u = part == 0 ? kLidSpeed * z / kHeight : (part == 2 ? kLidSpeed : 0.0);
          p.push_back(r, Vec(u, 0.0, 0.0), rho0, mass, part == 0 ? Kind::fluid : (part == 1 ? Kind::wall : Kind::moving_wall));
        }
  }
  return p;
}

SolverState box_solver(const BoxCase& c) { return make_solver(c.settings, shear_box_particles(c.rows)); }
#endif

// --- memory -------------------------------------------------------------------

// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"), or -1.
long long proc_status_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(in, line)) {
    if (line.compare(0, len, field) == 0 && line.size() > len && line[len] == ':') {
      return std::atoll(line.c_str() + len + 1) * 1024LL;
    }
  }
  return -1;
}

// Resets VmHWM to the current RSS (Linux >= 4.0). False where that is refused.
bool reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (f == nullptr) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

long long max_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<long long>(u.ru_maxrss) * 1024LL;
}

// Hand freed memory back so that the next size's RSS increase is its own.
void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

// The one-minute load average, or -1: the machine is shared, say how busy it was.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  if (!(in >> load)) return -1;
  return load;
}

// --- measurement --------------------------------------------------------------

// Directed neighbour pairs (i, j), j != i, |r_ij| < 2h, on a copy of the positions.
std::uint64_t count_pairs(const SolverState& s) {
  std::vector<Vec> position = s.particles.position;
  wrap_periodic(position, s.settings.domain);
  CellGrid grid = make_cell_grid(s.settings.domain, s.settings.kernel.support_radius());
  sort_by_cell(position, s.particles.id, grid);
  std::vector<Vec> sorted(position.size());
  for (std::size_t i = 0; i < position.size(); ++i) sorted[i] = position[grid.order[i]];
  const double support2 = s.settings.kernel.support_radius() * s.settings.kernel.support_radius();
  std::uint64_t pairs = 0;
  const std::size_t n = sorted.size();
#pragma omp parallel for schedule(dynamic, 1024) reduction(+ : pairs)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t k = 0;
    for_each_neighbour(grid, sorted, i, support2, [&](std::uint32_t, const Vec&, double) { ++k; });
    pairs += k;
  }
  return pairs;
}

PhaseTimes difference(const PhaseTimes& a, const PhaseTimes& b) {
  PhaseTimes d;
  d.neighbour_grid = a.neighbour_grid - b.neighbour_grid;
  d.interactions = a.interactions - b.interactions;
  d.integration = a.integration - b.integration;
  d.smoothing = a.smoothing - b.smoothing;
  d.output = a.output - b.output;
  return d;
}

void accumulate(PhaseTimes& sum, const PhaseTimes& d) {
  sum.neighbour_grid += d.neighbour_grid;
  sum.interactions += d.interactions;
  sum.integration += d.integration;
  sum.smoothing += d.smoothing;
  sum.output += d.output;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Takes `steps` steps; false (with the message printed) when one fails.
bool take_steps(SolverState& s, long steps, const char* what) {
  for (long k = 0; k < steps; ++k) {
    const StepFailure f = advance_step(s, 1e30);
    if (f.failed) {
      std::fprintf(stderr, "coralsph_bench: step %llu (%s) failed: %s\n", static_cast<unsigned long long>(s.step),
                   what, f.message.c_str());
      return false;
    }
  }
  return true;
}

// Steps per timed block: ~kTargetSeconds, rounded up to whole smoothing periods
// so that every block holds the same mix of steps.
long block_steps(double seconds_per_step, int smoothing_period) {
  long n = static_cast<long>(std::ceil(kTargetSeconds / std::max(seconds_per_step, 1e-9)));
  const long period = std::max(1, smoothing_period);
  n = std::max<long>(n, period);
  n = (n + period - 1) / period * period;
  return std::min<long>(n, 1000000);
}

// Seconds per step at the current thread count, over a few untimed steps.
bool seconds_per_step(SolverState& s, double& seconds) {
  constexpr long kCalibrationSteps = 3;
  const double t0 = omp_get_wtime();
  if (!take_steps(s, kCalibrationSteps, "calibration")) return false;
  seconds = (omp_get_wtime() - t0) / kCalibrationSteps;
  return true;
}

// The results of one size, one per thread count, with their memory use and,
// without --steps, their block length (timed at each thread count).
bool add_results(const Options& o, long requested, int rows, double resident, double peak, int smoothing_period,
                 SolverState& s, std::vector<Result>& out) {
  for (int threads : o.threads) {
    Result r;
    r.requested = requested;
    r.particles = s.particles.size();
    r.rows = rows;
    r.threads = threads;
    r.reps = o.reps;
    r.steps = o.steps;
    r.resident_bytes_per_particle = resident;
    r.peak_bytes_per_particle = peak;
    if (r.steps <= 0) {
      omp_set_num_threads(threads);
      double per_step = 0;
      if (!seconds_per_step(s, per_step)) return false;
      r.steps = block_steps(per_step, smoothing_period);
    }
    out.push_back(r);
  }
  return true;
}

// What the timed blocks of one size measured, per thread count.
struct BlockTimes {
  std::vector<std::vector<double>> seconds, pair_rates;  // per block
  std::vector<double> pairs_sum;                         // the blocks' mean pair counts, summed
};

// The timed blocks: --reps rounds over the thread counts of results[0, count).
// The sheared rows slide past each other, so the neighbour count drifts by
// some per cent over a run: count it before and after every block.
bool time_blocks(const Options& o, SolverState& s, Result* results, std::size_t count, BlockTimes& b) {
  b.seconds.assign(count, {});
  b.pair_rates.assign(count, {});
  b.pairs_sum.assign(count, 0.0);
  std::uint64_t pairs_before = count_pairs(s);
  for (int rep = 0; rep < o.reps; ++rep) {
    for (std::size_t k = 0; k < count; ++k) {
      Result& r = results[k];
      omp_set_num_threads(r.threads);
      const PhaseTimes before = s.times;
      const double t0 = omp_get_wtime();
      if (!take_steps(s, r.steps, "timed")) return false;
      const double t = omp_get_wtime() - t0;
      b.seconds[k].push_back(t);
      r.timed_seconds += t;
      accumulate(r.phases, difference(s.times, before));
      const std::uint64_t pairs_after = count_pairs(s);
      const double pairs = 0.5 * (static_cast<double>(pairs_before) + static_cast<double>(pairs_after));
      b.pair_rates[k].push_back(pairs * r.steps / t);
      b.pairs_sum[k] += pairs;
      pairs_before = pairs_after;
    }
  }
  return true;
}

// The medians and means of results[0, count) from their blocks, for n particles.
void summarise(const BlockTimes& b, int reps, double n, const SolverState& s, Result* results, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) {
    Result& r = results[k];
    r.neighbours_per_particle = b.pairs_sum[k] / reps / n;
    r.median_seconds = median(b.seconds[k]);
    r.particle_steps_per_s = n * r.steps / r.median_seconds;
    r.pairs_per_s = median(b.pair_rates[k]);
    r.load_average = load_average();
    r.dt = s.last_dt;
  }
}

// One size at every thread count, on one state. The repetitions interleave the
// thread counts (rep 1 at 1, 2 threads, rep 2 at 1, 2 threads, ...) so that a
// change in the machine's load hits all of them alike and the speed-up stays fair.
bool run_size(const Options& o, long requested, std::vector<Result>& out) {
  const int rows = rows_for(requested);
  const BoxCase box = box_case(rows, o);
  omp_set_num_threads(o.threads.front());

  release_free_memory();
  const long long rss0 = proc_status_bytes("VmRSS");
  const bool hwm_reset = reset_peak_rss();
  const long long maxrss0 = max_rss_bytes();

  SolverState s = box_solver(box);
  const double n = static_cast<double>(s.particles.size());
  if (!take_steps(s, o.warmup, "warm-up")) return false;

  // Memory now, before the pair counts allocate: after the warm-up the state
  // and its working storage are fully allocated (the time loop allocates nothing).
  const long long rss1 = proc_status_bytes("VmRSS");
  const long long hwm1 = proc_status_bytes("VmHWM");
  const double resident = rss0 >= 0 && rss1 >= 0 ? (rss1 - rss0) / n : NAN;
  const double peak = hwm_reset && hwm1 >= 0 && rss0 >= 0
                          ? (hwm1 - rss0) / n
                          : (max_rss_bytes() - maxrss0) / n;  // ru_maxrss only grows: honest for rising sizes

  const std::size_t first = out.size();
  if (!add_results(o, requested, rows, resident, peak, s.settings.numerics.smoothing_period, s, out)) return false;
  const std::size_t count = o.threads.size();
  BlockTimes blocks;
  if (!time_blocks(o, s, &out[first], count, blocks)) return false;
  summarise(blocks, o.reps, n, s, &out[first], count);
  return true;
}

// --- reporting ----------------------------------------------------------------

double share(double part, double total) { return total > 0 ? 100.0 * part / total : 0.0; }

double other_seconds(const Result& r) { return std::max(0.0, r.timed_seconds - r.phases.total()); }

void print_header() {
  std::printf("%9s %3s %6s %9s %12s %12s %6s %8s %8s | %5s %5s %5s %5s %5s %5s %5s\n", "particles", "thr", "steps",
              "s/block", "part-step/s", "pairs/s", "nbrs", "peakB/p", "rssB/p", "grid%", "intr%", "intg%", "smth%",
              "out%", "oth%", "load");
}

void print_row(const Result& r) {
  const double T = r.timed_seconds;
  std::printf("%9zu %3d %6ld %9.3f %12.4g %12.4g %6.2f %8.0f %8.0f | %5.1f %5.1f %5.1f %5.1f %5.1f %5.1f %5.2f\n",
              r.particles, r.threads, r.steps, r.median_seconds, r.particle_steps_per_s, r.pairs_per_s,
              r.neighbours_per_particle, r.peak_bytes_per_particle, r.resident_bytes_per_particle,
              share(r.phases.neighbour_grid, T), share(r.phases.interactions, T), share(r.phases.integration, T),
              share(r.phases.smoothing, T), share(r.phases.output, T),
              share(other_seconds(r), T), r.load_average);
  std::fflush(stdout);
}

// Speed-up and efficiency of every thread count against one thread, per size.
void print_scaling(const std::vector<Result>& results) {
  bool header = false;
  for (const Result& base : results) {
    if (base.threads != 1) continue;
    for (const Result& r : results) {
      if (r.requested != base.requested || r.threads <= 1) continue;
      if (!header) {
        std::printf("\nparallel scaling (median particle-steps/s against 1 thread)\n");
        std::printf("%9s %3s %9s %10s\n", "particles", "thr", "speed-up", "efficiency");
        header = true;
      }
      const double speedup = r.particle_steps_per_s / base.particle_steps_per_s;
      std::printf("%9zu %3d %9.2f %9.0f%%\n", r.particles, r.threads, speedup, 100.0 * speedup / r.threads);
    }
  }
}

bool write_csv(const std::string& path, const std::vector<Result>& results) {
  std::ofstream out(path);
  if (!out) return false;
  out << "requested,particles,fluid_rows,threads,steps,reps,median_block_s,particle_steps_per_s,pairs_per_s,"
         "neighbours_per_particle,peak_bytes_per_particle,resident_bytes_per_particle,dt_s,"
         "share_neighbour_grid,share_interactions,share_integration,share_smoothing,"
         "share_output,share_other,load_average\n";
  out.precision(8);
  for (const Result& r : results) {
    const double T = r.timed_seconds;
    out << r.requested << ',' << r.particles << ',' << r.rows << ',' << r.threads << ',' << r.steps << ','
        << r.reps << ',' << r.median_seconds << ',' << r.particle_steps_per_s << ',' << r.pairs_per_s << ','
        << r.neighbours_per_particle << ',' << r.peak_bytes_per_particle << ',' << r.resident_bytes_per_particle
        << ',' << r.dt << ',' << share(r.phases.neighbour_grid, T) / 100 << ','
        << share(r.phases.interactions, T) / 100 << ',' << share(r.phases.integration, T) / 100 << ','
        << share(r.phases.smoothing, T) / 100 << ','
        << share(r.phases.output, T) / 100 << ',' << share(other_seconds(r), T) / 100 << ','
        << r.load_average << '\n';
  }
  return static_cast<bool>(out);
}

// A number as JSON (NaN and Inf become null).
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

bool write_json(const std::string& path, const Options& o, const std::vector<Result>& results) {
  std::ofstream out(path);
  if (!out) return false;
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  out << "{\n  \"benchmark\": \"coralsph periodic shear box\",\n  \"version\": \"" CORALSPH_VERSION "\",\n"
      << "  \"date\": \"" << date << "\",\n  \"hardware_threads\": " << omp_get_num_procs()
      << ", \"pair_lanes\": " << kPairLanes << ", \"dimensions\": " << kDimension << ",\n"
      << "  \"scheme\": \"" << (o.transport ? "transport" : "paper") << "\", \"shifting\": "
      << (shifting_on(o) ? "true" : "false") << ", \"food\": " << (o.food ? "true" : "false") << ",\n"
      << "  \"results\": [\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    const double T = r.timed_seconds;
    out << "    {\"requested\": " << r.requested << ", \"particles\": " << r.particles
        << ", \"fluid_rows\": " << r.rows << ", \"threads\": " << r.threads << ", \"steps\": " << r.steps
        << ", \"reps\": " << r.reps << ", \"median_block_s\": " << json_number(r.median_seconds)
        << ", \"particle_steps_per_s\": " << json_number(r.particle_steps_per_s)
        << ", \"pairs_per_s\": " << json_number(r.pairs_per_s)
        << ", \"neighbours_per_particle\": " << json_number(r.neighbours_per_particle)
        << ", \"peak_bytes_per_particle\": " << json_number(r.peak_bytes_per_particle)
        << ", \"resident_bytes_per_particle\": " << json_number(r.resident_bytes_per_particle)
        << ", \"dt_s\": " << json_number(r.dt) << ", \"phase_share\": {"
        << "\"neighbour_grid\": " << json_number(share(r.phases.neighbour_grid, T) / 100)
        << ", \"interactions\": " << json_number(share(r.phases.interactions, T) / 100)
        << ", \"integration\": " << json_number(share(r.phases.integration, T) / 100)
        << ", \"smoothing\": " << json_number(share(r.phases.smoothing, T) / 100)
        << ", \"output\": " << json_number(share(r.phases.output, T) / 100)
        << ", \"other\": " << json_number(share(other_seconds(r), T) / 100) << "}"
        << ", \"load_average\": " << json_number(r.load_average) << "}"
        << (k + 1 < results.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  return static_cast<bool>(out);
}

bool sane(const Result& r) {
  return std::isfinite(r.particle_steps_per_s) && r.particle_steps_per_s > 0 && std::isfinite(r.pairs_per_s) &&
         r.pairs_per_s > 0;
}

}  // namespace

// --dimensions D: the options without it and D (0 where it is not given).
int requested_dimensions(int argc, char** argv, std::vector<char*>& rest) {
  int dimensions = 0;
  rest.assign(argv, argv + argc);
  for (std::size_t i = 1; i < rest.size(); ++i) {
    std::string arg = rest[i], value;
    if (arg.rfind("--dimensions=", 0) == 0) {
      value = arg.substr(13);
      rest.erase(rest.begin() + static_cast<long>(i));
    } else if (arg == "--dimensions") {
      if (i + 1 >= rest.size()) usage_error("--dimensions needs a value");
      value = rest[i + 1];
      rest.erase(rest.begin() + static_cast<long>(i), rest.begin() + static_cast<long>(i) + 2);
    } else {
      continue;
    }
    if (value != "2" && value != "3") usage_error("--dimensions: expected 2 or 3, got '" + value + "'");
    dimensions = value[0] - '0';
    --i;
  }
  rest.push_back(nullptr);
  return dimensions;
}

// Runs the benchmark of the other dimension, beside this binary, with the options rest.
[[noreturn]] void exec_other_dimension(const char* self, int dimensions, std::vector<char*>& rest) {
  std::string path = self;
  const std::size_t slash = path.rfind('/');
  path = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) +
         (dimensions == 3 ? "coralsph_bench_3d" : "coralsph_bench");
  rest[0] = const_cast<char*>(path.c_str());
  execv(path.c_str(), rest.data());
  std::fprintf(stderr, "coralsph_bench: --dimensions %d: cannot run %s: %s\n", dimensions, path.c_str(),
               std::strerror(errno));
  std::exit(2);
}

int main(int argc, char** argv) {
  std::vector<char*> rest;
  const int dimensions = requested_dimensions(argc, argv, rest);
  if (dimensions != 0 && dimensions != kDimension) exec_other_dimension(argv[0], dimensions, rest);
  argc = static_cast<int>(rest.size()) - 1;
  argv = rest.data();
#ifdef __GLIBC__
  // Large arrays straight from mmap, so that a freed state goes back to the
  // system and the next size's RSS increase is its own.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
  const Options o = parse_options(argc, argv);
  std::printf("coralsph_bench %s: %dD periodic shear box, lid %g m/s, c = 10 m/s, aspect %g:1, %d wall layers, "
              "%d hardware threads, %d pair lanes, %s scheme, shifting %s%s\n",
              CORALSPH_VERSION, kDimension, kLidSpeed, kAspect, kWallLayers, omp_get_num_procs(), kPairLanes,
              o.transport ? "transport-velocity" : "paper's", shifting_on(o) ? "on" : "off", o.food ? ", food on" : "");
  std::printf("warm-up %ld steps, %d repetition(s), %s steps per repetition; medians\n\n", o.warmup, o.reps,
              o.steps > 0 ? std::to_string(o.steps).c_str() : "auto");
  print_header();

  std::vector<Result> results;
  int code = 0;
  const double start = omp_get_wtime();
  for (long size : o.sizes) {
    const std::size_t first = results.size();
    bool ok = false;
#if CORALSPH_DIMENSION == 2
    try {
      ok = run_size(o, size, results);
    } catch (const CaseError& e) {
      std::fprintf(stderr, "coralsph_bench: the benchmark case was refused: %s\n", e.what());
      return 1;
    }
#else
    ok = run_size(o, size, results);
#endif
    if (!ok) return 1;
    for (std::size_t k = first; k < results.size(); ++k) {
      print_row(results[k]);
      if (!sane(results[k])) {
        std::fprintf(stderr, "coralsph_bench: throughput is not positive and finite for %zu particles\n",
                     results[k].particles);
        code = 1;
      }
    }
  }
  print_scaling(results);
  std::printf("\nparticle-steps/s and pairs/s: median block; pairs = directed neighbour pairs within 2h.\n"
              "peakB/p: VmHWM increase over build + run; rssB/p: VmRSS increase with the state allocated.\n"
              "phase shares from state.times over all timed blocks; oth%% = wall time outside the timed phases.\n"
              "load: 1-minute load average after the row (the machine may be shared; %d hardware threads).\n",
              omp_get_num_procs());

  if (!o.csv.empty() && !write_csv(o.csv, results)) {
    std::fprintf(stderr, "coralsph_bench: cannot write %s\n", o.csv.c_str());
    code = 1;
  }
  if (!o.json.empty() && !write_json(o.json, o, results)) {
    std::fprintf(stderr, "coralsph_bench: cannot write %s\n", o.json.c_str());
    code = 1;
  }
  if (o.smoke) std::printf("smoke: %s in %.2f s\n", code == 0 ? "ok" : "FAILED", omp_get_wtime() - start);
  return code;
}
