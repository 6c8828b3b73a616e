#include "coralsph/force_table.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "coralsph/io.hpp"
#include "coralsph/output_dir.hpp"

namespace coralsph {

namespace fs = std::filesystem;

namespace {
// Keeps the header and the rows of times before t (a restart must not keep
// rows of a future that is run again).
void truncate_force_table(const std::string& path, double t) {
  std::ifstream in(path);
  std::string header, line, kept;
  std::getline(in, header);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (std::stod(line.substr(0, line.find(','))) < t) kept += line + "\n";
  }
  in.close();
  std::ofstream out(path, std::ios::trunc);
  out << header << "\n" << kept;
}
}  // namespace

ForceTable open_force_table(const std::string& dir, const CaseConfig& c, bool continuing, double restart_time) {
  ForceTable t;
  t.path = (fs::path(dir) / kForceTableName).string();
  t.coefficients = c.force_reference_speed > 0.0 && c.force_reference_length > 0.0;
  if (t.coefficients)
    t.coefficient_scale = 2.0 / (c.density * c.force_reference_speed * c.force_reference_speed * c.force_reference_length);
  const bool append = continuing && fs::exists(t.path);
  if (append) truncate_force_table(t.path, restart_time);
  t.out.open(t.path, append ? std::ios::app : std::ios::trunc);
  if (!append)
    t.out << "time,body,Fx,Fy,Fx_pressure,Fy_pressure,Fx_viscous,Fy_viscous" << (t.coefficients ? ",c_D,c_L" : "")
          << "\n";
  t.out.flush();
  if (!t.out) throw IoError(t.path + ": cannot write");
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
