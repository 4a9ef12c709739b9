#include "plantshadow/flow/rtls_trace.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace plantshadow {
namespace {

using ::testing::HasSubstr;

TEST(RtlsTimestamp, IsoAndEpochMillisecondsAgree) {
  // 2025-12-12T12:00:00Z = 1765540800 s (20434 days since 1970-01-01).
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("2025-12-12T12:00:00Z"), 1765540800.0);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("1765540800000"), 1765540800.0);
  EXPECT_NEAR(*ParseRtlsTimestamp("2025-12-12T12:00:00.250Z"), 1765540800.25, 1e-9);
  EXPECT_NEAR(*ParseRtlsTimestamp("1765540800250"), 1765540800.25, 1e-9);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("2025-12-12T13:30:00+01:30"), 1765540800.0);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("2025-12-12T10:00:00-0200"), 1765540800.0);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("2025-12-12 12:00:00"), 1765540800.0);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(*ParseRtlsTimestamp("2024-02-29T00:00:00Z"), 1709164800.0);
}

TEST(RtlsTimestamp, RefusesMalformed) {
  EXPECT_FALSE(ParseRtlsTimestamp("").ok());
  EXPECT_FALSE(ParseRtlsTimestamp("2025-13-01T00:00:00Z").ok());
  EXPECT_FALSE(ParseRtlsTimestamp("2025-02-30T00:00:00Z").ok());
  EXPECT_FALSE(ParseRtlsTimestamp("2025-12-12T12:00:00X").ok());
  EXPECT_FALSE(ParseRtlsTimestamp("12:00:00").ok());
  EXPECT_FALSE(ParseRtlsTimestamp("1.2.3").ok());
}

TEST(RtlsTimestamp, FormatRoundTrips) {
  for (double t : {0.0, 1765540800.0, 1765540800.125, 1709164799.999}) {
    EXPECT_NEAR(*ParseRtlsTimestamp(FormatIsoTimestamp(t)), t, 5e-4) << FormatIsoTimestamp(t);
  }
  EXPECT_EQ(FormatIsoTimestamp(1765540800.25), "2025-12-12T12:00:00.250Z");
}

TEST(RtlsCsv, SortsPerTagRemovesDuplicatesAndCounts) {
  const std::string csv =
      "tag_id,timestamp,x,y,z\n"
      "A,1765540801000,1.0,2.0,0.5\n"
      "B,1765540801000,5.0,5.0,0.5\n"
      "A,1765540803000,3.0,2.0,0.5\n"
      "A,1765540802000,2.0,2.0,0.5\n"   // out of order
      "A,1765540802000,2.5,2.5,0.5\n"   // duplicate timestamp (first row wins)
      "\n"
      "# a comment\n"
      "\"B\",1765540802000,6.0,5.0,0.5\n";
  const Result<RtlsTrace> r = ParseRtlsCsv(csv, "t.csv", {});
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->tracks.size(), 2u);
  EXPECT_EQ(r->tracks[0].tag, "A");
  ASSERT_EQ(r->tracks[0].samples.size(), 3u);
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[0].t, 1765540801.0);
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[1].t, 1765540802.0);
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[1].x, 2.0);  // the first of the duplicates
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[2].t, 1765540803.0);
  EXPECT_EQ(r->tracks[1].samples.size(), 2u);
  EXPECT_EQ(r->report.rows, 6);
  EXPECT_EQ(r->report.samples, 5);
  EXPECT_EQ(r->report.duplicates, 1);
  EXPECT_EQ(r->report.out_of_order, 1);
  EXPECT_EQ(r->report.malformed, 0);
  EXPECT_DOUBLE_EQ(r->StartTime(), 1765540801.0);
  EXPECT_DOUBLE_EQ(r->EndTime(), 1765540803.0);
}

