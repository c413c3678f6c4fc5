// Reading YAML config files with errors that name the file, the line and the key
// (`vehicles/x.yaml:14: rotors[2].spin: expected cw or ccw, got "cc"`).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace quadsim {

/// Longest time in seconds a file may give (durations, trigger times, fault schedules):
/// 1e7 s, about 115 days. In ticks that stays far inside int64 at any physics rate.
inline constexpr double kMaxTime_s = 1e7;

/// Longest name of one file or folder (Linux's NAME_MAX).
inline constexpr size_t kMaxFileNameBytes = 255;

/// Offset of the first byte of `s` that is not well-formed UTF-8, or std::string::npos.
size_t firstInvalidUtf8(std::string_view s);

/// A node of a parsed YAML file that knows where it came from. Every accessor checks the
/// type and throws InputError naming file, line and key path; numbers must be finite.
class ConfigNode {
 public:
  /// Parses a file (a regular file of at most kMaxYamlFileBytes, input_file.h); a YAML
  /// syntax error is an InputError with the line.
  static ConfigNode loadFile(const std::string& path);
  /// Parses text; `file` is the name used in messages.
  static ConfigNode parse(const std::string& text, const std::string& file);
  /// Wraps an already-parsed node (e.g. one edited by --set).
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key_path);
  /// Copies refer to the same node. Assignment makes this refer to the other's node; it
  /// never writes into the tree (yaml-cpp's Node::operator= copies the value into the node
  /// it refers to, which would overwrite the file's content).
  ConfigNode(const ConfigNode&) = default;
  ConfigNode& operator=(const ConfigNode& other);

  const std::string& file() const { return *file_; }
  const std::string& keyPath() const { return path_; }
  /// 1-based line of this node, 0 when unknown (a value set on the command line).
  int line() const;
  const YAML::Node& yaml() const { return node_; }
  YAML::Node& yaml() { return node_; }

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isNull() const { return !node_.IsDefined() || node_.IsNull(); }

  /// Throws unless this is a map whose keys are all in `allowed` (names the first stranger).
  void expectMap(std::initializer_list<std::string_view> allowed) const;
  void expectMap(const std::vector<std::string>& allowed) const;
  bool has(std::string_view key) const;
  /// Child of a map; throws "missing key" if absent.
  ConfigNode require(std::string_view key) const;
  /// Child of a map; isNull() when absent.
  ConfigNode get(std::string_view key) const;
  /// Keys of a map in file order.
  std::vector<std::string> keys() const;

  size_t size() const;  // of a sequence; throws if not one
  ConfigNode operator[](size_t i) const;

  double asDouble() const;
  long long asInt() const;
  bool asBool() const;
  /// A scalar as text; it must be valid UTF-8 (it may reach summary.json and events.csv).
  std::string asString() const;
  /// A string that can name one file or folder (a scenario's output folder runs/<name>):
  /// not empty, not "." or "..", at most kMaxFileNameBytes, no '/' and no control characters.
  std::string asFileName() const;
  Eigen::Vector3d asVector3() const;
  std::vector<double> asDoubles() const;

  double getDouble(std::string_view key, double fallback) const;
  bool getBool(std::string_view key, bool fallback) const;
  std::string getString(std::string_view key, const std::string& fallback) const;
  Eigen::Vector3d getVector3(std::string_view key, const Eigen::Vector3d& fallback) const;

  /// Throws InputError at this node.
  [[noreturn]] void fail(const std::string& problem) const;
  /// Throws unless lo < value (open) / lo <= value (closed) etc.; helpers for validators.
  double positive() const;
  double nonNegative() const;
  double inRange(double lo, double hi) const;
  /// A time in seconds: >= 0 (nonNegativeSeconds) or > 0, and at most kMaxTime_s.
  double nonNegativeSeconds() const;
  double positiveSeconds() const;

 private:
  ConfigNode child(std::string_view key, const YAML::Node& node, int parent_line) const;
  // The value of `key` in this map, or an undefined node.
  YAML::Node lookup(std::string_view key) const;
  std::string describe() const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  int fallback_line_ = 0;  // the parent's line, for nodes without a mark of their own
};

/// Applies a `--set key.path=value` override to a parsed tree: `value` is YAML
/// (`5`, `[0, 0, 10]`, `{type: open_loop}`); `timeline[2].motors` indexes sequences.
/// Throws InputError (file "--set") for a malformed assignment or a path through a scalar.
void applyOverride(YAML::Node& root, const std::string& assignment);

}  // namespace quadsim
