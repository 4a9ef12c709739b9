#include "plantshadow/model/observations.h"

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

Observations Sample() {
  Observations o;
  o.plant_name = "paper-line";
  o.camera = "sim:paper-line";
  o.strategy = "fast";
  o.clock = "virtual";
  o.seed = 7;
  o.axis_correction = AxisCorrection::Paper();
  o.angular_sigma = DegToRad(0.006);
  o.pixel_sigma = 0.2;
  o.rough_scan_seconds = 31.5;
  o.fine_scan_seconds = 12.25;
  TagObservation t;
  t.tag_id = 12;
  t.family = "tagStandard52h13";
  t.phase = ScanPhase::kFine;
  t.reported = {DegToRad(123.456789012345), DegToRad(-61.23)};
  t.zoom = 7777;
  t.intrinsics = {14000.123456789, 14000.5, 959.5, 539.5, -0.01, 0.002, 1920, 1080};
  t.centre = {960.123456789, 540.987654321};
  t.corners = {Eigen::Vector2d(900, 600), Eigen::Vector2d(1020, 600), Eigen::Vector2d(1020, 480),
               Eigen::Vector2d(900, 480.0000001)};
  t.decision_margin = 87.5;
  t.camera_time = 40.125;
  o.tags.push_back(t);
  o.unknown_tags = {99};
  o.missing_tags = {3, 4};
  return o;
}

