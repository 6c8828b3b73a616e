#pragma once
// The case reader, private to config/: CaseReader for the file (typed,
// range-checked values; errors that name the file, the line and the key),
// Section for one map of it at its dotted path, and the steps of parse_case
// (overrides, reading, validation) that the config's files share.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "coralsph/config/case_config.hpp"

namespace coralsph::case_file {

const KeySpec* find_spec(const std::string& path);
// The schema row of a dotted schema path; std::logic_error when there is none.
const KeySpec& spec_of(const std::string& spec_path);
std::string join(const std::string& path, const std::string& key);
// The node for key under parent, or an undefined node.
YAML::Node child(const YAML::Node& parent, const std::string& key);
// A node as the messages quote it.
std::string show(const YAML::Node& n);
std::string range_text(const KeySpec& k);
// Why a key given without a value is refused, and what leaving it out means.
std::string null_message(const KeySpec& k);
// " (expected one of: a, b)": the keys the schema knows beside spec.
std::string suggestion(const std::string& spec);

// One key's value as found in the case, or its schema default.
struct Value {
  YAML::Node node;     // undefined: an optional key without a default, left out
  std::string shown;   // the path in messages: geometry.walls.1.layers
  const KeySpec& spec;
};

// The case file being read: turns values into typed, range-checked ones, and
// every error names the file, the line and the key (or that --set gave it).
class CaseReader {
 public:
  CaseReader(std::string file, std::vector<std::string> overridden)
      : file_(std::move(file)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    std::ostringstream s;
    s << file_;
    if (from_override(key)) s << ": " << key << " (from --set): " << what;
    else {
      if (node && node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
      s << ": " << key << ": " << what;
    }
    throw CaseError(s.str());
  }

  // Refuses keys that the schema does not know (typos must not be ignored).
  void check_known_keys(const YAML::Node& node, const std::string& spec_path, const std::string& shown_path) const {
    if (!node.IsMap()) return;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string spec = join(spec_path, key), shown = join(shown_path, key);
      const KeySpec* k = find_spec(spec);
      if (k == nullptr) fail(kv.first, shown, "unknown key" + suggestion(spec));
      // `key: ~` or `key:` with nothing after it would silently mean the default.
      if (kv.second.IsNull()) fail(kv.first, shown, null_message(*k));
      if (k->type != KeyType::section) continue;
      if (kv.second.IsSequence()) {
        for (std::size_t i = 0; i < kv.second.size(); ++i)
          check_known_keys(kv.second[i], spec + "[]", shown + "." + std::to_string(i));
      } else {
        check_known_keys(kv.second, spec, shown);
      }
    }
  }

  // Refuses a key that appears twice in one mapping (yaml-cpp keeps both,
  // and the first would win without a word), in every mapping under node.
  void check_duplicate_keys(const YAML::Node& node, const std::string& shown_path) const;

  // Optional numbers give NaN when left out.
  double number(const Value& v) const {
    if (!v.node) return std::numeric_limits<double>::quiet_NaN();
    return to_number(v.node, v.shown, v.spec);
  }

  int integer(const Value& v) const {
    const double x = to_number(v.node, v.shown, v.spec);
    if (x != std::floor(x))
      fail(v.node, v.shown, "expected an integer " + range_text(v.spec) + ", got " + show(v.node));
    return static_cast<int>(x);
  }

  bool boolean(const Value& v) const { return to_bool(v.node, v.shown); }

  // A string, or one of a choice's options.
  std::string text(const Value& v) const {
    const YAML::Node& n = v.node;
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, v.shown, "expected a non-empty string, got " + show(n));
    if (v.spec.type == KeyType::choice) {
      const std::string choices = v.spec.choices;
      std::stringstream ss(choices);
      std::string c;
      while (std::getline(ss, c, '|'))
        if (c == n.Scalar()) return c;
      fail(n, v.shown, "expected one of " + choices + ", got " + show(n));
    }
    return n.Scalar();
  }

  // A point or vector of the case's space: kDimension finite numbers.
  Vec vector(const Value& v) const { return numbers<kDimension>(v.node, v.shown, v.spec, true); }
  // Two numbers in any dimension (a range [min, max]).
  PlaneVec pair(const Value& v) const { return numbers<2>(v.node, v.shown, v.spec, true); }

