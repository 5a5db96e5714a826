#include "io/config_node.hpp"

#include <cctype>
#include <cmath>
#include <numbers>
#include <set>

namespace bb::io {
namespace {

// Recursive-descent parser: expr = term {(+|-) term}; term = factor {(*|/) factor};
// factor = {+|-} primary; primary = number | pi | ( expr ), at most 100 parentheses deep.
class ExpressionParser {
 public:
  explicit ExpressionParser(const std::string& s) : s_(s) {}
  double parse() {
    const double v = expr();
    skip();
    if (pos_ != s_.size()) throw std::invalid_argument("unexpected '" + s_.substr(pos_, 1) + "'");
    return v;
  }

 private:
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double expr() {
    double v = term();
    for (;;) {
      if (eat('+')) v += term();
      else if (eat('-')) v -= term();
      else return v;
    }
  }
  double term() {
    double v = factor();
    for (;;) {
      if (eat('*')) v *= factor();
      else if (eat('/')) v /= factor();
      else return v;
    }
  }
  double factor() {
    double sign = 1.0;  // signs in a loop, not by recursion: any number of them takes no stack
    for (;;) {
      if (eat('-')) sign = -sign;
      else if (!eat('+')) break;
    }
    return sign * primary();
  }
  double primary() {
    if (eat('(')) {
      if (++depth_ > kMaxDepth) throw std::invalid_argument("parentheses nested deeper than " + std::to_string(kMaxDepth));
      const double v = expr();
      --depth_;
      if (!eat(')')) throw std::invalid_argument("missing ')'");
      return v;
    }
    skip();
    if (s_.compare(pos_, 2, "pi") == 0) {
      pos_ += 2;
      return std::numbers::pi;
    }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) throw std::invalid_argument("expected a number");
    pos_ += static_cast<size_t>(end - begin);
    return v;
  }
  static constexpr int kMaxDepth = 100;
  const std::string& s_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

double evaluate_expression(const std::string& text) { return ExpressionParser(text).parse(); }

void ConfigNode::fail(const std::string& what) const {
  throw ConfigError((path_.empty() ? std::string("config") : path_) + ": " + what);
}

std::string ConfigNode::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigNode::expect_map() const {
  if (!node_.IsMap()) fail("expected a mapping of keys");
}

bool ConfigNode::has(const std::string& key) const { return node_.IsMap() && node_[key] && !node_[key].IsNull(); }

ConfigNode ConfigNode::at(const std::string& key) const {
  expect_map();
  const YAML::Node child = node_[key];
  if (!child || child.IsNull()) throw ConfigError(child_path(key) + ": required key is missing");
  return ConfigNode(child, child_path(key));
}

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return ConfigNode(node_[key], child_path(key));
}

size_t ConfigNode::size() const {
  if (!node_.IsSequence()) fail("expected a list");
  return node_.size();
}

ConfigNode ConfigNode::operator[](size_t i) const {
  return ConfigNode(node_[i], path_ + "[" + std::to_string(i) + "]");
}

void ConfigNode::allow_keys(std::initializer_list<const char*> allowed) const {
  allow_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ConfigNode::allow_keys(const std::vector<std::string>& allowed) const {
  expect_map();
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())  // a complex key (`? [a, b] : 1`): no option is named so
      throw ConfigError((path_.empty() ? std::string("the config") : path_) + ": a key that is not a plain name (a list or a mapping as key)");
    const auto key = kv.first.as<std::string>();
    // yaml-cpp keeps every pair of a mapping, and lookups find the first: a repeated key would
    // silently drop the later value
    if (!seen.insert(key).second) throw ConfigError(child_path(key) + ": duplicate key (give it once)");
    if (!ok.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(child_path(key) + ": unknown key (known keys here: " + list + ")");
    }
  }
}

double ConfigNode::as_double() const {
  if (!node_.IsScalar()) fail("expected a number");
  const auto text = node_.Scalar();
  double v;
  try {
    v = evaluate_expression(text);
  } catch (const std::invalid_argument& e) {
    fail("expected a number or an expression in pi, got '" + text + "' (" + e.what() + ")");
  }
  if (!std::isfinite(v)) fail("expected a finite number, got '" + text + "'");
  return v;
}

int ConfigNode::as_int() const {
  const double v = as_double();
  if (v != std::floor(v) || std::abs(v) > 1e9) fail("expected a whole number, got '" + node_.Scalar() + "'");
  return static_cast<int>(v);
}

bool ConfigNode::as_bool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  const auto s = node_.Scalar();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail("expected true or false, got '" + s + "'");
}

std::string ConfigNode::as_string() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::string ConfigNode::as_choice(std::initializer_list<const char*> choices) const {
  const auto s = as_string();
  std::string list;
  for (const auto* c : choices) {
    if (s == c) return s;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  fail("expected one of " + list + ", got '" + s + "'");
}

std::vector<double> ConfigNode::as_doubles(std::optional<size_t> size) const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  if (size && node_.size() != *size)
    fail("expected " + std::to_string(*size) + " numbers, got " + std::to_string(node_.size()));
  std::vector<double> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as_double());
  return out;
}

double ConfigNode::get(const std::string& key, double fallback) const {
  const auto n = find(key);
  return n ? n->as_double() : fallback;
}

int ConfigNode::get(const std::string& key, int fallback) const {
  const auto n = find(key);
  return n ? n->as_int() : fallback;
}

}  // namespace bb::io
