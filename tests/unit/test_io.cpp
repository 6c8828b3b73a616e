#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "coralsph/output/force_table.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;
namespace fs = std::filesystem;

TEST_CASE("HDF5 snapshot round trip keeps every field bitwise", "[io]") {
  SolverState s = make_solver(load_case(coralsph_test::source_path("cases/couette.yaml")));
  for (int i = 0; i < 30; ++i) REQUIRE_FALSE(advance_step(s, 1.0).failed);  // particles are reordered by now
  s.particles.energetic_reserves[3] = std::numeric_limits<double>::infinity();
  const fs::path dir = coralsph_test::fresh_dir("io");
  fs::create_directories(dir);
  const std::string path = (dir / "snap.h5").string();
  SnapshotInfo info;
  info.time = s.time;
  info.step = s.step;
  info.growth_step = 7;
  info.spacing = 5e-5;
  info.smoothing_length = 6.5e-5;
  info.last_dt = s.last_dt;
  info.case_yaml = "name: couette\n";
  info.version = "test";
  write_snapshot(path, s.particles, info);
  CHECK_FALSE(fs::exists(path + ".tmp"));
  SnapshotInfo back;
  const ParticleSet p = read_snapshot(path, back);
  CHECK(back.time == info.time);
  CHECK(back.step == info.step);
  CHECK(back.growth_step == 7);
  CHECK(back.case_yaml == info.case_yaml);
  CHECK(back.phase == "flow");
  const auto idx = index_by_id(s.particles);
  REQUIRE(p.size() == s.particles.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = idx[k];
    REQUIRE(p.id[k] == k);  // written in id order
    REQUIRE(p.position[k] == s.particles.position[i]);
    REQUIRE(p.velocity[k] == s.particles.velocity[i]);
    REQUIRE(p.density[k] == s.particles.density[i]);
    REQUIRE(p.pressure[k] == s.particles.pressure[i]);
    REQUIRE(p.kind[k] == s.particles.kind[i]);
    REQUIRE(p.velocity_previous[k] == s.particles.velocity_previous[i]);
    REQUIRE(p.density_previous[k] == s.particles.density_previous[i]);
    REQUIRE(p.energetic_reserves[k] == s.particles.energetic_reserves[i]);
  }
  fs::remove_all(dir);
}

TEST_CASE("first_field_difference compares every field bitwise and names the first that differs", "[io][helpers]") {
  ParticleSet a;
  a.push_back(Vec(0, 0), Vec(1, 2), 1000, 1, Kind::fluid);
  a.push_back(Vec(1, 0), Vec(0, 0), 1000, 1, Kind::live_coral);
  ParticleSet b = a;
  CHECK(coralsph_test::first_field_difference(a, b) == "");  // NaN (mean_food, local_speed, grid_position) equals NaN
  // Every field, the restart state and the last in the list included, is compared.
  std::size_t fields = 0;
  for_each_field([&](const FieldInfo& field, auto member) {
    ++fields;
    ParticleSet c = a;
    auto& value = (c.*member)[1];
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, Vec>) value[1] = std::isnan(value[1]) ? 0.0 : std::nextafter(value[1], 1.0);
    else if constexpr (std::is_same_v<T, Kind>) value = Kind::dead_coral;
    else if constexpr (std::is_same_v<T, std::uint64_t>) value += 7;
    else value = std::isnan(value) ? 0.0 : std::nextafter(value, 2.0 * value + 1.0);
    const std::string d = coralsph_test::first_field_difference(a, c);
    INFO(field.name << ": " << d);
    CHECK(d.rfind(std::string(field.name) + " differs at particle 1", 0) == 0);
  });
  CHECK(fields == 21);
  // -0.0 and 0.0 are different bits.
  b.pressure[0] = -0.0;
  CHECK(coralsph_test::first_field_difference(a, b).rfind("pressure differs", 0) == 0);
  // By id: the same particles in another order are the same set.
  ParticleSet swapped = a, scratch;
  permute(swapped, {1, 0}, scratch);
  CHECK(coralsph_test::first_field_difference(a, swapped, true) == "");
  CHECK(coralsph_test::first_field_difference(a, swapped) != "");
  b.push_back(Vec(2, 0), Vec(0, 0), 1000, 1, Kind::fluid);
  CHECK(coralsph_test::first_field_difference(a, b) == "particle counts differ: 2 and 3");
}

