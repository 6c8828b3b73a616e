// A body's closed surface from an STL file (geometry.obstacles[].file): the
// binary form (an 80-byte header, a triangle count, 50 bytes a triangle) or
// the ASCII one (facet ... outer loop, three vertex lines, endloop endfacet),
// in m. Refused with the file and the reason: unreadable, a count that does
// not match the size, a vertex that is not three numbers, a surface that is
// not closed, or one of no volume.
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>

#include "case_reader.hpp"

namespace coralsph::case_file {

namespace {

bool binary_stl(const std::string& bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  return bytes.size() == 84 + 50ull * count;
}

std::vector<Vec> binary_triangles(const std::string& bytes) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  std::vector<Vec> corners;
  for (std::uint32_t t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, bytes.data() + 84 + 50ull * t + 12 + 12 * k, 12);  // after the facet's normal
      Vec v = Vec::Zero();
      for (int d = 0; d < kDimension; ++d) v[d] = xyz[d];  // 3D only (read_obstacle)
      corners.push_back(v);
    }
  return corners;
}

// The ASCII form's vertex lines; fail(line, what) refuses.
template <class Fail>
std::vector<Vec> ascii_triangles(const std::string& text, Fail fail) {
  std::vector<Vec> corners;
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word) || word != "vertex") continue;
    Vec v = Vec::Zero();
    double xyz[3];
    if (!(words >> xyz[0] >> xyz[1] >> xyz[2]) || !std::isfinite(xyz[0] + xyz[1] + xyz[2]))
      fail(n, "expected 'vertex x y z' (three numbers, m)");
    for (int d = 0; d < kDimension; ++d) v[d] = xyz[d];  // 3D only (read_obstacle)
    corners.push_back(v);
  }
  if (text.compare(0, 5, "solid") != 0) fail(1, "expected a binary STL or an ASCII one starting with 'solid'");
  if (corners.size() % 3 != 0) fail(n, "the vertices do not make whole triangles (three a facet)");
  return corners;
}

// The first edge not shared by exactly two triangles, as text; empty when closed.
std::string open_edge(const std::vector<Vec>& corners) {
  std::map<std::array<double, 3>, int> ids;
  auto id = [&](const Vec& v) {
    std::array<double, 3> key{};
    for (int d = 0; d < kDimension; ++d) key[d] = v[d];
    return ids.emplace(key, static_cast<int>(ids.size())).first->second;
  };
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const int a = id(corners[t + k]), b = id(corners[t + (k + 1) % 3]);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& e : edges)
    if (e.second != 2) return "an edge belongs to " + std::to_string(e.second) + " triangle(s), not 2";
  return "";
}

}  // namespace

std::vector<Vec> read_stl_surface(const Section& s, const std::string& key, const std::string& case_path) {
  const std::filesystem::path path = std::filesystem::path(case_path).parent_path() / s.text(key);
  const std::string bytes = case_file_bytes(s, key, path);
  auto fail = [&](std::size_t line, const std::string& what) {
    s.fail(key, path.string() + ":" + std::to_string(line) + ": " + what);
  };
  const std::vector<Vec> corners = binary_stl(bytes) ? binary_triangles(bytes) : ascii_triangles(bytes, fail);
  if (corners.size() < 12) s.fail(key, path.string() + ": expected a closed surface of at least 4 triangles");
  const std::string open = open_edge(corners);
  if (!open.empty()) s.fail(key, path.string() + ": not a closed surface: " + open);
  return corners;
}

}  // namespace coralsph::case_file
