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
  velocity_previous.push_back(v);
  density_previous.push_back(rho);
}

namespace {
template <class T>
void gather(std::vector<T>& field, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  const std::size_t n = order.size();
  scratch.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) scratch[i] = field[order[i]];
  field.swap(scratch);
}
}  // namespace

void permute(ParticleSet& p, const std::vector<std::uint32_t>& order, ParticleSet& s) {
  gather(p.position, order, s.position);
  gather(p.velocity, order, s.velocity);
  gather(p.density, order, s.density);
  gather(p.pressure, order, s.pressure);
  gather(p.mass, order, s.mass);
  gather(p.kind, order, s.kind);
  gather(p.id, order, s.id);
  gather(p.energetic_reserves, order, s.energetic_reserves);
  gather(p.mean_speed, order, s.mean_speed);
  gather(p.speed_sum, order, s.speed_sum);
  gather(p.velocity_previous, order, s.velocity_previous);
  gather(p.density_previous, order, s.density_previous);
}

std::vector<std::uint32_t> index_by_id(const ParticleSet& p) {
  std::vector<std::uint32_t> index(p.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<std::uint32_t>(i);
  return index;
}

}  // namespace coralsph
