#include "coralsph/particles.hpp"

#include <limits>

namespace coralsph {

void ParticleSet::resize(std::size_t n) {
  position.resize(n);
  velocity.resize(n);
  density.resize(n);
  pressure.resize(n);
  mass.resize(n);
  kind.resize(n);
  id.resize(n);
  energetic_reserves.resize(n);
  mean_speed.resize(n);
  speed_sum.resize(n);
  local_speed.resize(n, std::numeric_limits<double>::quiet_NaN());
  velocity_previous.resize(n);
  density_previous.resize(n);
}

void ParticleSet::push_back(const Vec& r, const Vec& v, double rho, double m, Kind k) {
  id.push_back(position.size());
  position.push_back(r);
  velocity.push_back(v);
  density.push_back(rho);
  pressure.push_back(0.0);
  mass.push_back(m);
  kind.push_back(k);
  energetic_reserves.push_back(0.0);
  mean_speed.push_back(0.0);
  speed_sum.push_back(0.0);
  local_speed.push_back(std::numeric_limits<double>::quiet_NaN());
  velocity_previous.push_back(v);
  density_previous.push_back(rho);
}

namespace {
// One work-shared loop without a barrier; called inside a parallel region.
template <class T>
void gather_nowait(const std::vector<T>& field, const std::vector<std::uint32_t>& order, std::vector<T>& out) {
  const std::size_t n = order.size();
#pragma omp for schedule(static) nowait
  for (std::size_t i = 0; i < n; ++i) out[i] = field[order[i]];
}
}  // namespace

void permute(ParticleSet& p, const std::vector<std::uint32_t>& order, ParticleSet& s) {
  // One parallel region for all fields: a region per field costs a barrier
  // each, which is slow when the cores are shared with other processes.
  s.resize(order.size());
#pragma omp parallel
  {
    gather_nowait(p.position, order, s.position);
    gather_nowait(p.velocity, order, s.velocity);
    gather_nowait(p.density, order, s.density);
    gather_nowait(p.pressure, order, s.pressure);
    gather_nowait(p.mass, order, s.mass);
    gather_nowait(p.kind, order, s.kind);
    gather_nowait(p.id, order, s.id);
    gather_nowait(p.energetic_reserves, order, s.energetic_reserves);
    gather_nowait(p.mean_speed, order, s.mean_speed);
    gather_nowait(p.speed_sum, order, s.speed_sum);
    gather_nowait(p.local_speed, order, s.local_speed);
    gather_nowait(p.velocity_previous, order, s.velocity_previous);
    gather_nowait(p.density_previous, order, s.density_previous);
  }
  std::swap(p, s);
}

std::vector<std::uint32_t> index_by_id(const ParticleSet& p) {
  std::vector<std::uint32_t> index(p.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<std::uint32_t>(i);
  return index;
}

}  // namespace coralsph
