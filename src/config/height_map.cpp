// A 3D seabed's height map: an ESRI ASCII grid (the raster a GIS exports
// from a multibeam survey) or a CSV of x, y, z on a regular grid. Anything
// that does not make one height per node of a regular grid is refused with
// the file, the line and what was expected.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <map>
#include <sstream>

#include "case_reader.hpp"

namespace coralsph::case_file {

namespace {

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// A whitespace-separated token and the line it is on.
struct Token {
  std::string text;
  std::size_t line;
};

std::vector<Token> tokens_of(const std::string& text) {
  std::vector<Token> out;
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char ch = text[i];
    if (ch == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(ch))) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
    out.push_back({text.substr(i, end - i), line});
    i = end;
  }
  return out;
}

HeightMap read_esri_grid(const Section& s, const std::string& key, const std::filesystem::path& path) {
  const std::vector<Token> t = tokens_of(case_file_bytes(s, key, path));
  auto refuse = [&](std::size_t line, const std::string& what) {
    s.fail(key, path.string() + ":" + std::to_string(line) + ": " + what);
  };
  auto number = [&](const Token& tok, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(tok.text.c_str(), &end);
    if (end == tok.text.c_str() || *end != '\0' || !std::isfinite(v))
      refuse(tok.line, "expected " + what + ", got '" + tok.text + "'");
    return v;
  };
  std::map<std::string, double> header;
  std::size_t k = 0;
  while (k + 1 < t.size() && std::isalpha(static_cast<unsigned char>(t[k].text[0]))) {
    header[lower(t[k].text)] = number(t[k + 1], "a number after " + t[k].text);
    k += 2;
  }
  const std::size_t first_data_line = k < t.size() ? t[k].line : t.empty() ? 1 : t.back().line;
  for (const char* name : {"ncols", "nrows", "cellsize"})
    if (!header.count(name))
      refuse(first_data_line, std::string("the ESRI ASCII grid's header has no ") + name +
                                  " (expected ncols, nrows, xllcorner or xllcenter, yllcorner or yllcenter, cellsize)");
  const bool corner = header.count("xllcorner") && header.count("yllcorner");
  if (!corner && !(header.count("xllcenter") && header.count("yllcenter")))
    refuse(first_data_line, "the ESRI ASCII grid's header has neither xllcorner, yllcorner nor xllcenter, yllcenter");
  HeightMap m;
  m.nx = static_cast<int>(header["ncols"]);
  m.ny = static_cast<int>(header["nrows"]);
  m.step_x = m.step_y = header["cellsize"];
  if (m.nx < 2 || m.ny < 2 || m.nx != header["ncols"] || m.ny != header["nrows"] ||
      static_cast<double>(m.nx) * m.ny > static_cast<double>(kTableMaxRows))
    refuse(1, "expected whole ncols, nrows >= 2 with ncols x nrows at most " + std::to_string(kTableMaxRows));
  if (!(m.step_x > 0.0)) refuse(1, "expected cellsize > 0 (m)");
  // Corner: the nodes are the cells' centres, half a cell in from the corner.
  m.x0 = corner ? header["xllcorner"] + 0.5 * m.step_x : header["xllcenter"];
  m.y0 = corner ? header["yllcorner"] + 0.5 * m.step_y : header["yllcenter"];
  const bool has_nodata = header.count("nodata_value") > 0;
  const double nodata = has_nodata ? header["nodata_value"] : 0.0;
  const std::size_t cells = static_cast<std::size_t>(m.nx) * m.ny;
  if (t.size() - k != cells)
    refuse(t.empty() ? 1 : t.back().line, "expected ncols x nrows = " + std::to_string(cells) + " heights, got " +
                                             std::to_string(t.size() - k));
  m.heights.assign(cells, 0.0);
  for (std::size_t c = 0; c < cells; ++c) {
    const Token& tok = t[k + c];
    const double z = number(tok, "a height (m)");
    const int row = static_cast<int>(c / m.nx), col = static_cast<int>(c % m.nx);
    if (has_nodata && z == nodata)
      refuse(tok.line, "row " + std::to_string(row + 1) + ", column " + std::to_string(col + 1) +
                           " is NODATA: expected a height at every node under the domain");
    m.heights[static_cast<std::size_t>(m.ny - 1 - row) * m.nx + col] = z;  // the first row is the north (largest y)
  }
  return m;
}