TEST_CASE("A failed snapshot write leaves the previous file intact", "[io]") {
  const fs::path dir = coralsph_test::fresh_dir("io2");
  fs::create_directories(dir);
  ParticleSet p;
  p.push_back(Vec(0, 0), Vec(1, 2), 1000, 1, Kind::fluid);
  SnapshotInfo info;
  const std::string good = (dir / "a.h5").string();
  write_snapshot(good, p, info);
  // A target inside a missing directory cannot be written: IoError, nothing left behind.
  CHECK_THROWS_AS(write_snapshot((dir / "missing" / "b.h5").string(), p, info), IoError);
  SnapshotInfo back;
  CHECK(read_snapshot(good, back).velocity[0] == Vec(1, 2));
  // Reading something that is not a snapshot is a clean error.
  std::ofstream((dir / "junk.h5").string()) << "not hdf5";
  CHECK_THROWS_AS(read_snapshot((dir / "junk.h5").string(), back), IoError);
  fs::remove_all(dir);
}

namespace {
// The value of attribute `name` in the first tag of `text` ("" if absent).
std::string tag_attribute(const std::string& text, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto at = text.find(key);
  if (at == std::string::npos || at > text.find('>')) return "";
  const auto from = at + key.size();
  return text.substr(from, text.find('"', from) - from);
}

// The pieces of text between `open` and the `close` after it, in order.
std::vector<std::string> blocks(const std::string& text, const std::string& open, const std::string& close) {
  std::vector<std::string> out;
  for (auto at = text.find(open); at != std::string::npos; at = text.find(open, at + 1))
    out.push_back(text.substr(at, text.find(close, at) + close.size() - at));
  return out;
}

// One DataItem of an XDMF entry: its element (Geometry, or the Attribute's name), the tag's attributes and "file:/dataset".
struct XdmfItem {
  std::string owner, dimensions, number_type, precision, file, dataset;
};
std::vector<XdmfItem> xdmf_items(const std::string& entry) {
  std::vector<XdmfItem> items;
  const auto read_item = [](const std::string& owner, const std::string& element) {
    XdmfItem item;
    item.owner = owner;
    const std::string tag = element.substr(element.find("<DataItem "));
    item.dimensions = tag_attribute(tag, "Dimensions");
    item.number_type = tag_attribute(tag, "NumberType");
    item.precision = tag_attribute(tag, "Precision");
    const auto from = tag.find('>') + 1, to = tag.find("</DataItem>");
    const std::string where = tag.substr(from, to - from);
    const auto colon = where.find(":/");
    item.file = where.substr(0, colon);
    item.dataset = colon == std::string::npos ? "" : where.substr(colon + 2);
    return item;
  };
  for (const std::string& g : blocks(entry, "<Geometry ", "</Geometry>")) items.push_back(read_item("Geometry", g));
  for (const std::string& a : blocks(entry, "<Attribute ", "</Attribute>"))
    items.push_back(read_item(tag_attribute(a, "Name"), a));
  return items;
}

// A dataset's dimensions as XDMF writes them ("N" or "N 2"), its XDMF number type and precision (bytes).
struct H5Shape {
  std::string dimensions, number_type, precision;
};
H5Shape dataset_shape(hid_t file, const std::string& name) {
  H5Shape s;
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) return s;
  const hid_t space = H5Dget_space(d), type = H5Dget_type(d);
  hsize_t dims[4] = {0, 0, 0, 0};
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  for (int k = 0; k < rank; ++k) s.dimensions += (k ? " " : "") + std::to_string(dims[k]);
  const std::size_t size = H5Tget_size(type);
  s.precision = std::to_string(size);
  if (H5Tget_class(type) == H5T_FLOAT) s.number_type = "Float";
  else if (H5Tget_class(type) == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_NONE) s.number_type = size == 1 ? "UChar" : "UInt";
  else s.number_type = "other";
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(d);
  return s;
}
}  // namespace

