#include "engine/config/config_node.h"

#include <cmath>
#include <sstream>

#include "engine/config/input_file.h"
#include "engine/core/errors.h"

namespace quadsim {
namespace {

int markLine(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string hexByte(unsigned char b) {
  static const char* kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[b >> 4] + kDigits[b & 15];
}

}  // namespace

// No overlong forms, no surrogates, nothing above U+10FFFF.
size_t firstInvalidUtf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // allowed range of the second byte
    if (b < 0x80) {
      len = 1;
    } else if (b >= 0xc2 && b <= 0xdf) {
      len = 2;
    } else if (b >= 0xe0 && b <= 0xef) {
      len = 3;
      if (b == 0xe0) lo = 0xa0;  // overlong
      if (b == 0xed) hi = 0x9f;  // surrogates
    } else if (b >= 0xf0 && b <= 0xf4) {
      len = 4;
      if (b == 0xf0) lo = 0x90;  // overlong
      if (b == 0xf4) hi = 0x8f;  // above U+10FFFF
    } else {
      return i;
    }
    if (i + len > s.size()) return i;
    for (size_t k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if (c < (k == 1 ? lo : 0x80) || c > (k == 1 ? hi : 0xbf)) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

namespace {

// Deepest nesting a --set value may have (the scenario format nests four levels).
constexpr int kMaxSetDepth = 32;

// A copy of `node` whose parts carry no source mark: values set with --set must not
// claim a line of the scenario file. An alias to an enclosing node (`&a [*a]`) makes the
// value a cycle: the depth bound refuses it instead of recursing until the stack overflows.
YAML::Node unmarkedCopy(const YAML::Node& node, const std::string& path, int depth = 0) {
  if (depth > kMaxSetDepth)
    throw InputError("--set", 0, path,
                     "value nests deeper than " + std::to_string(kMaxSetDepth) + " levels (an alias to itself?)");
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& item : node) out.push_back(unmarkedCopy(item, path, depth + 1));
      return out;
    }
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : node) out[kv.first.Scalar()] = unmarkedCopy(kv.second, path, depth + 1);
      return out;
    }
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file,
                       std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(key_path)) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  node_.reset(other.node_);
  file_ = other.file_;
  path_ = other.path_;
  fallback_line_ = other.fallback_line_;
  return *this;
}

ConfigNode ConfigNode::loadFile(const std::string& path) {
  return parse(readInputFile(path, kMaxYamlFileBytes, "YAML file"), path);
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& file) {
  try {
    YAML::Node root = YAML::Load(text);
    ConfigNode out(root, std::make_shared<const std::string>(file), "");
    out.fallback_line_ = 1;
    return out;
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                     "YAML syntax error: " + e.msg);
  }
}

int ConfigNode::line() const {
  const int own = markLine(node_);
  return own > 0 ? own : fallback_line_;
}

std::string ConfigNode::describe() const {
  switch (node_.Type()) {
    case YAML::NodeType::Scalar:
      return quoted(node_.Scalar());
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "nothing";
  }
}

void ConfigNode::fail(const std::string& problem) const {
  throw InputError(*file_, line(), path_.empty() ? "(top level)" : path_, problem);
}

ConfigNode ConfigNode::child(std::string_view key, const YAML::Node& node,
                             int parent_line) const {
  // An absent key is a node of its own, undefined but valid: yaml-cpp's stand-in for a
  // missing key throws InvalidNode from every accessor but IsDefined.
  ConfigNode out(node.IsDefined() ? node : YAML::Node(YAML::NodeType::Undefined), file_,
                 path_.empty() ? std::string(key) : path_ + "." + std::string(key));
  // An absent key is reported at its parent's line; a present node without a mark of its
  // own was set on the command line and has no line.
  out.fallback_line_ = node.IsDefined() ? 0 : parent_line;
  return out;
}