TEST(Observations, JsonRoundTripIsExact) {
  const Observations o = Sample();
  auto back = ObservationsFromJson(ObservationsToJson(o), "observations.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  const TagObservation& a = o.tags[0];
  const TagObservation& b = back->tags[0];
  // Exact to the last bit apart from the degree conversion's rounding.
  EXPECT_NEAR(b.reported.pan, a.reported.pan, 1e-15);
  EXPECT_NEAR(b.reported.tilt, a.reported.tilt, 1e-15);
  EXPECT_EQ(b.intrinsics.fx, a.intrinsics.fx);
  EXPECT_EQ(b.centre, a.centre);
  EXPECT_EQ(b.corners[3], a.corners[3]);
  EXPECT_NEAR(back->axis_correction.tilt_bias, o.axis_correction.tilt_bias, 1e-15);
  EXPECT_EQ(back->axis_correction.tilt_slope, o.axis_correction.tilt_slope);
  EXPECT_EQ(back->missing_tags, o.missing_tags);
  EXPECT_EQ(back->unknown_tags, o.unknown_tags);
  EXPECT_EQ(back->seed, 7u);
  EXPECT_DOUBLE_EQ(back->TotalSeconds(), 43.75);
}

TEST(Observations, FineTagsAndTimePerMeasuredMarker) {
  Observations o;
  o.fine_scan_seconds = 12.0;
  EXPECT_TRUE(o.FineTagIds().empty());
  EXPECT_EQ(o.FineSecondsPerMarker(), 0.0);
  for (const auto& [id, phase] : std::vector<std::pair<int, ScanPhase>>{{5, ScanPhase::kRough},
                                                                         {7, ScanPhase::kFine},
                                                                         {5, ScanPhase::kFine},
                                                                         {7, ScanPhase::kFine},
                                                                         {9, ScanPhase::kRough}}) {
    TagObservation t;
    t.tag_id = id;
    t.phase = phase;
    o.tags.push_back(t);
  }
  EXPECT_EQ(o.FineTagIds(), (std::set<int>{5, 7}));  // tag 7 twice, tag 9 only in the rough scan
  EXPECT_DOUBLE_EQ(o.FineSecondsPerMarker(), 6.0);
}

TEST(Observations, ErrorsNameTheField) {
  std::string text = ObservationsToJson(Sample());
  const auto pos = text.find("\"fx\": 14000.123456789");
  ASSERT_NE(pos, std::string::npos) << text;
  text.replace(pos, 21, "\"fx\": -1");
  auto bad = ObservationsFromJson(text, "run/observations.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("run/observations.json: $.tags[0].intrinsics.fx: expected a number in"),
            std::string::npos)
      << bad.error().message;
  EXPECT_FALSE(ObservationsFromJson(R"({"format": "other"})", "x.json").ok());
}

// The text of Sample() with `from` (which must occur) replaced by `to`, parsed.
Result<Observations> ParseEdited(const std::string& from, const std::string& to) {
  std::string text = ObservationsToJson(Sample());
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from << " not in " << text;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return ObservationsFromJson(text, "cap/observations.json");
}

void ExpectError(const Result<Observations>& parsed, const std::string& message) {
  ASSERT_FALSE(parsed.ok()) << "expected: " << message;
  EXPECT_EQ(parsed.error().code, ErrorCode::kParse);
  EXPECT_NE(parsed.error().message.find(message), std::string::npos) << parsed.error().message;
}

// Issue 17: observations.json is as strict as the plant file.
TEST(Observations, UnknownAndDuplicateKeysAreRefused) {
  ExpectError(ParseEdited("\"pan_deg\"", "\"pan_dge\": 1, \"pan_deg\""),
              "cap/observations.json: $.tags[0].pan_dge: unknown field (expected one of: tag_id,");
  ExpectError(ParseEdited("\"pan_deg\"", "\"tilt_deg\": -10, \"pan_deg\""),
              "cap/observations.json: $.tags[0].tilt_deg: key given twice");
  ExpectError(ParseEdited("\"seed\"", "\"seed\": 1, \"seed\""), "cap/observations.json: $.seed: key given twice");
  ExpectError(ParseEdited("\"timing\": {", "\"timing\": {\"total_s\": 3,"), "$.timing.total_s: unknown field");
  ExpectError(ParseEdited("\"fx\"", "\"fz\": 2, \"fx\""), "$.tags[0].intrinsics.fz: unknown field");
  ExpectError(ParseEdited("\"format\"", "\"colour\": \"red\", \"format\""), "$.colour: unknown field");
}

// Sample() with one value changed, written and read back.
Result<Observations> RoundTrip(void (*change)(Observations&)) {
  Observations o = Sample();
  change(o);
  return ObservationsFromJson(ObservationsToJson(o), "cap/observations.json");
}

TEST(Observations, NumbersOutOfRangeNameFileAndField) {
  // 1e999 overflows a double: nlohmann's out_of_range.406, once reported without the file.
  ExpectError(ParseEdited("\"camera_time_s\": 40.125", "\"camera_time_s\": 1e999"),
              "cap/observations.json: a number out of range");
  // One sighting with pan 1e30 once moved a facility 14 m with sigma 6 mm.
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].reported.pan = DegToRad(1e30); }),
              "cap/observations.json: $.tags[0].pan_deg: expected a number in [-360, 360] deg, got 1e+30");
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].reported.tilt = DegToRad(-400); }),
              "$.tags[0].tilt_deg: expected a number in [-180, 180] deg");
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].camera_time = -5; }), "$.tags[0].camera_time_s");
  ExpectError(RoundTrip([](Observations& o) { o.angular_sigma = DegToRad(-1); }), "$.angular_sigma_deg");
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].corners[0] = {900, 60000}; }),
              "$.tags[0].corners_px[0]: pixel (900.000000, 60000.000000) lies outside the 1920 x 1080 px image");
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].tag_id = -3; }), "$.tags[0].tag_id: expected a tag id >= 0");
  ExpectError(RoundTrip([](Observations& o) { o.tags[0].intrinsics.width = 0; }),
              "$.tags[0].intrinsics: expected width and height");
  ExpectError(ParseEdited("\"tag_id\": 12", "\"tag_id\": 99999999999"), "$.tags[0].tag_id: expected an integer");
  ExpectError(ParseEdited("\"missing_tags\": [", "\"missing_tags\": [-1,"), "$.missing_tags[0]: expected an integer");
}

TEST(Observations, LargeSeedsRoundTrip) {
  Observations o = Sample();
  o.seed = 4000000000u;
  auto back = ObservationsFromJson(ObservationsToJson(o), "o.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->seed, 4000000000u);
}

TEST(Observations, CameraIdMakesAUnitAndEverySightingCarriesIt) {
  Observations o = Sample();
  EXPECT_EQ(ObservationsToJson(o).find("camera_id"), std::string::npos);  // one-camera files unchanged
  o.camera_id = "CAM-3";
  const std::string text = ObservationsToJson(o);
  auto back = ObservationsFromJson(text, "unit.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->camera_id, "CAM-3");
  ASSERT_FALSE(back->tags.empty());
  for (const TagObservation& t : back->tags) EXPECT_EQ(t.camera_id, "CAM-3");
  auto old = ObservationsFromJson(ObservationsToJson(Sample()), "old.json");
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(old->camera_id, "");
  std::string bad = text;
  bad.replace(bad.find("\"CAM-3\""), 7, "\"a/b\"");
  auto refused = ObservationsFromJson(bad, "unit.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("$.camera_id"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace plantshadow
