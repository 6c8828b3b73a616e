#include "coralsph/setup/restart.hpp"

#include "coralsph/parallel/communicator.hpp"
#include "coralsph/setup/solver_setup.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <new>
#include <type_traits>
#include <utility>

namespace coralsph {

namespace fs = std::filesystem;

namespace {

// ---- The restart state: each value named once, in a table of where it lives.

// One number of a snapshot's restart_state: its name and where it lives in Owner.
template <class Owner>
struct RestartValue {
  const char* name;
  double (*get)(const Owner&);
  void (*set)(Owner&, double);
  bool always_written;  // false: snapshots of coralsph 0.1 lack it (no break-down was running): 0
};

template <class T>
double as_number(const T& value) {
  if constexpr (std::is_same_v<T, bool>) return value ? 1.0 : 0.0;
  else return static_cast<double>(value);
}

template <class T>
void assign_number(T& target, double value) {
  if constexpr (std::is_same_v<T, bool>) target = value != 0.0;
  else target = static_cast<T>(value);
}

// object.*First.*Rest...: a member, or a member of a member.
template <auto First, auto... Rest, class T>
auto& member(T& object) {
  if constexpr (sizeof...(Rest) == 0) return object.*First;
  else return member<Rest...>(object.*First);
}

template <class Owner, class M>
Owner owner_of(M Owner::*);  // the class of a pointer to member (unevaluated)

// The restart value `name` at object.*First.*Rest...
template <auto First, auto... Rest>
auto value(const char* name, bool always_written = true) {
  using Owner = decltype(owner_of(First));
  return RestartValue<Owner>{name, [](const Owner& o) { return as_number(member<First, Rest...>(o)); },
                             [](Owner& o, double v) { assign_number(member<First, Rest...>(o), v); },
                             always_written};
}

// The run loop's own values: where the snapshot stands in the series, when
// the next scheduled snapshot falls due, and the time-step floor (derived once
// from the initial speeds when the case leaves it unset).
struct RunMarks {
  std::size_t snapshot_index = 0;
  double next_output = 0.0;  // s
  double dt_floor = 0.0;     // s
};

const RestartValue<RunMarks> kRunValues[] = {
    value<&RunMarks::snapshot_index>("snapshot_index"),
    value<&RunMarks::next_output>("next_output"),
    value<&RunMarks::dt_floor>("dt_floor"),
};

using G = GrowthLoopState;
// The break-down's values: snapshots of coralsph 0.1 lack them (none was running: 0).
constexpr bool kSinceBreakDowns = false;

// The growth loop's values (the growth step is the snapshot's growth_step).
// A snapshot stores kRunValues, then these; a restart reads these first.
const RestartValue<G> kGrowthLoopValues[] = {
    value<&G::averaging>("growth_averaging"),
    value<&G::forced>("growth_forced"),
    value<&G::phase_steps>("growth_phase_steps"),
    value<&G::averaging_done>("growth_averaging_done"),
    value<&G::window, &SpeedWindow::duration>("window_duration"),
    value<&G::detector, &SteadyStateDetector::has_last>("detector_has_last"),
    value<&G::detector, &SteadyStateDetector::last_value>("detector_last_value"),
    value<&G::detector, &SteadyStateDetector::consecutive>("detector_consecutive"),
    value<&G::collapsing>("collapsing", kSinceBreakDowns),
    value<&G::collapse_steps>("collapse_steps", kSinceBreakDowns),
    value<&G::recovery_steps>("recovery_steps", kSinceBreakDowns),
    value<&G::last_collapse>("last_collapse", kSinceBreakDowns),
    value<&G::collapse_height_mark>("collapse_height_mark", kSinceBreakDowns),
    value<&G::collapse_released>("collapse_released", kSinceBreakDowns),
    value<&G::collapse_rounds>("collapse_rounds", kSinceBreakDowns),
};

// The open boundaries' values, in snapshots of runs with them only (a closed
// domain's snapshots stay as they were).
const RestartValue<OpenFlux> kOpenFluxValues[] = {
    value<&OpenFlux::next_id>("open_next_id", false),
    value<&OpenFlux::mass_in>("open_mass_in", false),
    value<&OpenFlux::mass_out>("open_mass_out", false),
    value<&OpenFlux::removed>("open_removed", false),
    value<&OpenFlux::reflected>("open_reflected", false),
    value<&OpenFlux::inflow_mean_pressure>("open_inflow_mean_pressure", false),
};

template <class Owner, std::size_t N>
void store(const RestartValue<Owner> (&values)[N], const Owner& object, SnapshotInfo& info) {
  for (const RestartValue<Owner>& v : values) info.restart_state.emplace_back(v.name, v.get(object));
}

// Throws IoError naming the first value the snapshot lacks.
template <class Owner, std::size_t N>
void restore(const RestartValue<Owner> (&values)[N], const SnapshotInfo& info, Owner& object) {
  for (const RestartValue<Owner>& v : values)
    v.set(object, v.always_written ? info.state(v.name) : info.state_or(v.name, 0.0));
}

// ---- What a restart may change in the case.

// "path = value" lines of a YAML tree, sorted.
void flatten(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), out);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (const auto& e : n) scalars = scalars && e.IsScalar();
    if (scalars) {
      std::string v;
      for (const auto& e : n) v += (v.empty() ? "" : ", ") + e.Scalar();
      out.push_back(path + " = [" + v + "]");
    } else {
      for (std::size_t i = 0; i < n.size(); ++i) flatten(n[i], path + "." + std::to_string(i), out);
    }
  } else {
    out.push_back(path + " = " + (n.IsScalar() ? n.Scalar() : std::string("~")));
  }
}

