// RTLS traces: positions of tracked products (tags) over time, imported from a
// CSV export or a Quuppa-style JSON feed, sorted and de-duplicated per tag.
//
// Contract:
//   trace = Import(text)  with  trace.tracks[k].samples sorted by t, strictly
//   increasing (equal timestamps of one tag are duplicates: the first row is
//   kept, the others counted in report.duplicates). Rows whose time is earlier
//   than the tag's previous row in file order are counted in report.out_of_order
//   (they are kept and sorted into place).
// Units: t in seconds since the Unix epoch (UTC); x, y in metres in the RTLS
// frame (z is read past and ignored: the analysis is a top view).
// Timestamps: epoch milliseconds (a plain number, e.g. 1765540800123 or
// 1765540800123.5) or ISO 8601 `YYYY-MM-DDTHH:MM:SS[.fff][Z|+hh:mm|-hh:mm|+hhmm]`
// (a space may replace the T; no offset means UTC).
// CSV: a header row names the columns (defaults tag_id,timestamp,x,y; other
// columns are ignored); fields may be double-quoted; blank lines and lines that
// start with '#' are skipped. Quuppa JSON: an array of position objects, an
// object with a "tags" array, or one object per line (JSON Lines); each object
// has "tagId" (string), "location" [x, y(, z)] and "locationTS" (epoch ms).
// Bad input: every malformed row is reported with its 1-based line number (or
// its element index for a JSON array) and the field that is wrong. Strict
// (default): the import reads the whole file, then fails with a summary of
// all malformed rows (the first `max_messages` quoted). Lenient: they are
// skipped and counted in report.malformed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "plantshadow/core/error.h"

namespace plantshadow {

struct RtlsSample {
  double t = 0.0;  // seconds since the Unix epoch, UTC
  double x = 0.0;  // metres
  double y = 0.0;  // metres
};

struct TagTrack {
  std::string tag;
  std::vector<RtlsSample> samples;  // sorted by t, strictly increasing
};

struct ImportReport {
  std::string source;
  int64_t rows = 0;          // data rows (or JSON position objects) read
  int64_t samples = 0;       // samples kept
  int64_t malformed = 0;     // rows skipped (lenient) or refused (strict)
  int64_t duplicates = 0;    // rows with the same tag and timestamp as an earlier row
  int64_t out_of_order = 0;  // rows earlier than their tag's previous row in file order
  std::vector<std::string> malformed_messages;  // the first max_messages, "line 7: column x: ..."
};

struct RtlsTrace {
  std::vector<TagTrack> tracks;  // in order of first appearance in the file
  ImportReport report;

  double StartTime() const;  // earliest sample; 0 if empty
  double EndTime() const;    // latest sample; 0 if empty
  int64_t SampleCount() const;
};

enum class RtlsFormat { kCsv, kQuuppaJson };

struct CsvColumns {
  std::string tag = "tag_id";
  std::string time = "timestamp";
  std::string x = "x";
  std::string y = "y";
};

struct RtlsImportOptions {
  RtlsFormat format = RtlsFormat::kCsv;
  CsvColumns columns;
  char delimiter = ',';
  bool lenient = false;
  int max_messages = 10;
  // LoadRtlsTrace on a CSV file: called after each piece read (bytes read so
  // far, file size), e.g. for a progress line on a long trace.
  std::function<void(int64_t bytes_read, int64_t bytes_total)> progress;

  Status Check() const;
};

// "tag=TagName,time=ts,x=posX,y=posY": any subset, the rest keep their defaults.
Result<CsvColumns> ParseColumnSpec(std::string_view spec);

// Epoch milliseconds or ISO 8601 (see the header comment) -> seconds since the epoch.
Result<double> ParseRtlsTimestamp(std::string_view text);
// ISO 8601 UTC with milliseconds, e.g. "2025-12-12T12:00:00.250Z".
std::string FormatIsoTimestamp(double seconds_since_epoch);

Result<RtlsTrace> ParseRtlsCsv(std::string_view text, const std::string& source, const RtlsImportOptions& options);
Result<RtlsTrace> ParseQuuppaJson(std::string_view text, const std::string& source,
                                  const RtlsImportOptions& options);
// Reads the file and dispatches on options.format. A CSV file is read in
// pieces of 4 MiB and parsed as it comes (memory holds the samples, not the
// file's text: 10 M samples take ~250 MB, not ~1 GB); JSON is read whole.
Result<RtlsTrace> LoadRtlsTrace(const std::filesystem::path& path, const RtlsImportOptions& options);

// One line per report field, for people ("trace.csv: 1200 rows, 1198 samples, 2 duplicates ...").
std::string DescribeImport(const ImportReport& report);

}  // namespace plantshadow
