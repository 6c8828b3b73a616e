#include "coralsph/core/particles.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
constexpr std::size_t field_count() {
  std::size_t n = 0;
  for_each_field([&](const FieldInfo&, auto) { ++n; });
  return n;
}
}  // namespace
// Every member of ParticleSet is one of for_each_field's fields.
static_assert(sizeof(ParticleSet) == field_count() * sizeof(std::vector<double>),
              "a member of ParticleSet is missing from for_each_field");

void ParticleSet::resize(std::size_t n) {
  for_each_field([&](const FieldInfo& f, auto member) {
    auto& field = this->*member;
    field.resize(n, field_fill(field, f));
  });
}

void ParticleSet::push_back(const Vec& r, const Vec& v, double rho, double m, Kind k) {
  const Vec r_copy = r, v_copy = v;  // r or v may be an element of this set
  const std::size_t i = size();
  for_each_field([&](const FieldInfo& f, auto member) {
    auto& field = this->*member;
    field.push_back(field_fill(field, f));
  });
  position[i] = r_copy;
  velocity[i] = v_copy;
  density[i] = rho;
  mass[i] = m;
  kind[i] = k;
  id[i] = i;
  velocity_previous[i] = v_copy;
  density_previous[i] = rho;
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
  for_each_field([&](const FieldInfo&, auto member) { gather_nowait(p.*member, order, s.*member); });
  std::swap(p, s);
}

void finish_fluid_window_average(ParticleSet& p, std::vector<double> ParticleSet::*sum_field,
                                 std::vector<double> ParticleSet::*mean_field, double window_duration,
                                 const char* what) {
  if (!(window_duration > 0.0))
    throw std::invalid_argument(std::string(what) + ": the averaging window must be longer than 0 s, got " +
                                std::to_string(window_duration));
  std::vector<double>& sum = p.*sum_field;
  std::vector<double>& mean = p.*mean_field;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i])) mean[i] = sum[i] / window_duration;
    sum[i] = 0.0;
  }
}

std::vector<std::uint32_t> index_by_id(const ParticleSet& p) {
  const std::size_t n = p.size();
  bool dense = true;  // ids 0..N-1: placed directly
  for (std::size_t i = 0; i < n && dense; ++i) dense = p.id[i] < n;
  std::vector<std::uint32_t> index(n, std::numeric_limits<std::uint32_t>::max());
  if (dense) {
    for (std::size_t i = 0; i < n; ++i) index[p.id[i]] = static_cast<std::uint32_t>(i);
    return index;
  }
  for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<std::uint32_t>(i);
  std::sort(index.begin(), index.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  return index;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
