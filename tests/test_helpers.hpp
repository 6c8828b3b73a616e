#pragma once
// Shared helpers for the tests: small particle sets and sorted grids.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include "coralsph/config/case_config.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/output/snapshots.hpp"
#include "lattice.hpp"

namespace coralsph_test {

inline std::string source_path(const std::string& relative) { return std::string(CORALSPH_SOURCE_DIR) + "/" + relative; }

// The whole text of a file ("" if it cannot be read).
inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path for a test's output directory, removed if it exists: unique per
// process, so that test runs of two checkouts at once do not collide.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("coralsph_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// The error that parsing a case file with one text replaced gives ("" when it
// parses). The text is parsed as if it were the file (relative paths in it
// resolve next to it).
inline std::string edited_case_error(const std::string& case_file, const std::string& from, const std::string& to) {
  std::string text = file_text(source_path(case_file));
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text to replace is not in " + case_file + ": " + from;
  text.replace(at, from.size(), to);
  try {
    coralsph::parse_case(text, source_path(case_file));
  } catch (const coralsph::CaseError& e) {
    return e.what();
  }
  return "";
}

// edited_case_error with `to` naming a data file written for the call: the
// file tests/data/<stem>_<pid><extension> holds contents while the case is
// parsed ("@FILE@" in `to` stands for its name).
inline std::string edited_case_error_with_file(const std::string& case_file, const std::string& from,
                                               const std::string& to, const std::string& stem,
                                               const std::string& extension, const std::string& contents) {
  const std::string name = stem + "_" + std::to_string(::getpid()) + extension;
  const std::string path = source_path("tests/data/" + name);
  {
    std::ofstream out(path);
    out << contents;
  }
  std::string edited = to;
  edited.replace(edited.find("@FILE@"), 6, name);
  const std::string e = edited_case_error(case_file, from, edited);
  std::remove(path.c_str());
  return e;
}

// A quiet run (run_case) of a case file of the source tree into dir, with
// overrides, optionally continuing from a snapshot ("latest"), on threads
// (0: OpenMP's default); returns the exit code.
inline int run_quietly(const std::string& case_file, const std::filesystem::path& dir,
                       std::vector<coralsph::Override> overrides, const std::string& restart = "", int threads = 0) {
  coralsph::RunOptions o;
  o.case_path = source_path(case_file);
  o.output_dir = dir.string();
  o.overrides = std::move(overrides);
  o.quiet = true;
  o.restart = restart;
  o.threads = threads;
  return coralsph::run_case(o);
}

namespace detail {
template <class T>
bool same_bits(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, coralsph::Vec>) return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
  else return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class T>
std::string value_text(const T& v) {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10);
  if constexpr (std::is_same_v<T, coralsph::Vec>) {
    s << "(";
    for (int d = 0; d < v.size(); ++d) s << (d ? ", " : "") << v[d];
    s << ")";
  } else if constexpr (std::is_enum_v<T>) {
    s << static_cast<unsigned>(v);
  } else {
    s << v;
  }
  return s.str();
}
}  // namespace detail

