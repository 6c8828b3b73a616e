// The case's `dimensions` (2 or 3) against this build's kDimension, and the
// features that a 3D case does not hold yet, each refused naming its key
// (docs/input_output.md, "Three dimensions").
#include <fstream>
#include <sstream>

#include "case_reader.hpp"

namespace coralsph {

namespace case_file {

void check_dimensions(const Section& root, CaseConfig& c) {
  c.dimensions = root.integer("dimensions");
  if (c.dimensions == kDimension) return;
  const std::string given = root.given("dimensions") ? "dimensions: " + std::to_string(c.dimensions)
                                                     : "dimensions: 2, the default";
  const std::string what =
      kDimension == 3 ? "the case is 2D (" + given + ") and this is coralsph-3d, the 3D program: run it with coralsph"
                      : "the case is 3D (" + given + ") and this is the 2D program: run it with coralsph, which runs "
                        "coralsph-3d for it";
  if (root.given("dimensions")) root.fail("dimensions", what);
  root.fail_in_section("dimensions", what);
}

void validate_dimension_features(const Section& root, const CaseConfig& c) {
  if (kDimension == 2) return;
  if (c.force_reference_speed > 0.0 || c.force_reference_length > 0.0)
    root.section("output").fail(c.force_reference_speed > 0.0 ? "force_reference_speed" : "force_reference_length",
                                "the coefficients c_D and c_L (per metre of depth) are 2D only; a 3D forces.csv "
                                "holds the force Fx, Fy, Fz in N");
}

}  // namespace case_file

int declared_dimensions(const std::string& path, const std::vector<Override>& overrides) {
  try {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    YAML::Node root = case_file::load_yaml(s.str(), path);
    for (const Override& o : overrides)
      if (o.path == "dimensions") root["dimensions"] = YAML::Load(o.value);
    const YAML::Node d = root["dimensions"];
    if (!d) return 2;
    const int n = d.as<int>();
    return n == 2 || n == 3 ? n : kDimension;
  } catch (const std::exception&) {
    return kDimension;
  }
}

}  // namespace coralsph
