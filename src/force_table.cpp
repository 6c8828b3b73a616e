#include "coralsph/force_table.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "coralsph/io.hpp"
#include "coralsph/output_dir.hpp"

namespace coralsph {

namespace fs = std::filesystem;

ForceTable open_force_table(const std::string& dir, const CaseConfig& c, bool continuing, double restart_time) {
  ForceTable t;
  t.path = (fs::path(dir) / kForceTableName).string();
  t.coefficients = c.force_reference_speed > 0.0 && c.force_reference_length > 0.0;
  if (t.coefficients)
    t.coefficient_scale = 2.0 / (c.density * c.force_reference_speed * c.force_reference_speed * c.force_reference_length);
  // A restart keeps the rows of the times before it, not those of a future it runs again.
  if (continuing)
    keep_csv_rows(t.path, [restart_time](const std::string& time) { return std::stod(time) < restart_time; });
  t.out = open_csv_table(t.path, continuing,
                         std::string("time,body,Fx,Fy,Fx_pressure,Fy_pressure,Fx_viscous,Fy_viscous") +
                             (t.coefficients ? ",c_D,c_L" : ""));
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
    rows << "," << total[0] << "," << total[1] << "," << f.pressure[0] << "," << f.pressure[1] << "," << f.viscous[0]
         << "," << f.viscous[1];
    if (t.coefficients) rows << "," << t.coefficient_scale * total[0] << "," << t.coefficient_scale * total[1];
    rows << "\n";
    rows.precision(17);
  }
  t.out << rows.str();
  t.out.flush();
  if (!t.out) throw IoError(t.path + ": write failed (disk full?)");
}

bool forces_due(double t0, double t1, double every) {
  const double first = std::ceil(t0 / every - 1e-9) * every;  // the first multiple at or after t0
  return first < t1 * (1.0 - 1e-12);
}

}  // namespace coralsph