  std::vector<Vec> vector_list(const Value& v) const {
    const YAML::Node& n = v.node;
    if (!n.IsSequence())
      fail(n, v.shown, std::string("expected a list of ") + (kDimension == 2 ? "pairs [[x, y], ...]" : "vectors [[x, y, z], ...]") +
                           " in " + v.spec.unit + ", got " + show(n));
    std::vector<Vec> out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(numbers<kDimension>(n[i], v.shown + "." + std::to_string(i), v.spec, false));
    return out;
  }

  // A non-empty list of numbers, each within the key's range.
  std::vector<double> number_list(const Value& v) const {
    const YAML::Node& n = v.node;
    const std::string unit = v.spec.unit[0] ? std::string(" in ") + v.spec.unit : "";
    if (!n.IsSequence() || n.size() == 0)
      fail(n, v.shown, "expected a non-empty list of numbers " + range_text(v.spec) + unit + ", got " + show(n));
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(to_number(n[i], v.shown + "." + std::to_string(i), v.spec));
    return out;
  }

  std::array<bool, kDimension> bools(const Value& v) const {
    const YAML::Node& n = v.node;
    if (!n.IsSequence() || n.size() != kDimension)
      fail(n, v.shown, std::string(kDimension == 2 ? "expected a pair [true|false, true|false]"
                                                   : "expected three [true|false, true|false, true|false]") +
                           ", got " + show(n) + dimension_hint(n));
    std::array<bool, kDimension> out{};
    for (int d = 0; d < kDimension; ++d) out[d] = to_bool(n[d], v.shown);
    return out;
  }

 private:
  // True when key (or a section or list above it) was set on the command line.
  bool from_override(const std::string& key) const {
    for (const std::string& o : overridden_)
      if (key == o || key.rfind(o + ".", 0) == 0) return true;
    return false;
  }

  double to_number(const YAML::Node& n, const std::string& shown, const KeySpec& k) const {
    const std::string expected = "expected a number " + range_text(k) + ", got ";
    if (!n.IsScalar()) fail(n, shown, expected + show(n));
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, shown, expected + show(n));
    }
    if (std::isnan(v)) fail(n, shown, expected + "NaN");
    if (std::isinf(v) && !k.allow_infinity)
      fail(n, shown, "expected a finite number " + range_text(k) + ", got " + show(n));
    const bool low = k.min_open ? !(v > k.min) : !(v >= k.min);
    if (low || v > k.max) fail(n, shown, expected + show(n));
    return v;
  }

  bool to_bool(const YAML::Node& n, const std::string& shown) const {
    if (n.IsScalar()) {
      const std::string s = n.Scalar();
      if (s == "true" || s == "True" || s == "yes") return true;
      if (s == "false" || s == "False" || s == "no") return false;
    }
    fail(n, shown, "expected true or false, got " + show(n));
  }

  // D numbers (finite where `finite`; a list item's message names no unit).
  template <int D>
  Eigen::Matrix<double, D, 1> numbers(const YAML::Node& n, const std::string& shown, const KeySpec& k,
                                      bool finite) const {
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(D)) {
      const char* what = D == 2 ? "a pair [x, y]" : "a vector [x, y, z]";
      if (k.type == KeyType::pair) what = "a pair [min, max]";
      const bool unit = finite && k.unit[0];
      fail(n, shown, std::string("expected ") + what + (unit ? std::string(" in ") + k.unit : "") + ", got " +
                         show(n) + (k.type == KeyType::pair ? "" : dimension_hint(n)));
    }
    Eigen::Matrix<double, D, 1> x;
    for (int d = 0; d < D; ++d) x[d] = to_number(n[d], shown, k);
    for (int d = 0; d < D && finite; ++d)
      if (std::isinf(x[d])) fail(n, shown, "expected finite numbers, got " + show(n));
    return x;
  }

  // Why a vector of the other dimension's length is refused.
  static std::string dimension_hint(const YAML::Node& n) {
    if (!n.IsSequence()) return "";
    if (kDimension == 2 && n.size() == 3) return " (three numbers are a 3D case's: it declares dimensions: 3)";
    if (kDimension == 3 && n.size() == 2) return " (this case declares dimensions: 3: its vectors take three numbers)";
    return "";
  }

  std::string file_;
  std::vector<std::string> overridden_;
};

// A choice's options and what each one means.
template <class E>
using Options = std::initializer_list<std::pair<const char*, E>>;

// One map of the case at its dotted path. Its keys are read by name alone:
// the path in messages ("geometry.walls.1.layers") and the schema's
// ("geometry.walls[].layers") both follow from the section's own.
class Section {
 public:
  Section(const CaseReader& reader, YAML::Node node, std::string shown, std::string spec)
      : reader_(&reader), node_(std::move(node)), shown_(std::move(shown)), spec_(std::move(spec)) {}

