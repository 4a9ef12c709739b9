#include "plantshadow/core/json_reader.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(JsonReader, ReadsTypedFieldsAndNamesTheFirstBadOne) {
  auto doc = JsonReader::Parse(R"({"a": 1.5, "n": 3, "s": "x", "b": true, "v": [1, 2, 3],
                                   "m": [[1, 2], [3, 4]], "bad": {"q": "no"}})",
                               "f.json");
  ASSERT_TRUE(doc.ok());
  JsonReader r("f.json");
  EXPECT_EQ(r.Number(*doc, "$", "a"), 1.5);
  EXPECT_EQ(r.Int(*doc, "$", "n"), 3);
  EXPECT_EQ(r.String(*doc, "$", "s"), "x");
  EXPECT_TRUE(r.Bool(*doc, "$", "b"));
  EXPECT_EQ(r.Vector<3>(*doc, "$", "v"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((r.Matrix<2, 2>(*doc, "$", "m")(1, 0)), 3.0);
  EXPECT_FALSE(r.error().has_value());
  r.Number((*doc)["bad"], "$.bad", "q");
  r.Number(*doc, "$", "missing");  // a later error does not replace the first
  ASSERT_TRUE(r.error().has_value());
  EXPECT_EQ(r.error()->message, "f.json: $.bad.q: expected a finite number");
}

TEST(JsonReader, ShapeErrors) {
  auto doc = JsonReader::Parse(R"({"v": [1, 2], "m": [[1, 2], [3]]})", "g.json");
  ASSERT_TRUE(doc.ok());
  JsonReader r1("g.json");
  r1.Vector<3>(*doc, "$", "v");
  EXPECT_EQ(r1.error()->message, "g.json: $.v: expected a list of 3 numbers");
  JsonReader r2("g.json");
  r2.Matrix<2, 2>(*doc, "$", "m");
  EXPECT_EQ(r2.error()->message, "g.json: $.m[1]: expected a list of 2 numbers");
  EXPECT_FALSE(JsonReader::Parse("{", "h.json").ok());
}

TEST(JsonReader, IntListNamesTheFirstElementThatIsNotAnInteger) {
  auto doc = JsonReader::Parse(R"({"ids": [3, 1, 4], "bad": [2, 7.5, 1], "none": 5})", "t.json");
  ASSERT_TRUE(doc.ok());
  JsonReader r("t.json");
  EXPECT_EQ(r.IntList(*doc, "$", "ids"), (std::vector<int>{3, 1, 4}));
  EXPECT_FALSE(r.error().has_value());
  EXPECT_EQ(r.IntList(*doc, "$", "bad"), std::vector<int>{2});
  EXPECT_EQ(r.error()->message, "t.json: $.bad[1]: expected an integer tag id");
  JsonReader r2("t.json");
  EXPECT_TRUE(r2.IntList(*doc, "$", "none").empty());
  EXPECT_EQ(r2.error()->message, "t.json: $.none: expected a list");
}

}  // namespace
}  // namespace plantshadow