TEST(RtlsCsv, StrictReportsEveryMalformedRowWithItsLine) {
  const std::string csv =
      "tag_id,timestamp,x,y\n"   // line 1
      "A,1765540801000,1.0,2.0\n"         // line 2
      "A,1765540802000,abc,2.0\n"         // line 3: x
      "A,1765540803000,1.0\n"             // line 4: too few fields
      "A,yesterday,1.0,2.0\n"    // line 5: time
      ",1765540804000,1.0,2.0\n"          // line 6: tag
      "A,1765540805000,1.0,nan\n";        // line 7: y
  const Result<RtlsTrace> r = ParseRtlsCsv(csv, "t.csv", {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kParse);
  const std::string& m = r.error().message;
  EXPECT_THAT(m, HasSubstr("t.csv: 5 malformed rows of 6"));
  EXPECT_THAT(m, HasSubstr("line 3: column x: expected a finite number in metres, got 'abc'"));
  EXPECT_THAT(m, HasSubstr("line 4: expected 4 fields as in the header, got 3"));
  EXPECT_THAT(m, HasSubstr("line 5: column timestamp:"));
  EXPECT_THAT(m, HasSubstr("line 6: column tag_id: empty tag id"));
  EXPECT_THAT(m, HasSubstr("line 7: column y:"));
  EXPECT_THAT(m, HasSubstr("--lenient"));
}

TEST(RtlsCsv, LenientSkipsAndCounts) {
  RtlsImportOptions o;
  o.lenient = true;
  o.max_messages = 1;
  const std::string csv = "tag_id,timestamp,x,y\nA,1765540801000,1,2\nA,1765540802000,x,2\nA,1765540803000,1,2\nA,1765540804000\n";
  const Result<RtlsTrace> r = ParseRtlsCsv(csv, "t.csv", o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->report.malformed, 2);
  EXPECT_EQ(r->report.samples, 2);
  ASSERT_EQ(r->report.malformed_messages.size(), 1u);
  EXPECT_THAT(r->report.malformed_messages[0], HasSubstr("line 3"));
  EXPECT_THAT(DescribeImport(r->report), HasSubstr("2 malformed skipped"));
}

TEST(RtlsCsv, ConfigurableColumnsAndMissingHeaderColumn) {
  const Result<CsvColumns> cols = ParseColumnSpec("tag=Tag Name,time=ts,x=posX,y=posY");
  ASSERT_TRUE(cols.ok());
  RtlsImportOptions o;
  o.columns = *cols;
  const std::string csv = "ts;Tag Name;posY;posX\r\n2025-12-12T12:00:00Z;T1;2.5;1.5\r\n";
  o.delimiter = ';';
  const Result<RtlsTrace> r = ParseRtlsCsv(csv, "t.csv", o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->tracks.size(), 1u);
  EXPECT_EQ(r->tracks[0].tag, "T1");
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[0].x, 1.5);
  EXPECT_DOUBLE_EQ(r->tracks[0].samples[0].y, 2.5);

  const Result<RtlsTrace> bad = ParseRtlsCsv("id,timestamp,x,y\nA,1,2,3\n", "t.csv", {});
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error().message, HasSubstr("t.csv:1: header: missing tag column 'tag_id'"));
  EXPECT_THAT(bad.error().message, HasSubstr("the header has: id,timestamp,x,y"));

  EXPECT_FALSE(ParseColumnSpec("tag").ok());
  EXPECT_FALSE(ParseColumnSpec("z=height").ok());
  EXPECT_FALSE(ParseRtlsCsv("", "e.csv", {}).ok());
}

TEST(QuuppaJson, ArrayObjectAndLines) {
  const std::string lines =
      "{\"tagId\":\"q1\",\"location\":[1.0,2.0,1.2],\"locationTS\":1765540802000}\n"
      "{\"tagId\":\"q1\",\"location\":[1.5,2.0,1.2],\"locationTS\":1765540801000}\n"
      "{\"tagId\":\"q1\",\"location\":null,\"locationTS\":1765540803000}\n"
      "not json\n";
  const Result<RtlsTrace> strict = ParseQuuppaJson(lines, "q.json", {});
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(strict.error().message, HasSubstr("line 3: location: expected [x, y(, z)]"));
  EXPECT_THAT(strict.error().message, HasSubstr("line 4: not valid JSON"));
  RtlsImportOptions o;
  o.lenient = true;
  const Result<RtlsTrace> lenient = ParseQuuppaJson(lines, "q.json", o);
  ASSERT_TRUE(lenient.ok());
  EXPECT_EQ(lenient->report.malformed, 2);
  EXPECT_EQ(lenient->report.out_of_order, 1);
  ASSERT_EQ(lenient->tracks[0].samples.size(), 2u);
  EXPECT_DOUBLE_EQ(lenient->tracks[0].samples[0].x, 1.5);

  const std::string obj = R"({"tags":[{"tagId":"a","location":[1,2,0],"locationTS":1765540801000},{"tagId":"a","location":[1,2],"locationTS":"x"}]})";
  const Result<RtlsTrace> r = ParseQuuppaJson(obj, "q.json", {});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("tags[1]: locationTS: expected epoch milliseconds"));
  const Result<RtlsTrace> arr = ParseQuuppaJson(R"([{"tagId":"a","location":[1,2,0],"locationTS":1765540801000}])", "q.json", {});
  ASSERT_TRUE(arr.ok());
  EXPECT_EQ(arr->report.samples, 1);
}