  std::string path(const std::string& key) const { return join(shown_, key); }
  YAML::Node at(const std::string& key) const { return child(node_, key); }
  // The key is there (has: even with an empty value; given: with a value).
  bool has(const std::string& key) const { return static_cast<bool>(at(key)); }
  bool given(const std::string& key) const {
    const YAML::Node n = at(key);
    return n && !n.IsNull();
  }

  double number(const std::string& key) const { return reader_->number(value(key)); }  // NaN: optional, left out
  int integer(const std::string& key) const { return reader_->integer(value(key)); }
  bool boolean(const std::string& key) const { return reader_->boolean(value(key)); }
  std::string text(const std::string& key) const { return reader_->text(value(key)); }
  Vec vector(const std::string& key) const { return reader_->vector(value(key)); }
  PlaneVec pair(const std::string& key) const { return reader_->pair(value(key)); }
  std::vector<Vec> vector_list(const std::string& key) const { return reader_->vector_list(value(key)); }
  std::vector<double> number_list(const std::string& key) const { return reader_->number_list(value(key)); }
  std::array<bool, kDimension> bools(const std::string& key) const { return reader_->bools(value(key)); }
  template <class E>
  E choice(const std::string& key, Options<E> options) const {
    const std::string name = text(key);
    for (const auto& o : options)
      if (name == o.first) return o.second;
    throw std::logic_error("choice without a meaning: " + path(key) + " = " + name);
  }

  // A section (map), empty when left out and optional.
  Section section(const std::string& key) const {
    if (left_out(key, "section")) return Section(*reader_, YAML::Node(YAML::NodeType::Map), path(key), spec_path(key));
    const YAML::Node n = at(key);
    if (!n.IsMap()) fail(key, "expected a section of keys, got " + show(n));
    return Section(*reader_, n, path(key), spec_path(key));
  }

  // A list of sections, empty when left out and optional.
  std::vector<Section> list(const std::string& key) const {
    std::vector<Section> items;
    if (left_out(key, "list")) return items;
    const YAML::Node n = at(key);
    if (!n.IsSequence()) fail(key, "expected a list, got " + show(n));
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string shown = path(key) + "." + std::to_string(i);
      if (!n[i].IsMap()) reader_->fail(n[i], shown, "expected a section of keys, got " + show(n[i]));
      items.emplace_back(*reader_, n[i], shown, spec_path(key) + "[]");
    }
    return items;
  }

  // Refuses a key, at its line.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    reader_->fail(at(key), path(key), what);
  }
  // Refuses a key, at the section's line (the key may be left out).
  [[noreturn]] void fail_in_section(const std::string& key, const std::string& what) const {
    reader_->fail(node_, path(key), what);
  }
  // Refuses the section (a list item) as a whole.
  [[noreturn]] void fail_here(const std::string& what) const { reader_->fail(node_, shown_, what); }
  const CaseReader& reader() const { return *reader_; }

 private:
  std::string spec_path(const std::string& key) const { return join(spec_, key); }

  // True when the key is left out (or empty) and optional; refuses it when required.
  bool left_out(const std::string& key, const char* what) const {
    if (given(key)) return false;
    const KeySpec& k = spec_of(spec_path(key));
    if (k.default_text == nullptr)
      fail_in_section(key, std::string("missing required ") + what + " (" + k.description + ")");
    return true;
  }

  // The key's node with its schema default applied.
  Value value(const std::string& key) const {
    const KeySpec& k = spec_of(spec_path(key));
    if (!left_out(key, "key")) return {at(key), path(key), k};
    if (k.default_text[0] == 0) return {YAML::Node(YAML::NodeType::Undefined), path(key), k};
    return {YAML::Load(k.default_text), path(key), k};
  }

  const CaseReader* reader_;
  YAML::Node node_;
  std::string shown_, spec_;
};

// The case text as YAML: parsed, not empty, a map.
YAML::Node load_yaml(const std::string& text, const std::string& file);
// Sets the value that a --set names, creating the sections on its way.
void apply_override(YAML::Node& root, const Override& o, const std::string& file);

