// The YAML config: every experiment parses; bad input is rejected with the key path in the message.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "io/config.hpp"

namespace bb::io {
namespace {

const std::string kExperiments = std::string(BBPLAN_SOURCE_DIR) + "/experiments";

std::string base_config() {
  return R"(
robot:
  links: [0.46, 0.43, 0.11]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
  gravity: {weights: proportional}
task:
  space: particle_planar
  motion: {type: linear, start: [0.3, 0.15], end: [0.7, 0.15]}
  compliance:
    type: eigen
    lambda2: 0.1
    aspect_ratio: {power: {offset: 11, scale: -1, base: 10}}
    angle: 0
start:
  angles_deg: [106, -149, 42.9]
  compliances: [0.187, 0.0676, 5.86]
planner:
  criterion: actuator
)";
}

// Replaces the first occurrence of `from` in the base config.
std::string with(const std::string& from, const std::string& to) {
  std::string s = base_config();
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("test config has no '" + from + "'");
  return s.replace(pos, from.size(), to);
}

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_config(YAML::Load(yaml), "test.yaml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(Config, EveryExperimentParses) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExperiments)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW((void)load_config(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(Config, BaseConfigMapsOntoTheModel) {
  const Config c = parse_config(YAML::Load(base_config()), "test.yaml");
  EXPECT_EQ(c.chain->kinematic_joints(), 3);
  EXPECT_TRUE(c.chain->has_gravity());
  EXPECT_NEAR(c.chain->gravity_weight(0), 0.46, 1e-15);  // proportional to the lengths (reach 1)
  ASSERT_TRUE(c.start.has_value());
  EXPECT_NEAR((*c.start)[0], 106 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(c.task->space().dim(), 5);
}

TEST(Config, NumbersMayBeExpressionsInPi) {
  EXPECT_DOUBLE_EQ(evaluate_expression("pi/2"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(evaluate_expression("-3*pi/4"), -3 * std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(evaluate_expression("2 * (1 + pi)"), 2 * (1 + std::numbers::pi));
  EXPECT_DOUBLE_EQ(evaluate_expression("1e-3"), 1e-3);
  EXPECT_THROW(evaluate_expression("pi/"), std::invalid_argument);
  EXPECT_THROW(evaluate_expression("2 pi"), std::invalid_argument);
}

// Issue 12: 100,000 minus signs once overflowed the stack (one recursion per sign); signs take no
// stack now, and parentheses are refused beyond 100 deep, with a message, not a crash.
TEST(Config, ExpressionsOfAnyLengthParseOrFailWithoutACrash) {
  EXPECT_DOUBLE_EQ(evaluate_expression(std::string(100000, '-') + "0.9"), 0.9);
  EXPECT_DOUBLE_EQ(evaluate_expression(std::string(99999, '-') + "0.9"), -0.9);
  EXPECT_DOUBLE_EQ(evaluate_expression(std::string(100, '(') + "1" + std::string(100, ')')), 1.0);
  EXPECT_THROW(evaluate_expression(std::string(101, '(') + "1" + std::string(101, ')')), std::invalid_argument);
  EXPECT_THROW(evaluate_expression(std::string(100000, '(') + "1"), std::invalid_argument);
}

TEST(Config, RejectsBadInputNamingTheKey) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {with("links:", "linkz:"), "robot.linkz: unknown key"},
      {with("planner:\n", "planner:\n  criterion: joint\n"), "planner.criterion: duplicate key (give it once)"},
      {with("start:\n", "end:\n  angles: [1, 1, 1]\nstart:\n"), "end.compliances: required key is missing"},
      {with("start:\n", "end:\n  angles: [1, 1, 1]\n  compliances: [0.1, 0.1, 1]\nstart:\n"), ""},  // an end section, as start
      {with("[0.46, 0.43, 0.11]", "abc"), "robot.links: expected a list of numbers"},
      {with("[0.46, 0.43, 0.11]", "[0.46, -0.43, 0.11]"), "robot.links[1]"},
      {with("lambda2: 0.1", "lambda2: -0.1"), "task.compliance: not positive definite"},
      {with("[0.7, 0.15]", "[1.5, 0.15]"), "task.motion: the point (0.9888, 0.15) at t = 0.574 is out of reach (distance 1.00011 > reach 1)"},
      {with("compliances: [0.187, 0.0676, 5.86]", "compliances: [0.187, 20, 5.86]"),
       "start.compliances[1]: 20 is outside the compliance limits"},
      {with("criterion: actuator", "criterion: fastest"), "planner.criterion: expected one of actuator, joint"},
      {with("criterion: actuator", "max_step: -1"), "planner.max_step"},
      {with("angle: 0", "angle: pi/"), "task.compliance.angle: expected a number"},
      {with("space: particle_planar", "space: spatial"), "task.space: expected one of"},
      {with("angles_deg: [106, -149, 42.9]", "angles_deg: [106, -149]"), "start.angles_deg: expected 3 numbers, got 2"},
      {with("  gravity: {weights: proportional}\n", ""), ""},  // a valid variant: no gravity
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.yaml);
    if (c.expected.empty()) {
      EXPECT_EQ(e, "");
      continue;
    }
    EXPECT_NE(e.find(c.expected), std::string::npos) << "expected '" << c.expected << "', got '" << e << "'";
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  }
}

TEST(Config, RejectsAnAsymmetricOrIndefiniteComplianceMatrix) {
  const std::string lin = "type: linear, start: [[0.1, 0.2], [0.2, 0.1]], end: [0.05, 0.05]";
  std::string yaml = R"(
robot: {links: [0.4, 0.3, 0.15, 0.1, 0.05], vsa: {}}
task:
  space: particle_planar
  motion: {type: linear, start: [0.1, 0], end: [0.5, 0]}
  compliance: {LIN}
)";
  yaml.replace(yaml.find("LIN"), 3, lin);
  EXPECT_NE(error_of(yaml).find("task.compliance.start: the compliance matrix is not positive definite"), std::string::npos)
      << error_of(yaml);
  yaml.replace(yaml.find("[0.2, 0.1]]"), 11, "[0.3, 0.1]]");
  EXPECT_NE(error_of(yaml).find("not symmetric"), std::string::npos) << error_of(yaml);
}

}  // namespace
}  // namespace bb::io