bool restart_may_change(const std::string& line) {
  return line.rfind("output.", 0) == 0 || line.rfind("time.end =", 0) == 0 || line.rfind("growth.steps =", 0) == 0 ||
         line.rfind("name =", 0) == 0;
}

// Drops the lines of the break-downs that lie ahead of the snapshot (after_step
// above `past`): those may be added, removed or changed on a restart.
void drop_future_collapses(const YAML::Node& root, std::uint64_t past, std::vector<std::string>& lines) {
  const YAML::Node list = root["growth"] ? root["growth"]["collapse"] : YAML::Node();
  if (!list || !list.IsSequence()) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    double after = 0;
    try {
      after = list[i]["after_step"].as<double>();
    } catch (const YAML::Exception&) {
      continue;
    }
    if (after <= static_cast<double>(past)) continue;
    const std::string prefix = "growth.collapse." + std::to_string(i) + ".";
    lines.erase(std::remove_if(lines.begin(), lines.end(),
                               [&](const std::string& l) { return l.rfind(prefix, 0) == 0; }),
                lines.end());
  }
}

// The case's lines that a restart must keep, sorted.
std::vector<std::string> kept_lines(const std::string& yaml, std::uint64_t past_collapses) {
  std::vector<std::string> lines;
  const YAML::Node root = YAML::Load(yaml);
  flatten(root, "", lines);
  drop_future_collapses(root, past_collapses, lines);
  lines.erase(std::remove_if(lines.begin(), lines.end(), restart_may_change), lines.end());
  std::sort(lines.begin(), lines.end());
  return lines;
}

// Throws CaseError when the case may not continue the snapshot at `path`. A
// break-down after the snapshot's growth step that has not started yet may
// still change.
void check_may_continue(const SnapshotInfo& info, const GrowthLoopState& loop, const CaseConfig& config,
                        const std::string& path, const std::string& case_path) {
  const bool current_started = loop.collapsing || loop.last_collapse == loop.growth_step;
  const std::uint64_t past = current_started || loop.growth_step == 0 ? loop.growth_step : loop.growth_step - 1;
  const std::string why = restart_incompatibility(info.case_yaml, config.case_text, past);
  if (!why.empty())
    throw CaseError("--restart " + path + ": cannot continue this snapshot with " + case_path + ": " + why +
                    " (only name, output.*, time.end, growth.steps and the growth.collapse steps still ahead "
                    "may change)");
}

// ---- Loading.

// The file that --restart names: a path, or "latest", the last snapshot in dir.
std::string restart_snapshot_path(const std::string& restart, const std::string& dir) {
  if (restart != "latest") return restart;
  const auto files = snapshot_files(dir);
  if (files.empty()) throw CaseError("--restart latest: " + dir + "/snapshots holds no snapshot");
  return files.back();
}

