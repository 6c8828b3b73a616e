// The case reader's helpers, the --set overrides and the YAML loading
// (case_reader.hpp).
#include "case_reader.hpp"

#include <algorithm>

namespace coralsph {

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError("--set " + text + ": expected KEY=VALUE, for example time.end=0.2");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace case_file {

const KeySpec* find_spec(const std::string& path) {
  for (const KeySpec& k : case_schema())
    if (path == k.path) return &k;
  return nullptr;
}

const KeySpec& spec_of(const std::string& spec_path) {
  const KeySpec* k = find_spec(spec_path);
  if (k == nullptr) throw std::logic_error("key not in schema: " + spec_path);
  return *k;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// The node for key under parent, or an undefined node.
YAML::Node child(const YAML::Node& parent, const std::string& key) {
  if (!parent || !parent.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : parent)
    if (kv.first.Scalar() == key) return kv.second;
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string show(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string range_text(const KeySpec& k) {
  std::ostringstream s;
  const bool has_min = !std::isinf(k.min), has_max = !std::isinf(k.max);
  if (has_min && has_max) s << "in " << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
  else if (has_min) s << (k.min_open ? "> " : ">= ") << k.min;
  else if (has_max) s << "<= " << k.max;
  if (k.unit[0]) s << " (" << k.unit << ")";
  return s.str();
}

std::string null_message(const KeySpec& k) {
  if (k.default_text == nullptr) return std::string("a value is required (") + k.description + ")";
  if (k.default_text[0] == 0) return "a value is required; omit the key to leave it out (see `coralsph keys`)";
  return std::string("a value is required; omit the key for the default ") + k.default_text;
}

void CaseReader::check_duplicate_keys(const YAML::Node& node, const std::string& shown_path) const {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_duplicate_keys(node[i], join(shown_path, std::to_string(i)));
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Node>> seen;  // a mapping's keys are few: a linear search
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : show(kv.first);
    for (const auto& [name, first] : seen)
      if (name == key) {
        const int line = first.Mark().line;
        fail(kv.first, join(shown_path, key),
             "the key appears twice" + (line >= 0 ? " (first at line " + std::to_string(line + 1) + ")" : std::string()) +
                 "; expected each key once in a section");
      }
    seen.emplace_back(key, kv.first);
    check_duplicate_keys(kv.second, join(shown_path, key));
  }
}

// " (expected one of: a, b)": the keys the schema knows beside spec.
std::string suggestion(const std::string& spec) {
  const auto dot = spec.rfind('.');
  const std::string parent = dot == std::string::npos ? "" : spec.substr(0, dot);
  std::string known;
  for (const KeySpec& k : case_schema()) {
    std::string p = k.path;
    const auto d = p.rfind('.');
    const std::string kp = d == std::string::npos ? "" : p.substr(0, d);
    if (kp == parent) known += (known.empty() ? "" : ", ") + p.substr(d == std::string::npos ? 0 : d + 1);
  }
  return known.empty() ? "" : " (expected one of: " + known + ")";
}

void apply_override(YAML::Node& root, const Override& o, const std::string& file) {
  std::vector<std::string> parts;
  std::stringstream ss(o.path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  std::string spec_path;
  for (const std::string& p : parts) {
    if (is_index(p)) spec_path += "[]";
    else spec_path += (spec_path.empty() ? "" : ".") + p;
  }
  // A whole list item (geometry.walls.0={...}) is the list's item, read like the file's.
  const bool whole_item = !parts.empty() && is_index(parts.back()) && find_spec(spec_path) == nullptr &&
                          find_spec(spec_path.substr(0, spec_path.size() - 2)) != nullptr &&
                          (find_spec(spec_path.substr(0, spec_path.size() - 2))->type == KeyType::section ||
                           (find_spec(spec_path.substr(0, spec_path.size() - 2))->type == KeyType::vector_list ||
                            find_spec(spec_path.substr(0, spec_path.size() - 2))->type == KeyType::number_list));
  if (parts.empty() || (find_spec(spec_path) == nullptr && !whole_item))
    throw CaseError(file + ": --set " + o.path + ": unknown key (see `coralsph keys` for the case keys)");
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw CaseError(file + ": --set " + o.path + ": value '" + o.value + "' is not valid YAML: " + e.msg);
  }
  // Navigate, creating maps on the way; yaml-cpp nodes are handles, so assignments stick.
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    if (is_index(parts[i])) {
      const std::size_t idx = std::stoul(parts[i]);
      if (!node.IsSequence() || idx >= node.size())
        throw CaseError(file + ": --set " + o.path + ": list index " + parts[i] + " does not exist");
      if (last) node[idx] = value;
      else node.reset(node[idx]);
    } else {
      if (node.IsNull() || !node.IsDefined()) node = YAML::Node(YAML::NodeType::Map);
      if (!node.IsMap()) throw CaseError(file + ": --set " + o.path + ": " + parts[i] + " is not inside a section");
      if (last) node[parts[i]] = value;
      else {
        if (!node[parts[i]] || node[parts[i]].IsNull()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = node[parts[i]];
        node.reset(next);
      }
    }
  }
}


// The case text as YAML: parsed, not empty, a map.
YAML::Node load_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw CaseError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw CaseError(file + ": malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw CaseError(file + ": the case file is empty (expected a YAML map of case keys)");
  if (!root.IsMap()) throw CaseError(file + ": expected a YAML map of case keys at the top level");
  return root;
}

}  // namespace case_file
}  // namespace coralsph