// Issue 17: an extra field would shift the columns; a time of 0 or 1.2e29 would
// stretch the span and set every utilisation to ~0. Both refused with the line.
TEST(RtlsCsv, RefusesRowsWithAnotherFieldCountAndTimesOutsideTheWindow) {
  const std::string csv =
      "tag_id,timestamp,x,y\n"
      "P004,1765540801000,1,5,14.450\n"  // line 2: one field too many
      "P004,0,1.0,2.0\n"                // line 3: 1970
      "P004,1.2e29,1.0,2.0\n"           // line 4: not a number of our kind at all
      "P004,120000000000000000000000000000000,1.0,2.0\n"  // line 5: far future
      "P004,1765540802000,1.0,2.0\n";
  const Result<RtlsTrace> r = ParseRtlsCsv(csv, "t.csv", {});
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_THAT(m, HasSubstr("4 malformed rows of 5"));
  EXPECT_THAT(m, HasSubstr("line 2: expected 4 fields as in the header, got 5"));
  EXPECT_THAT(m, HasSubstr("line 3: column timestamp: time 0 s since 1970 is outside 2000-01-01 .. 2100-01-01"));
  EXPECT_THAT(m, HasSubstr("line 4: column timestamp:"));
  EXPECT_THAT(m, HasSubstr("line 5: column timestamp: time 1.2e+29 s since 1970 is outside"));
  const Result<RtlsTrace> q = ParseQuuppaJson(R"({"tagId":"a","location":[1,2,0],"locationTS":0})", "q.json", {});
  ASSERT_FALSE(q.ok());
  EXPECT_THAT(q.error().message, HasSubstr("line 1: locationTS: time 0 s since 1970 is outside"));
}

// The file is read in 4 MiB pieces: a 6 MB trace (lines cut across piece
// boundaries, a byte order mark, CRLF and a malformed row) imports exactly as
// the same text parsed in memory; the progress callback ends at the file size.
TEST(RtlsCsv, FileReadInPiecesEqualsTheTextInMemory) {
  std::string text = "\xEF\xBB\xBFtag_id,timestamp,x,y\r\n";
  for (int i = 0; i < 150000; ++i) {
    text += "T" + std::to_string(i % 7) + "," + std::to_string(1765540800000LL + 10LL * i) + "," +
            std::to_string(0.001 * i) + "," + std::to_string(2.5 + 0.0001 * i) + (i % 3 == 0 ? "\r\n" : "\n");
  }
  text += "T1,1765540800000,abc,1\n";
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "plantshadow_rtls_pieces.csv";
  std::ofstream(path, std::ios::binary) << text;
  RtlsImportOptions o;
  o.lenient = true;
  int64_t last = 0, total = 0;
  o.progress = [&](int64_t done, int64_t all) {
    EXPECT_GE(done, last);
    last = done;
    total = all;
  };
  const RtlsTrace file = LoadRtlsTrace(path, o).value();
  const RtlsTrace memory = ParseRtlsCsv(text, path.string(), o).value();
  EXPECT_EQ(last, static_cast<int64_t>(text.size()));
  EXPECT_EQ(total, static_cast<int64_t>(text.size()));
  ASSERT_EQ(file.tracks.size(), 7u);
  ASSERT_EQ(file.tracks.size(), memory.tracks.size());
  for (size_t k = 0; k < file.tracks.size(); ++k) {
    ASSERT_EQ(file.tracks[k].samples.size(), memory.tracks[k].samples.size());
    for (size_t i = 0; i < file.tracks[k].samples.size(); ++i) {
      EXPECT_EQ(file.tracks[k].samples[i].t, memory.tracks[k].samples[i].t);
      EXPECT_EQ(file.tracks[k].samples[i].x, memory.tracks[k].samples[i].x);
    }
  }
  EXPECT_EQ(file.report.rows, 150001);
  EXPECT_EQ(file.report.malformed, 1);
  EXPECT_EQ(file.report.malformed_messages, memory.report.malformed_messages);
  std::filesystem::remove(path);
  const Result<RtlsTrace> missing = LoadRtlsTrace(path, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error().message, ::testing::HasSubstr("plantshadow_rtls_pieces.csv: cannot open"));
}

}  // namespace
}  // namespace plantshadow
