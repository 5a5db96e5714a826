#pragma once
// A YAML node that knows its key path ("task.motion.start[1]"), so that every config error names
// the offending key. Numbers may be written as expressions in pi ("pi/2", "-3*pi/4").
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "rikc/types.hpp"

namespace bb::io {

/// A config error: one line naming the key path, what was expected and what came.
class ConfigError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// Evaluates a number or an arithmetic expression with + - * / ( ) and the constant pi.
/// Throws std::invalid_argument with a short reason.
double evaluate_expression(const std::string& text);

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] bool is_map() const { return node_.IsMap(); }
  [[nodiscard]] bool is_sequence() const { return node_.IsSequence(); }
  [[nodiscard]] bool is_scalar() const { return node_.IsScalar(); }
  [[nodiscard]] bool is_null() const { return !node_ || node_.IsNull(); }
  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] ConfigNode at(const std::string& key) const;  ///< required key
  [[nodiscard]] std::optional<ConfigNode> find(const std::string& key) const;
  [[nodiscard]] size_t size() const;
  [[nodiscard]] ConfigNode operator[](size_t i) const;

  /// Rejects any key not in `allowed` with "unknown key" and the list of known ones.
  void allow_keys(std::initializer_list<const char*> allowed) const;
  void allow_keys(const std::vector<std::string>& allowed) const;
  void expect_map() const;

  [[nodiscard]] double as_double() const;
  [[nodiscard]] int as_int() const;
  [[nodiscard]] bool as_bool() const;
  [[nodiscard]] std::string as_string() const;
  /// One of `choices`; the message lists them otherwise.
  [[nodiscard]] std::string as_choice(std::initializer_list<const char*> choices) const;
  [[nodiscard]] std::vector<double> as_doubles(std::optional<size_t> size = std::nullopt) const;

  [[nodiscard]] double get(const std::string& key, double fallback) const;
  [[nodiscard]] int get(const std::string& key, int fallback) const;

  [[noreturn]] void fail(const std::string& what) const;
  [[nodiscard]] std::string child_path(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
};

}  // namespace bb::io