// The first difference between two particle sets, field by field in
// for_each_field's order (every field of ParticleSet), bitwise (a NaN equals
// the same NaN): "" when they are the same, else the field's name, the
// particle and both values. by_id compares the particles of equal id (the two
// sets may hold them in different orders); otherwise index by index.
inline std::string first_field_difference(const coralsph::ParticleSet& a, const coralsph::ParticleSet& b,
                                          bool by_id = false) {
  if (a.size() != b.size())
    return "particle counts differ: " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  std::vector<std::uint32_t> ia(a.size()), ib(b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ia[k] = ib[k] = static_cast<std::uint32_t>(k);
  if (by_id) {
    ia = coralsph::index_by_id(a);
    ib = coralsph::index_by_id(b);
  }
  std::string difference;
  coralsph::for_each_field([&](const coralsph::FieldInfo& info, auto member) {
    if (!difference.empty()) return;
    const auto &fa = a.*member, &fb = b.*member;
    if (fa.size() != fb.size()) {
      difference = std::string(info.name) + ": sizes differ, " + std::to_string(fa.size()) + " and " +
                   std::to_string(fb.size());
      return;
    }
    for (std::size_t k = 0; k < fa.size() && k < ia.size(); ++k)
      if (!detail::same_bits(fa[ia[k]], fb[ib[k]])) {
        difference = std::string(info.name) + " differs at particle " + std::to_string(ia[k]) + " (id " +
                     std::to_string(a.id[ia[k]]) + "): " + detail::value_text(fa[ia[k]]) + " and " +
                     detail::value_text(fb[ib[k]]);
        return;
      }
  });
  return difference;
}

// The first difference between two snapshot files: their time, step, growth
// step, phase, last time step and restart state (bitwise), then every particle
// field (first_field_difference); "" when they are the same.
inline std::string first_snapshot_difference(const std::string& path_a, const std::string& path_b) {
  coralsph::SnapshotInfo ia, ib;
  const coralsph::ParticleSet a = coralsph::read_snapshot(path_a, ia), b = coralsph::read_snapshot(path_b, ib);
  const auto differ = [](const std::string& what, const auto& x, const auto& y) {
    return what + " differs: " + detail::value_text(x) + " and " + detail::value_text(y);
  };
  if (!detail::same_bits(ia.time, ib.time)) return differ("time", ia.time, ib.time);
  if (ia.step != ib.step) return differ("step", ia.step, ib.step);
  if (ia.growth_step != ib.growth_step) return differ("growth_step", ia.growth_step, ib.growth_step);
  if (ia.phase != ib.phase) return differ("phase", ia.phase, ib.phase);
  if (!detail::same_bits(ia.last_dt, ib.last_dt)) return differ("last_dt", ia.last_dt, ib.last_dt);
  if (ia.restart_state.size() != ib.restart_state.size())
    return differ("the restart state's length", ia.restart_state.size(), ib.restart_state.size());
  for (std::size_t k = 0; k < ia.restart_state.size(); ++k) {
    const auto &x = ia.restart_state[k], &y = ib.restart_state[k];
    if (x.first != y.first) return differ("restart state entry " + std::to_string(k) + "'s name", x.first, y.first);
    if (!detail::same_bits(x.second, y.second)) return differ("restart state " + x.first, x.second, y.second);
  }
  return first_field_difference(a, b);
}

// A run of case_file with overrides, stopped at time.end = stop_time and
// restarted from its latest snapshot, against the straight run: "" when the
// last snapshots and growth.csv are bitwise equal, else what differs.
inline std::string restart_difference(const std::string& case_file, const std::vector<coralsph::Override>& overrides,
                                      const std::string& stop_time, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path straight = fresh_dir(name + "_straight"), split = fresh_dir(name + "_split");
  std::vector<coralsph::Override> first = overrides;
  first.push_back({"time.end", stop_time});
  std::string problem;
  if (run_quietly(case_file, straight, overrides) != coralsph::exit_ok) problem = "the straight run failed";
  else if (run_quietly(case_file, split, first) != coralsph::exit_ok) problem = "the first part failed";
  else if (run_quietly(case_file, split, overrides, "latest") != coralsph::exit_ok) problem = "the restart failed";
  if (problem.empty()) {
    const std::vector<std::string> a = coralsph::snapshot_files(straight.string());
    const std::vector<std::string> b = coralsph::snapshot_files(split.string());
    if (a.empty() || b.empty()) problem = "no snapshots";
    else problem = first_snapshot_difference(a.back(), b.back());
    if (problem.empty() && file_text(straight / "growth.csv") != file_text(split / "growth.csv"))
      problem = "growth.csv differs";
  }
  fs::remove_all(straight);
  fs::remove_all(split);
  return problem;
}

}  // namespace coralsph_test