void ConfigNode::expectMap(std::initializer_list<std::string_view> allowed) const {
  expectMap(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ConfigNode::expectMap(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  std::vector<std::pair<std::string, int>> seen;  // keys so far and their lines
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ConfigNode bad = child(key, kv.first, line());
      bad.fail("unknown key (allowed: " + list + ")");
    }
    // YAML forbids a key twice in one map; yaml-cpp keeps both and reads the first. Every
    // key before the second one is allowed and distinct, so this scan is short.
    for (const auto& [other, other_line] : seen) {
      if (other != key) continue;
      const std::string first = other_line > 0 ? "first on line " + std::to_string(other_line) : "first";
      child(key, kv.first, line()).fail("given twice (" + first + ")");
    }
    seen.emplace_back(key, markLine(kv.first));
  }
}

YAML::Node ConfigNode::lookup(std::string_view key) const {
  // By the keys' text: yaml-cpp's operator[] does the same, but builds a stringstream for
  // every key it does not find (most lookups: has() asks for each optional key).
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

bool ConfigNode::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  return lookup(key).IsDefined();
}

ConfigNode ConfigNode::get(std::string_view key) const {
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  return child(key, lookup(key), line());
}

ConfigNode ConfigNode::require(std::string_view key) const {
  ConfigNode c = get(key);
  if (!c.node_.IsDefined()) c.fail("missing (required)");
  return c;
}

std::vector<std::string> ConfigNode::keys() const {
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

size_t ConfigNode::size() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe());
  return node_.size();
}

ConfigNode ConfigNode::operator[](size_t i) const {
  if (!node_.IsSequence() || i >= node_.size()) fail("no element " + std::to_string(i));
  const YAML::Node& n = node_;
  ConfigNode out(n[i], file_, path_ + "[" + std::to_string(i) + "]");
  out.fallback_line_ = 0;  // an element without a mark of its own was set with --set
  return out;
}

double ConfigNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe());
  double v = 0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got " + describe());
  }
  if (!std::isfinite(v)) fail("expected a finite number, got " + describe());
  return v;
}

long long ConfigNode::asInt() const {
  if (!node_.IsScalar()) fail("expected an integer, got " + describe());
  try {
    return node_.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got " + describe());
  }
}

bool ConfigNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false, got " + describe());
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got " + describe());
  }
}

std::string ConfigNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe());
  const std::string& s = node_.Scalar();
  if (const size_t bad = firstInvalidUtf8(s); bad != std::string_view::npos)
    fail("is not valid UTF-8 (byte " + hexByte(static_cast<unsigned char>(s[bad])) + " at offset " +
         std::to_string(bad) + "): quadsim's files and outputs are UTF-8 text");
  return s;
}

std::string ConfigNode::asFileName() const {
  const std::string s = asString();
  if (s.empty()) fail("must not be empty");
  if (s == "." || s == "..") fail("\"" + s + "\" cannot be a file name");
  if (s.size() > kMaxFileNameBytes)
    fail("is " + std::to_string(s.size()) + " bytes long, more than the " + std::to_string(kMaxFileNameBytes) +
         " a file name may have (it names the output folder)");
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '/') fail("\"" + s + "\" holds a '/': it must be a single file name (it names the output folder)");
    if (c < 0x20 || c == 0x7f)
      fail("holds the control character " + hexByte(c) + " at offset " + std::to_string(i) +
           ": it must be a plain file name (it names the output folder)");
  }
  return s;
}

std::vector<double> ConfigNode::asDoubles() const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + describe());
  std::vector<double> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].asDouble());
  return out;
}

Eigen::Vector3d ConfigNode::asVector3() const {
  if (!node_.IsSequence() || node_.size() != 3)
    fail("expected a list of 3 numbers, got " +
         (node_.IsSequence() ? "a list of " + std::to_string(node_.size()) : describe()));
  const std::vector<double> v = asDoubles();
  return {v[0], v[1], v[2]};
}

double ConfigNode::getDouble(std::string_view key, double fallback) const {
  const ConfigNode c = get(key);
  return c.isNull() ? fallback : c.asDouble();
}