TEST_CASE("The XDMF index has an entry for every snapshot with its file, time, count and every field's shape",
          "[io][xdmf]") {
  // The open channel, stopped and restarted (the index is rebuilt from the
  // snapshots): particles enter and leave, so the count differs between entries.
  const fs::path dir = coralsph_test::fresh_dir("xdmf");
  REQUIRE(coralsph_test::run_quietly("tests/data/open_channel.yaml", dir,
                                     {{"time.end", "0.25"}, {"output.every", "0.125"}}) == exit_ok);
  REQUIRE(coralsph_test::run_quietly("tests/data/open_channel.yaml", dir,
                                     {{"time.end", "0.5"}, {"output.every", "0.125"}}, "latest") == exit_ok);
  const std::string xdmf = coralsph_test::file_text(dir / "open_channel.xdmf");
  const std::vector<std::string> entries = blocks(xdmf, "<Grid Name=\"t\"", "</Grid>");
  const std::vector<std::string> files = snapshot_files(dir.string());
  REQUIRE(files.size() == 5);  // t = 0, 0.125, ..., 0.5 s
  REQUIRE(entries.size() == files.size());
  // The fields an entry lists: every snapshot field but the restart state, the geometry first.
  std::vector<std::string> expected;
  for_each_field([&](const FieldInfo& field, auto) {
    if (field.flags & kGeometry) expected.insert(expected.begin(), "Geometry");
    else if (!(field.flags & kRestart)) expected.push_back(field.name);
  });
  std::set<std::string> counts;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const std::string& entry = entries[k];
    INFO("entry " << k << " of the index:\n" << entry);
    SnapshotInfo info;
    const ParticleSet p = read_snapshot(files[k], info);
    const std::string n = std::to_string(p.size());
    counts.insert(n);
    const std::string file = (fs::path("snapshots") / fs::path(files[k]).filename()).string();
    CHECK(std::stod(tag_attribute(entry.substr(entry.find("<Time ")), "Value")) == info.time);
    CHECK(tag_attribute(entry.substr(entry.find("<Topology ")), "NumberOfElements") == n);
    const std::vector<XdmfItem> items = xdmf_items(entry);
    std::vector<std::string> owners;
    const hid_t h5 = H5Fopen(files[k].c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(h5 >= 0);
    for (const XdmfItem& item : items) {
      INFO("the item of " << item.owner << ": " << item.file << ":/" << item.dataset);
      owners.push_back(item.owner);
      CHECK(item.file == file);
      CHECK(item.dataset == (item.owner == "Geometry" ? "position" : item.owner));
      const H5Shape shape = dataset_shape(h5, item.dataset);
      CHECK(item.dimensions == shape.dimensions);
      CHECK(item.number_type == shape.number_type);
      CHECK(item.precision == shape.precision);
      CHECK(item.dimensions.substr(0, item.dimensions.find(' ')) == n);
    }
    H5Fclose(h5);
    CHECK(owners == expected);
  }
  CHECK(counts.size() > 1);  // the particle count changed during the run
  fs::remove_all(dir);
}

namespace {
// Live coral and fluid, written to DIR/s.h5 (DIR made afresh under the temporary directory).
struct TwoParticles {
  fs::path dir;
  std::string path;
  ParticleSet p;
  explicit TwoParticles(const std::string& name) : dir(fs::temp_directory_path() / name), path((dir / "s.h5").string()) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    p.push_back(Vec(0, 0), Vec(1, 2), 1000, 1, Kind::live_coral);
    p.push_back(Vec(1, 0), Vec(0, 0), 1000, 1, Kind::fluid);
  }
  ~TwoParticles() { fs::remove_all(dir); }
};
}  // namespace

