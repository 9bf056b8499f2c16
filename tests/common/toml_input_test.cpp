#include "common/toml_input.hpp"

#include <gtest/gtest.h>

#include "common/error.hpp"

using namespace grainbridge;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TomlInput, NumberOutOfRangeNamesFileLineKeyAndExpectation) {
  const auto doc = TomlDocument::parse("[material]\nrestitution = 1.5\n", "scene.toml");
  const auto material = doc.root().table("material");
  const std::string msg = error_of([&] { material->number("restitution", 0.9, Bounds::open_closed(0, 1)); });
  EXPECT_NE(msg.find("scene.toml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("material.restitution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;
}

TEST(TomlInput, UnknownKeyIsReported) {
  const auto doc = TomlDocument::parse("name = \"x\"\nrestitutoin = 0.9\n", "s.toml");
  const auto root = doc.root();
  root.string("name", "");
  const std::string msg = error_of([&] { root.finish(); });
  EXPECT_NE(msg.find("unknown key 'restitutoin'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("s.toml:2"), std::string::npos) << msg;
}

TEST(TomlInput, WrongTypeAndSyntaxErrors) {
  const auto doc = TomlDocument::parse("density = \"heavy\"\n", "s.toml");
  EXPECT_NE(error_of([&] { doc.root().number("density", 1.0, Bounds::positive()); }).find("got a string"),
            std::string::npos);
  const auto array = TomlDocument::parse("density = [1.0]\n", "s.toml");
  EXPECT_NE(error_of([&] { array.root().number("density", 1.0, Bounds::positive()); }).find("got an array"),
            std::string::npos);
  EXPECT_NE(error_of([] { TomlDocument::parse("a = [1,\n", "bad.toml"); }).find("bad.toml"),
            std::string::npos);
}

TEST(TomlInput, DefaultsIntegersVectorsAndAuto) {
  const auto doc = TomlDocument::parse("n = 3\nv = [1, 2.5, 3]\nstep = \"auto\"\nx = 2\n", "s.toml");
  const auto r = doc.root();
  EXPECT_EQ(r.integer("n", 0, 0, 10), 3);
  EXPECT_DOUBLE_EQ(r.vector3("v", Eigen::Vector3d::Zero())[1], 2.5);
  EXPECT_FALSE(r.number_or_auto("step", 1.0, Bounds::positive()).has_value());
  EXPECT_DOUBLE_EQ(*r.number_or_auto("x", std::nullopt, Bounds::positive()), 2.0);
  EXPECT_DOUBLE_EQ(r.number("missing", 7.0), 7.0);
  EXPECT_NO_THROW(r.finish());
}
