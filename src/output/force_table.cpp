#include "coralsph/output/force_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "coralsph/output/snapshots.hpp"
#include "coralsph/output/output_dir.hpp"

namespace coralsph {

namespace fs = std::filesystem;

namespace {
// Opens the table at path with its header: a restart (continuing) keeps the
// rows of times before restart_time, not those of a future it runs again.
std::ofstream open_time_table(const std::string& path, const std::string& header, bool continuing,
                              double restart_time) {
  if (continuing)
    keep_csv_rows(
        path, [restart_time](const std::string& time) { return std::stod(time) < restart_time; }, header);
  return open_csv_table(path, continuing, header);
}

}  // namespace

ForceTable open_force_table(const std::string& dir, double density, double speed, double length, bool continuing,
                            double restart_time) {
  ForceTable t;
  t.path = (fs::path(dir) / kForceTableName).string();
  t.coefficients = speed > 0.0 && length > 0.0;
  if (t.coefficients) t.coefficient_scale = 2.0 / (density * speed * speed * length);
  // Fx, Fy (, Fz), then each part's components; 2D: N per metre of depth, 3D: N.
  std::string header = "time,body";
  for (const char* part : {"", "_pressure", "_viscous"})
    for (int d = 0; d < kDimension; ++d) header += std::string(",F") + axis_name(d) + part;
  t.out = open_time_table(t.path, header + (t.coefficients ? ",c_D,c_L" : ""), continuing, restart_time);
  return t;
}

void write_force_rows(ForceTable& t, double time, const std::vector<BodyIds>& bodies,
                      const std::vector<BodyForce>& forces) {
  std::ostringstream rows;
  rows.precision(17);  // the time is read back exactly by a restart
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodyForce& f = forces[b];
    const Vec total = f.total();
    rows << time << "," << bodies[b].name;
    rows.precision(10);
    for (const Vec& v : {total, f.pressure, f.viscous})
      for (int d = 0; d < kDimension; ++d) rows << "," << v[d];
    if (t.coefficients) rows << "," << t.coefficient_scale * total[0] << "," << t.coefficient_scale * total[1];
    rows << "\n";
    rows.precision(17);
  }
  append_table_rows(t.out, t.path, rows.str());
}

EnergyTable open_energy_table(const std::string& dir, bool continuing, double restart_time) {
  EnergyTable t;
  t.path = (fs::path(dir) / kEnergyTableName).string();
  std::string header = "time";
  for (const EnergyColumn& c : kEnergyColumns) header += std::string(",") + c.name;
  t.out = open_time_table(t.path, header, continuing, restart_time);
  return t;
}

void write_energy_row(EnergyTable& t, double time, const EnergyBudget& e) {
  std::ostringstream row;
  row.precision(17);  // the time is read back exactly by a restart
  row << time;
  row.precision(10);
  for (const EnergyColumn& c : kEnergyColumns) row << "," << e.*c.value;
  row << "\n";
  append_table_rows(t.out, t.path, row.str());
}

bool table_row_due(double t0, double t1, double every) {
  // The first multiple of every at or after t0, where t0 a few ulps past a
  // multiple counts as at it. The tolerance is relative to the quotient below
  // one interval: an interval far longer than the run must not make every
  // step's start count as t = 0.
  const double intervals = t0 / every;
  const double first = std::ceil(intervals - 1e-9 * std::min(1.0, intervals)) * every;
  return first < t1 * (1.0 - 1e-12);
}

}  // namespace coralsph