TEST_CASE("Every field is in a snapshot, and all but the restart state in the XDMF index", "[io]") {
  TwoParticles t("coralsph_test_fields");
  // push_back's values: the arguments, id = index, the previous step = the given state, the fills.
  CHECK(t.p.id[1] == 1);
  CHECK(t.p.velocity_previous[0] == Vec(1, 2));
  CHECK(t.p.density_previous[0] == 1000);
  CHECK(t.p.pressure[0] == 0.0);
  CHECK(t.p.speed_sum[0] == 0.0);
  CHECK(std::isnan(t.p.local_speed[0]));
  CHECK(t.p.food[0] == 1.0);  // the far field: food off leaves it there
  CHECK(std::isnan(t.p.mean_food[0]));
  CHECK(t.p.food_sum[0] == 0.0);
  CHECK(t.p.food_captured[0] == 0.0);
  CHECK(t.p.background_acceleration[0] == Vec::Zero());
  CHECK(t.p.density_rate[0] == 0.0);
  write_snapshot(t.path, t.p, SnapshotInfo{});
  write_xdmf((t.dir / "run.xdmf").string(), {{"s.h5", 0.0, 2}});
  std::ifstream in((t.dir / "run.xdmf").string());
  std::stringstream read;
  read << in.rdbuf();
  const std::string xdmf = read.str();
  const hid_t f = H5Fopen(t.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  std::size_t fields = 0;
  for_each_field([&](const FieldInfo& field, auto) {
    ++fields;
    CHECK(H5Lexists(f, field.name, H5P_DEFAULT) > 0);
    CHECK((xdmf.find(std::string("s.h5:/") + field.name + "<") != std::string::npos) == !(field.flags & kRestart));
  });
  H5Fclose(f);
  CHECK(fields == 21);
  CHECK(xdmf.find("<Attribute Name=\"kind\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                  "     <DataItem Dimensions=\"2\" NumberType=\"UChar\" Precision=\"1\" Format=\"HDF\">s.h5:/kind<") !=
        std::string::npos);
  CHECK(xdmf.find("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                  "     <DataItem Dimensions=\"2 2\" NumberType=\"Float\" Precision=\"8\"") != std::string::npos);
  CHECK(xdmf.find("NumberType=\"UInt\" Precision=\"8\" Format=\"HDF\">s.h5:/id<") != std::string::npos);
}

TEST_CASE("A snapshot of an older version without local_speed reads it as NaN, and other fields are required", "[io]") {
  TwoParticles t("coralsph_test_local_speed");
  t.p.local_speed[0] = 0.25;
  write_snapshot(t.path, t.p, SnapshotInfo{});
  auto remove = [&](const char* name) {
    const hid_t f = H5Fopen(t.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    REQUIRE(H5Ldelete(f, name, H5P_DEFAULT) >= 0);
    H5Fclose(f);
  };
  SnapshotInfo back;
  CHECK(read_snapshot(t.path, back).local_speed[0] == 0.25);
  remove("local_speed");
  const ParticleSet q = read_snapshot(t.path, back);
  REQUIRE(q.local_speed.size() == 2);
  CHECK(std::isnan(q.local_speed[0]));
  CHECK(std::isnan(q.local_speed[1]));
  CHECK(q.kind[0] == Kind::live_coral);
  remove("speed_sum");
  CHECK_THROWS_WITH(read_snapshot(t.path, back), Catch::Contains("snapshot has no dataset 'speed_sum'"));
}

TEST_CASE("A table row is due once per interval, for intervals short or far longer than the run", "[io][tables]") {
  using coralsph::table_row_due;
  // Steps of 1e-3 s from t = 0: rows at t = 0, 0.01, 0.02, ... fall in the
  // steps that start at or just before them.
  int rows = 0;
  for (int k = 0; k < 100; ++k) rows += table_row_due(k * 1e-3, (k + 1) * 1e-3, 0.01) ? 1 : 0;
  CHECK(rows == 10);
  // A start a few ulps past a multiple counts as at it.
  CHECK(table_row_due(std::nextafter(0.25, 1.0), 0.251, 0.01));
  CHECK_FALSE(table_row_due(0.2501, 0.2511, 0.01));
  // An interval far longer than the run: the row at t = 0 and no other.
  CHECK(table_row_due(0.0, 1e-3, 1e10));
  int late = 0;
  for (int k = 1; k < 1000; ++k) late += table_row_due(k * 1e-3, (k + 1) * 1e-3, 1e10) ? 1 : 0;
  CHECK(late == 0);
}
