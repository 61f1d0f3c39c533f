// Implicit shape files, read by the same strict JSON layer as scenes.
#include "normals/io/shape_file.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace normals {
namespace {

std::string error(const std::string& text) {
  return testing::error_message([&] { io::parse_shape(text, "s.json"); });
}

TEST(ShapeFile, ReadsPrimitivesOperationsAndTransforms) {
  const implicit::ImplicitShape shape = io::parse_shape(
      R"({"smooth_union": {"k": 0.1, "shapes": [{"sphere": {"r": 0.5}},
         {"transform": {"translate": [1, 0, 0], "scale": 2, "shape": {"box": {}}}}]}})",
      "s.json");
  const implicit::ImplicitNode& root = shape.root();
  EXPECT_EQ(root.kind, implicit::NodeKind::smooth_unite);
  EXPECT_EQ(root.parameters, std::vector<double>{0.1});
  ASSERT_EQ(root.children.size(), 2u);
  EXPECT_EQ(root.children[0].parameters, std::vector<double>{0.5});
  const implicit::ImplicitNode& transform = root.children[1];
  EXPECT_EQ(transform.kind, implicit::NodeKind::transform);
  EXPECT_EQ(transform.parameters[0], 1);
  EXPECT_EQ(transform.parameters[12], 2);  // the scale, after translation and the rotation's columns
  EXPECT_EQ(transform.children[0].parameters, (std::vector<double>{1, 1, 1}));  // the box's defaults
  EXPECT_EQ(io::parse_shape(R"({"sphere": {}})", "s.json").root().parameters, std::vector<double>{1});
}

TEST(ShapeFile, RefusesWhatItDoesNotKnowNamingIt) {
  EXPECT_EQ(error(R"({"sphere": {"r": 1, "centre": [0, 0, 0]}})"), "s.json: shape.sphere.centre: unknown field");
  EXPECT_EQ(error(R"({"transform": {"shape": {"sphere": {}}, "rotate": 30}})"),
            "s.json: shape.transform.rotate: unknown field");
  EXPECT_EQ(error(R"({"smooth_union": {"k": 0.1, "shape": []}})"), "s.json: shape.smooth_union: needs 'shapes'");
  EXPECT_EQ(error(R"({"smooth_union": {"k": 0.1, "shapes": [{"sphere": {}}, {"sphere": {}}], "x": 1}})"),
            "s.json: shape.smooth_union.x: unknown field");
  EXPECT_EQ(error(R"({"blob": {}})"), "s.json: shape.blob: unknown shape kind 'blob'");
  EXPECT_EQ(error(R"({"sphere": {"r": -1}})"), "s.json: shape.sphere.r: must be positive");
  EXPECT_EQ(error(R"({"sphere": {"r": "big"}})"), "s.json: shape.sphere.r: expected a number");
  EXPECT_EQ(error(R"({"plane": {"normal": [0, 0, 0]}})"), "s.json: shape.plane.normal: must not be zero");
  EXPECT_EQ(error(R"({"difference": [{"sphere": {}}]})"),
            "s.json: shape.difference: expected an array of at least two shapes");
  EXPECT_EQ(error(R"({"sphere": {}, "box": {}})"), "s.json: shape: expected an object with one key: the shape's kind");
  EXPECT_EQ(error("{"),
            "s.json: not JSON: parse error at line 1, column 2: syntax error while parsing object key - "
            "unexpected end of input; expected string literal");
}

TEST(ShapeFile, DeepNestingIsRefusedAtOnce) {
  // 20000 nested transforms: refused at the depth limit, in time and memory proportional to the limit.
  std::string text;
  for (int i = 0; i < 20000; ++i) text += R"({"transform": {"shape": )";
  text += R"({"sphere": {}})";
  for (int i = 0; i < 20000; ++i) text += "}}";
  EXPECT_EQ(error(text), "s.json: nested deeper than 200 levels");
  EXPECT_EQ(error(std::string(100000, '[')), "s.json: nested deeper than 200 levels");
}

}  // namespace
}  // namespace normals