// p within the box lo-hi, to round-off (a Vec, or a PlaneVec of the vertical plane).
template <class V>
bool inside(const V& p, const V& lo, const V& hi) {
  const double tol = 1e-12 * std::max(1.0, (hi - lo).norm());
  for (int d = 0; d < V::RowsAtCompileTime; ++d)
    if (!(p[d] >= lo[d] - tol && p[d] <= hi[d] + tol)) return false;
  return true;
}
// "[x, y]" ("[x, y, z]" for a 3D Vec).
template <class V>
std::string pair(const V& v) {
  std::ostringstream s;
  s << "[";
  for (int d = 0; d < V::RowsAtCompileTime; ++d) s << (d ? ", " : "") << v[d];
  s << "]";
  return s.str();
}

// The wall sides by name (validate_wall names the side back).
// (front and back only in 3D: the schema's choices of 2D leave them out).
inline const Options<WallSide> kWallSides = {{"below", WallSide::below}, {"above", WallSide::above},
                                             {"left", WallSide::left},   {"right", WallSide::right},
                                             {"front", WallSide::front}, {"back", WallSide::back}};

template <class E>
const char* option_name(Options<E> options, E value) {
  for (const auto& o : options)
    if (o.second == value) return o.first;
  return "";
}

// The limits of a CSV table (a seabed, an inflow table): far above any
// bathymetry profile or inflow table, below what would exhaust the memory.
constexpr unsigned long long kTableMaxBytes = 64ull << 20;
constexpr std::size_t kTableMaxRows = 1000000;

// The bytes of a file a case names under `key` (a table, a surface), or a
// refusal naming the key: not a regular file (a device, a pipe, a folder
// would be read forever or not at all), or above kTableMaxBytes.
std::string case_file_bytes(const Section& s, const std::string& key, const std::filesystem::path& path);

// A closed triangulated surface from an STL file (binary or ASCII, in m),
// relative to the case file: three corners a triangle. Refused, naming the
// key: unreadable, not closed (an edge not shared by exactly two
// triangles), or of no volume (stl_surface.cpp).
std::vector<Vec> read_stl_surface(const Section& s, const std::string& key, const std::string& case_path);

// The rows of a two-column CSV with a header line (an inflow table's y, u; a
// seabed's x, z), read from `key`'s file, relative to the case file; with
// increasing, the first column must increase (csv_table.cpp).
std::vector<PlaneVec> read_pair_table(const Section& s, const std::string& key, const std::string& case_path,
                                 const std::string& columns, bool increasing);
// The same for `count` columns (a 3D seabed's x, y, z).
std::vector<std::vector<double>> read_number_table(const Section& s, const std::string& key,
                                                   const std::string& case_path, const std::string& columns,
                                                   std::size_t count, bool increasing);

// A 3D seabed's height map from `key`'s file (height_map.cpp): an ESRI ASCII
// grid (.asc: ncols, nrows, xllcorner or xllcenter, yllcorner or yllcenter,
// cellsize, NODATA_value, then nrows rows of heights from the north, the
// largest y) or a CSV of x, y, z on a regular grid, in any order. Refused,
// naming the key and the line: a node missing, twice or without a height.
HeightMap read_height_map(const Section& s, const std::string& key, const std::string& case_path);

// The most time steps a case may need: beyond any machine (four months at
// 10^5 steps/s, a case of a few particles), so that above it a key has
// driven the time step down by orders of magnitude (a diffusivity of
// 1e30 m^2/s), while a fine spacing within the per-axis limit stays below it
// and is left to the memory estimate.
constexpr double kMaxSteps = 1e12;

// The case's `dimensions` into c, refused unless this build's (dimensions.cpp).
void check_dimensions(const Section& root, CaseConfig& c);
// Every key of the case into c, one function a section (read_sections.cpp).
void read_case(const Section& root, CaseConfig& c);
// The checks that relate keys to one another, once every key is read (validation.cpp).
void validate(const Section& root, const CaseConfig& c);
// The case's `dimensions` against this build's, and what a 3D case does not
// hold yet (dimensions.cpp).
void validate_dimension_features(const Section& root, const CaseConfig& c);
// The geometry against itself and the domain (validate_geometry.cpp), and the
// open boundaries against the rest.
void validate_geometry(const Section& geometry, const CaseConfig& c);
void validate_open_boundaries(const Section& root, const CaseConfig& c);
// b above a on every axis.
bool all_above(const Vec& b, const Vec& a);
// The domain as text, "[x0, y0]-[x1, y1]" (for the errors).
std::string domain_text(const CaseConfig& c);
// The step count that the time step and the run's length give (step_limits.cpp).
void validate_step_count(const Section& root, const CaseConfig& c);
// The output and check intervals against the run (step_limits.cpp).
void validate_intervals(const Section& root, const CaseConfig& c);

}  // namespace coralsph::case_file
