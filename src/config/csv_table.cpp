// The CSV tables that a case names (a seabed's x, z; an inflow table's y, u;
// a 3D seabed's x, y, z): a header line, then one row of decimal numbers a line.
// Anything else is refused with the table's file, line and column, so that a
// typo cannot shift, drop or reinterpret a point.
#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "case_reader.hpp"

namespace coralsph::case_file {

namespace {

// A decimal number: [+-]digits[.digits][(e|E)[+-]digits], at least one digit
// before the exponent. No hex floats, nan, inf or trailing characters: strtod
// alone would take "0x1p3" and "inf", and a stream would stop at "0.0m".
bool decimal_number(const std::string& s) {
  std::size_t i = 0, n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == n;
}

bool blank(char ch) { return ch == ' ' || ch == '\t'; }

// One comma-separated field, its blanks around it trimmed, and its 1-based column.
struct Field {
  std::string text;
  std::size_t column;
};

std::vector<Field> split_fields(const std::string& line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::size_t a = start, b = end;
    while (a < b && blank(line[a])) ++a;
    while (b > a && blank(line[b - 1])) --b;
    fields.push_back({line.substr(a, b - a), a + 1});
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace

std::string case_file_bytes(const Section& s, const std::string& key, const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) s.fail(key, "cannot open " + path.string());
  if (!S_ISREG(st.st_mode)) s.fail(key, path.string() + ": expected a regular file (not a device, pipe or folder)");
  if (static_cast<unsigned long long>(st.st_size) > kTableMaxBytes)
    s.fail(key, path.string() + ": " + std::to_string(st.st_size) + " bytes, above the limit of " +
                    std::to_string(kTableMaxBytes) + " bytes for a table");
  std::ifstream in(path, std::ios::binary);
  if (!in) s.fail(key, "cannot open " + path.string());
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.gcount() != static_cast<std::streamsize>(text.size())) s.fail(key, "cannot read " + path.string());
  return text;
}

std::vector<std::vector<double>> read_number_table(const Section& s, const std::string& key,
                                                   const std::string& case_path, const std::string& columns,
                                                   std::size_t count, bool increasing) {
  const std::filesystem::path path = std::filesystem::path(case_path).parent_path() / s.text(key);
  const std::string text = case_file_bytes(s, key, path);
  auto refuse = [&](std::size_t line, std::size_t column, const std::string& what) {
    s.fail(key, path.string() + ":" + std::to_string(line) + (column ? ":" + std::to_string(column) : "") + ": " +
                    what);
  };
  const std::string how_many = count == 2 ? "two" : count == 3 ? "three" : std::to_string(count);
  std::vector<std::vector<double>> rows;
  bool header = false;
  std::size_t n = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<Field> fields = split_fields(line);
    if (fields.size() != count)
      refuse(n, fields.size() > count ? fields[count].column : 0,
             "expected " + how_many + " comma-separated columns " + columns + ", got " + std::to_string(fields.size()));
    if (!header) {
      // The header names the columns; a number there is a first row without a header.
      for (const Field& f : fields)
        if (f.text.empty() || decimal_number(f.text))
          refuse(n, f.column, "expected a header line naming the columns " + columns + " before the first row");
      header = true;
      continue;
    }
    std::vector<double> row(count);
    for (std::size_t d = 0; d < count; ++d) {
      const Field& f = fields[d];
      if (!decimal_number(f.text))
        refuse(n, f.column, "expected " + how_many + " numbers " + columns + ": '" + f.text + "' is not a decimal number");
      errno = 0;
      row[d] = std::strtod(f.text.c_str(), nullptr);
      if (errno == ERANGE || !std::isfinite(row[d])) refuse(n, f.column, "the number '" + f.text + "' is out of range");
    }
    if (increasing && !rows.empty() && !(row[0] > rows.back()[0]))
      refuse(n, 0, "expected the first column increasing");
    if (rows.size() == kTableMaxRows)
      refuse(n, 0, "more than " + std::to_string(kTableMaxRows) + " rows, the limit for a table");
    rows.push_back(std::move(row));
  }
  if (!header) s.fail(key, path.string() + ": empty; expected a header line and at least two rows of " + columns);
  if (rows.size() < 2) s.fail(key, path.string() + ": expected at least two rows of " + columns);
  return rows;
}

std::vector<PlaneVec> read_pair_table(const Section& s, const std::string& key, const std::string& case_path,
                                      const std::string& columns, bool increasing) {
  std::vector<PlaneVec> out;
  for (const std::vector<double>& row : read_number_table(s, key, case_path, columns, 2, increasing))
    out.emplace_back(row[0], row[1]);
  return out;
}

}  // namespace coralsph::case_file