// The distinct values of v (sorted, equal within tol) and whether they are evenly spaced.
std::vector<double> distinct(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

HeightMap read_xyz_grid(const Section& s, const std::string& key, const std::string& case_path) {
  const std::vector<std::vector<double>> rows = read_number_table(s, key, case_path, "x (m), y (m), z (m)", 3, false);
  const std::string file = (std::filesystem::path(case_path).parent_path() / s.text(key)).string();
  std::vector<double> xs, ys;
  for (const std::vector<double>& r : rows) xs.push_back(r[0]), ys.push_back(r[1]);
  const auto [xmin, xmax] = std::minmax_element(xs.begin(), xs.end());
  const auto [ymin, ymax] = std::minmax_element(ys.begin(), ys.end());
  const double tol = 1e-9 * std::max({1.0, *xmax - *xmin, *ymax - *ymin});
  const std::vector<double> gx = distinct(xs, tol), gy = distinct(ys, tol);
  HeightMap m;
  m.nx = static_cast<int>(gx.size());
  m.ny = static_cast<int>(gy.size());
  if (m.nx < 2 || m.ny < 2) s.fail(key, file + ": expected a grid of at least 2 x 2 points (x, y), got " +
                                            std::to_string(m.nx) + " x " + std::to_string(m.ny));
  m.x0 = gx.front();
  m.y0 = gy.front();
  m.step_x = (gx.back() - gx.front()) / (m.nx - 1);
  m.step_y = (gy.back() - gy.front()) / (m.ny - 1);
  for (int axis = 0; axis < 2; ++axis) {
    const std::vector<double>& g = axis == 0 ? gx : gy;
    const double step = axis == 0 ? m.step_x : m.step_y;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (std::abs(g[i] - (g.front() + static_cast<double>(i) * step)) > 1e-6 * step)
        s.fail(key, file + ": the points' " + (axis == 0 ? "x" : "y") + " values are not evenly spaced (" +
                        std::to_string(g[i]) + " m is not on the step of " + std::to_string(step) +
                        " m): expected a regular grid");
  }
  m.heights.assign(static_cast<std::size_t>(m.nx) * m.ny, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const int i = static_cast<int>(std::lround((rows[n][0] - m.x0) / m.step_x));
    const int j = static_cast<int>(std::lround((rows[n][1] - m.y0) / m.step_y));
    double& z = m.heights[static_cast<std::size_t>(j) * m.nx + i];
    if (!std::isnan(z)) {
      std::ostringstream what;
      what << file << ": the node (" << rows[n][0] << ", " << rows[n][1] << ") is given twice: expected one point at "
           << "every node, once";
      s.fail(key, what.str());
    }
    z = rows[n][2];
  }
  for (std::size_t k = 0; k < m.heights.size(); ++k)
    if (std::isnan(m.heights[k])) {
      std::ostringstream what;
      what << file << ": " << rows.size() << " points for a grid of " << m.nx << " x " << m.ny << " nodes: the node ("
           << m.x0 + static_cast<double>(k % m.nx) * m.step_x << ", " << m.y0 + static_cast<double>(k / m.nx) * m.step_y
           << ") has none; expected one point at every node, once";
      s.fail(key, what.str());
    }
  return m;
}

}  // namespace

HeightMap read_height_map(const Section& s, const std::string& key, const std::string& case_path) {
  const std::filesystem::path path = std::filesystem::path(case_path).parent_path() / s.text(key);
  return lower(path.extension().string()) == ".asc" ? read_esri_grid(s, key, path)
                                                     : read_xyz_grid(s, key, case_path);
}

}  // namespace coralsph::case_file