bool ConfigNode::getBool(std::string_view key, bool fallback) const {
  const ConfigNode c = get(key);
  return c.isNull() ? fallback : c.asBool();
}

std::string ConfigNode::getString(std::string_view key, const std::string& fallback) const {
  const ConfigNode c = get(key);
  return c.isNull() ? fallback : c.asString();
}

Eigen::Vector3d ConfigNode::getVector3(std::string_view key,
                                       const Eigen::Vector3d& fallback) const {
  const ConfigNode c = get(key);
  return c.isNull() ? fallback : c.asVector3();
}

double ConfigNode::positive() const {
  const double v = asDouble();
  if (!(v > 0)) fail("must be positive, got " + node_.Scalar());
  return v;
}

double ConfigNode::nonNegative() const {
  const double v = asDouble();
  if (v < 0) fail("must not be negative, got " + node_.Scalar());
  return v;
}

double ConfigNode::inRange(double lo, double hi) const {
  const double v = asDouble();
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "must be within [" << lo << ", " << hi << "], got " << node_.Scalar();
    fail(msg.str());
  }
  return v;
}

double ConfigNode::nonNegativeSeconds() const {
  const double v = nonNegative();
  if (v > kMaxTime_s) fail("must be at most 1e7 s (115 days), got " + node_.Scalar());
  return v;
}

double ConfigNode::positiveSeconds() const {
  positive();
  return nonNegativeSeconds();
}

void applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", 0, assignment, "expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = unmarkedCopy(YAML::Load(assignment.substr(eq + 1)), path);
  } catch (const YAML::Exception& e) {
    throw InputError("--set", 0, path, "value is not valid YAML: " + e.msg);
  }

  // Split "a.b[2].c" into steps: a map key or a sequence index.
  struct Step {
    std::string key;
    long index = -1;
  };
  std::vector<Step> steps;
  std::string token;
  auto flush = [&] {
    if (!token.empty()) steps.push_back({token, -1});
    token.clear();
  };
  for (size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      flush();
    } else if (c == '[') {
      flush();
      const auto close = path.find(']', i);
      if (close == std::string::npos) throw InputError("--set", 0, path, "unclosed [");
      try {
        steps.push_back({"", std::stol(path.substr(i + 1, close - i - 1))});
      } catch (const std::exception&) {
        throw InputError("--set", 0, path, "index is not a number");
      }
      i = close;
    } else {
      token += c;
    }
  }
  flush();
  if (steps.empty()) throw InputError("--set", 0, path, "empty key");

  // Walk with fresh handles (yaml-cpp's operator= on a handle would overwrite the node).
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < steps.size(); ++i) {
    YAML::Node cur = chain.back();
    const Step& s = steps[i];
    if (s.index >= 0) {
      if (!cur.IsSequence() || s.index >= static_cast<long>(cur.size()))
        throw InputError("--set", 0, path, "no element [" + std::to_string(s.index) + "]");
      chain.push_back(cur[s.index]);
    } else {
      // An absent key (not yet defined) becomes a new map, like a null value.
      if (cur.IsDefined() && !cur.IsMap() && !cur.IsNull())
        throw InputError("--set", 0, path, "\"" + s.key + "\" is inside a value that is not a map");
      chain.push_back(cur[s.key]);
    }
  }
  YAML::Node parent = chain.back();
  const Step& last = steps.back();
  if (last.index >= 0) {
    if (!parent.IsSequence() || last.index >= static_cast<long>(parent.size()))
      throw InputError("--set", 0, path, "no element [" + std::to_string(last.index) + "]");
    parent[last.index] = value;
  } else {
    if (parent.IsDefined() && !parent.IsMap() && !parent.IsNull())
      throw InputError("--set", 0, path, "\"" + last.key + "\" is inside a value that is not a map");
    parent[last.key] = value;
  }
}

}  // namespace quadsim