// The XDMF entries of dir's snapshots 0 to index, the last the one resumed from
// (at `path`), each with its own particle count (open boundaries change it);
// a CaseError when one of them is missing.
std::vector<XdmfEntry> snapshot_series(const std::string& dir, std::size_t index, const std::string& path) {
  std::vector<XdmfEntry> series;
  for (const std::string& f : snapshot_files(dir)) {
    if (series.size() > index) break;
    const std::string rel = "snapshots/" + fs::path(f).filename().string();
    if (rel != snapshot_name(series.size())) break;
    const SnapshotHeader h = read_snapshot_header(f);
    series.push_back({rel, h.time, h.particles});
  }
  if (series.size() != index + 1)
    throw CaseError("--restart " + path + ": " + dir + "/snapshots does not hold the snapshots before it");
  return series;
}

}  // namespace

SnapshotInfo snapshot_info(const CaseConfig& c, const SolverState& s, const GrowthLoopState& loop,
                           double next_output, std::size_t index, const std::string& phase) {
  SnapshotInfo info;
  info.time = s.time;
  info.step = s.step;
  info.growth_step = loop.growth_step;
  info.phase = phase;
  info.spacing = c.spacing;
  info.smoothing_length = c.smoothing_length();
  info.last_dt = s.last_dt;
  info.case_yaml = c.case_text;
  info.version = CORALSPH_VERSION;
  store(kRunValues, RunMarks{index, next_output, s.settings.numerics.dt_floor}, info);
  store(kGrowthLoopValues, loop, info);
  if (s.settings.open.any()) store(kOpenFluxValues, s.open_flux, info);
  return info;
}

ResumedRun resume_run(const Communicator& comm, const std::string& restart, const std::string& dir, const CaseConfig& config,
                      const std::string& case_path) {
  ResumedRun run;
  run.snapshot = restart_snapshot_path(restart, dir);
  run.loop = make_growth_loop(config.growth);
  SnapshotInfo info;
  ParticleSet particles;
  RunMarks marks;
  // A decomposed run's root reads the particles (the first sort sends each
  // rank its slab); every rank reads the info. A refusal reaches every rank.
  std::string refusal;
  bool out_of_memory = false;
  try {
    particles = read_snapshot(run.snapshot, info, comm.root());
    run.loop.growth_step = info.growth_step;
    restore(kGrowthLoopValues, info, run.loop);
    restore(kRunValues, info, marks);
    check_may_continue(info, run.loop, config, run.snapshot, case_path);
  } catch (const IoError& e) {
    refusal = std::string("--restart: ") + e.what();
  } catch (const CaseError& e) {
    refusal = e.what();
  } catch (const std::bad_alloc&) {
    out_of_memory = true;
  }
  if (any_over_ranks(comm, out_of_memory)) throw std::bad_alloc();
  refusal = agreed_refusal(comm, refusal, "--restart: " + run.snapshot + " could not be read by every process");
  if (!refusal.empty()) throw CaseError(refusal);
  SolverSettings settings = make_solver_settings(config);
  settings.numerics.dt_floor = marks.dt_floor;
  run.solver = make_solver(settings, std::move(particles), comm);
  run.solver.time = info.time;
  run.solver.step = info.step;
  run.solver.last_dt = info.last_dt;
  if (settings.open.any()) {
    const std::uint64_t next_id = run.solver.open_flux.next_id;  // max id + 1
    try {
      restore(kOpenFluxValues, info, run.solver.open_flux);
    } catch (const IoError& e) {
      throw CaseError(std::string("--restart: ") + e.what());
    }
    run.solver.open_flux.next_id = std::max(run.solver.open_flux.next_id, next_id);
  }
  run.next_output = marks.next_output;
  run.series = snapshot_series(dir, marks.snapshot_index, run.snapshot);
  return run;
}

std::string restart_incompatibility(const std::string& snapshot_yaml, const std::string& case_yaml,
                                    std::uint64_t past_collapses) {
  const std::vector<std::string> a = kept_lines(snapshot_yaml, past_collapses), b = kept_lines(case_yaml, past_collapses);
  std::vector<std::string> only_a, only_b;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_a));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_b));
  if (only_a.empty() && only_b.empty()) return "";
  // A key whose value changed first, so the message names one key's two values.
  const auto key_of = [](const std::string& line) { return line.substr(0, line.find(" = ")); };
  for (const std::string& in_case : only_b)
    for (const std::string& in_snapshot : only_a)
      if (key_of(in_case) == key_of(in_snapshot))
        return "the case has '" + in_case + "' where the snapshot's case has '" + in_snapshot + "'";
  if (!only_b.empty()) return "the case has '" + only_b.front() + "', which the snapshot's case does not";
  return "the snapshot's case has '" + only_a.front() + "', which the case does not";
}

}  // namespace coralsph
