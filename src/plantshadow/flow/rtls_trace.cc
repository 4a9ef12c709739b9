#include "plantshadow/flow/rtls_trace.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "plantshadow/core/atomic_file.h"

namespace plantshadow {
namespace {

// Heterogeneous lookup so a string_view field finds its tag without a copy.
struct StringHash {
  using is_transparent = void;
  size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

// Collects rows per tag in file order, then sorts and de-duplicates.
class TraceBuilder {
 public:
  TraceBuilder(std::string source, const RtlsImportOptions& options) : options_(options) {
    trace_.report.source = std::move(source);
  }

  void Add(std::string_view tag, double t, double x, double y) {
    ++trace_.report.rows;
    auto it = index_.find(tag);
    size_t k;
    if (it == index_.end()) {
      k = trace_.tracks.size();
      trace_.tracks.push_back(TagTrack{std::string(tag), {}});
      index_.emplace(std::string(tag), k);
      last_time_.push_back(-std::numeric_limits<double>::infinity());
    } else {
      k = it->second;
    }
    if (t < last_time_[k]) ++trace_.report.out_of_order;
    last_time_[k] = t;
    trace_.tracks[k].samples.push_back(RtlsSample{t, x, y});
  }

  void Malformed(const std::string& where, const std::string& what) {
    ++trace_.report.rows;
    ++trace_.report.malformed;
    if (static_cast<int>(trace_.report.malformed_messages.size()) < options_.max_messages) {
      trace_.report.malformed_messages.push_back(where + ": " + what);
    }
  }

  Result<RtlsTrace> Finish() {
    ImportReport& r = trace_.report;
    if (r.malformed > 0 && !options_.lenient) {
      std::string msg = r.source + ": " + std::to_string(r.malformed) + " malformed row" +
                        (r.malformed == 1 ? "" : "s") + " of " + std::to_string(r.rows) + " (import stopped; --lenient skips them):";
      for (const std::string& m : r.malformed_messages) msg += "\n  " + m;
      if (r.malformed > static_cast<int64_t>(r.malformed_messages.size())) {
        msg += "\n  ... and " + std::to_string(r.malformed - static_cast<int64_t>(r.malformed_messages.size())) + " more";
      }
      return MakeError(ErrorCode::kParse, msg);
    }
    for (TagTrack& track : trace_.tracks) {
      auto& s = track.samples;
      if (!std::is_sorted(s.begin(), s.end(), [](const RtlsSample& a, const RtlsSample& b) { return a.t < b.t; })) {
        std::stable_sort(s.begin(), s.end(), [](const RtlsSample& a, const RtlsSample& b) { return a.t < b.t; });
      }
      size_t out = 0;
      for (size_t i = 0; i < s.size(); ++i) {
        if (out > 0 && s[i].t == s[out - 1].t) {
          ++r.duplicates;
          continue;
        }
        s[out++] = s[i];
      }
      s.resize(out);
      r.samples += static_cast<int64_t>(out);
    }
    return std::move(trace_);
  }

 private:
  const RtlsImportOptions& options_;
  RtlsTrace trace_;
  std::unordered_map<std::string, size_t, StringHash, std::equal_to<>> index_;
  std::vector<double> last_time_;
};

std::string Quote(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  out += s.size() > kMax ? std::string(s.substr(0, kMax)) + "..." : std::string(s);
  return out + "'";
}

bool ParseDouble(std::string_view s, double* value) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(*value);
}

bool ParseFixedInt(std::string_view s, size_t pos, size_t len, int* value) {
  if (pos + len > s.size()) return false;
  int v = 0;
  for (size_t i = pos; i < pos + len; ++i) {
    const char c = s[i];
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *value = v;
  return true;
}

// Splits one CSV line into fields (RFC 4180 quotes; "" inside quotes is a quote).
// Fields without quotes are views into the line; quoted ones go through `scratch`.
bool SplitCsvLine(std::string_view line, char delimiter, std::vector<std::string_view>* fields,
                  std::vector<std::string>* scratch) {
  fields->clear();
  size_t scratch_used = 0;
  size_t i = 0;
  while (true) {
    if (i < line.size() && line[i] == '"') {
      if (scratch_used == scratch->size()) scratch->emplace_back();
      std::string& buf = (*scratch)[scratch_used++];
      buf.clear();
      ++i;
      while (true) {
        if (i >= line.size()) return false;  // unterminated quote
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            buf += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        buf += line[i++];
      }
      if (i < line.size() && line[i] != delimiter) return false;  // text after the closing quote
      fields->emplace_back(buf);
    } else {
      const size_t end = line.find(delimiter, i);
      const size_t stop = end == std::string_view::npos ? line.size() : end;
      fields->push_back(line.substr(i, stop - i));
      i = stop;
    }
    if (i >= line.size()) break;
    ++i;  // the delimiter
    if (i == line.size()) {
      fields->emplace_back();
      break;
    }
  }
  return true;
}

// Plausible RTLS times: 2000-01-01 .. 2100-01-01 UTC. A stray 0 or 1.2e29 would
// otherwise stretch the trace span and set every utilisation to ~0 (issue 17).
constexpr double kEarliestTime = 946684800.0, kLatestTime = 4102444800.0;

std::string CheckTime(double t) {
  if (t >= kEarliestTime && t < kLatestTime) return {};
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.6g", t);
  return std::string("time ") + buf + " s since 1970 is outside 2000-01-01 .. 2100-01-01 (epoch milliseconds expected)";
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

double RtlsTrace::StartTime() const {
  double t = std::numeric_limits<double>::infinity();
  for (const TagTrack& k : tracks) {
    if (!k.samples.empty()) t = std::min(t, k.samples.front().t);
  }
  return std::isfinite(t) ? t : 0.0;
}

double RtlsTrace::EndTime() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const TagTrack& k : tracks) {
    if (!k.samples.empty()) t = std::max(t, k.samples.back().t);
  }
  return std::isfinite(t) ? t : 0.0;
}

int64_t RtlsTrace::SampleCount() const {
  int64_t n = 0;
  for (const TagTrack& k : tracks) n += static_cast<int64_t>(k.samples.size());
  return n;
}

Status RtlsImportOptions::Check() const {
  if (columns.tag.empty() || columns.time.empty() || columns.x.empty() || columns.y.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "RTLS columns: every column name (tag, time, x, y) must be non-empty");
  }
  if (delimiter == '"' || delimiter == '\n' || delimiter == '\r') {
    return MakeError(ErrorCode::kInvalidArgument, "RTLS import: the delimiter cannot be a quote or a line break");
  }
  if (max_messages < 1) return MakeError(ErrorCode::kInvalidArgument, "RTLS import: max_messages must be >= 1");
  return Status::Ok();
}

Result<CsvColumns> ParseColumnSpec(std::string_view spec) {
  CsvColumns c;
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    const std::string_view item = Trim(spec.substr(start, end - start));
    start = end + 1;
    if (item.empty()) {
      if (end == spec.size()) break;
      continue;
    }
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == item.size()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "--columns: expected key=column (keys tag, time, x, y), got " + Quote(item));
    }
    const std::string_view key = Trim(item.substr(0, eq));
    const std::string value(Trim(item.substr(eq + 1)));
    if (key == "tag") c.tag = value;
    else if (key == "time") c.time = value;
    else if (key == "x") c.x = value;
    else if (key == "y") c.y = value;
    else return MakeError(ErrorCode::kInvalidArgument, "--columns: unknown key " + Quote(key) + " (expected tag, time, x or y)");
  }
  return c;
}

Result<double> ParseRtlsTimestamp(std::string_view s) {
  s = Trim(s);
  if (s.empty()) return MakeError(ErrorCode::kParse, "empty timestamp");
  const bool numeric = std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
  if (numeric) {
    double ms = 0.0;
    if (!ParseDouble(s, &ms)) return MakeError(ErrorCode::kParse, "expected epoch milliseconds, got " + Quote(s));
    return ms / 1000.0;
  }
  // YYYY-MM-DDTHH:MM:SS
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  const bool shape = s.size() >= 19 && s[4] == '-' && s[7] == '-' && (s[10] == 'T' || s[10] == ' ' || s[10] == 't') &&
                     s[13] == ':' && s[16] == ':' && ParseFixedInt(s, 0, 4, &year) && ParseFixedInt(s, 5, 2, &month) &&
                     ParseFixedInt(s, 8, 2, &day) && ParseFixedInt(s, 11, 2, &hour) &&
                     ParseFixedInt(s, 14, 2, &minute) && ParseFixedInt(s, 17, 2, &second);
  const auto bad = [&] {
    return MakeError(ErrorCode::kParse,
                     "expected an ISO 8601 time (YYYY-MM-DDTHH:MM:SS[.fff][Z|+hh:mm]) or epoch milliseconds, got " + Quote(s));
  };
  if (!shape) return bad();
  using namespace std::chrono;
  const year_month_day ymd{std::chrono::year{year}, std::chrono::month{static_cast<unsigned>(month)},
                           std::chrono::day{static_cast<unsigned>(day)}};
  if (!ymd.ok() || hour > 23 || minute > 59 || second > 60) {
    return MakeError(ErrorCode::kParse, "not a valid calendar date and time: " + Quote(s));
  }
  size_t i = 19;
  double fraction = 0.0;
  if (i < s.size() && (s[i] == '.' || s[i] == ',')) {
    double scale = 0.1;
    size_t digits = 0;
    for (++i; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i, ++digits) {
      fraction += scale * (s[i] - '0');
      scale *= 0.1;
    }
    if (digits == 0) return bad();
  }
  int offset_s = 0;
  if (i < s.size()) {
    if ((s[i] == 'Z' || s[i] == 'z') && i + 1 == s.size()) {
      ++i;
    } else if (s[i] == '+' || s[i] == '-') {
      const int sign = s[i] == '+' ? 1 : -1;
      int oh = 0, om = 0;
      if (ParseFixedInt(s, i + 1, 2, &oh) && i + 3 == s.size()) {
        om = 0;
      } else if (!(ParseFixedInt(s, i + 1, 2, &oh) &&
                   ((s.size() == i + 6 && s[i + 3] == ':' && ParseFixedInt(s, i + 4, 2, &om)) ||
                    (s.size() == i + 5 && ParseFixedInt(s, i + 3, 2, &om))))) {
        return bad();
      }
      if (oh > 23 || om > 59) return bad();
      offset_s = sign * (oh * 3600 + om * 60);
    } else {
      return bad();
    }
  }
  const double days = static_cast<double>(sys_days{ymd}.time_since_epoch().count());
  return days * 86400.0 + hour * 3600.0 + minute * 60.0 + second + fraction - offset_s;
}

std::string FormatIsoTimestamp(double t) {
  using namespace std::chrono;
  const double total_ms_d = std::round(t * 1000.0);
  const auto total_ms = static_cast<int64_t>(total_ms_d);
  int64_t ms = total_ms % 1000;
  int64_t secs = total_ms / 1000;
  if (ms < 0) {
    ms += 1000;
    --secs;
  }
  int64_t days = secs / 86400;
  int64_t rem = secs % 86400;
  if (rem < 0) {
    rem += 86400;
    --days;
  }
  const year_month_day ymd{sys_days{std::chrono::days{days}}};
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%04d-%02u-%02uT%02d:%02d:%02d.%03dZ", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()), static_cast<int>(rem / 3600),
                static_cast<int>(rem / 60 % 60), static_cast<int>(rem % 60), static_cast<int>(ms));
  return buf;
}

namespace {

// A CSV trace read line by line: the header names the columns, every later row
// is a sample or a malformed row for the TraceBuilder. Feeding lines one at a
// time lets a file be read in pieces (LoadRtlsTrace) as well as from memory.
class CsvTraceReader {
 public:
  CsvTraceReader(const std::string& source, const RtlsImportOptions& options)
      : source_(source), options_(options), builder_(source, options) {}

  // One line without its '\n' (a trailing '\r' is dropped). Errors: a header
  // that cannot be read (the import stops there).
  Status AddLine(std::string_view line) {
    ++line_no_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (Trim(line).empty() || line.front() == '#') return Status::Ok();
    if (!SplitCsvLine(line, options_.delimiter, &fields_, &scratch_)) {
      if (!have_header_) return MakeError(ErrorCode::kParse, Where(": header: unbalanced quotes"));
      builder_.Malformed("line " + std::to_string(line_no_), "unbalanced quotes");
      return Status::Ok();
    }
    if (!have_header_) return ReadHeader();
    AddRow("line " + std::to_string(line_no_));
    return Status::Ok();
  }

  Result<RtlsTrace> Finish() {
    if (!have_header_) return MakeError(ErrorCode::kParse, source_ + ": empty trace: no header row");
    return builder_.Finish();
  }

 private:
  std::string Where(const std::string& what) const { return source_ + ":" + std::to_string(line_no_) + what; }

  // The header row: the four columns by name (the first of each name), all required.
  Status ReadHeader() {
    have_header_ = true;
    const CsvColumns& names = options_.columns;
    for (size_t i = 0; i < fields_.size(); ++i) {
      const std::string_view name = Trim(fields_[i]);
      const int ii = static_cast<int>(i);
      if (name == names.tag && col_tag_ < 0) col_tag_ = ii;
      if (name == names.time && col_time_ < 0) col_time_ = ii;
      if (name == names.x && col_x_ < 0) col_x_ = ii;
      if (name == names.y && col_y_ < 0) col_y_ = ii;
    }
    std::string missing;
    const auto need = [&](int col, const std::string& name, const char* role) {
      if (col < 0) missing += std::string(missing.empty() ? "" : ", ") + role + " column '" + name + "'";
    };
    need(col_tag_, names.tag, "tag");
    need(col_time_, names.time, "time");
    need(col_x_, names.x, "x");
    need(col_y_, names.y, "y");
    if (!missing.empty()) {
      std::string header;
      for (const auto& f : fields_) header += (header.empty() ? "" : ",") + std::string(Trim(f));
      return MakeError(ErrorCode::kParse, Where(": header: missing " + missing + " (the header has: " + header +
                                                "; name the columns with --columns tag=..,time=..,x=..,y=..)"));
    }
    header_fields_ = fields_.size();
    return Status::Ok();
  }

  std::string_view Field(int col) const { return fields_[static_cast<size_t>(col)]; }

  // A data row: a sample, or a malformed row naming the field that is wrong.
  void AddRow(const std::string& where) {
    const CsvColumns& names = options_.columns;
    // Every row has the header's field count: an extra or missing field would shift the columns.
    if (fields_.size() != header_fields_) {
      return builder_.Malformed(where, "expected " + std::to_string(header_fields_) + " fields as in the header, got " +
                                           std::to_string(fields_.size()));
    }
    const std::string_view tag = Trim(Field(col_tag_));
    if (tag.empty()) return builder_.Malformed(where, "column " + names.tag + ": empty tag id");
    const Result<double> t = ParseRtlsTimestamp(Field(col_time_));
    if (!t.ok()) return builder_.Malformed(where, "column " + names.time + ": " + t.error().message);
    if (const std::string bad_time = CheckTime(*t); !bad_time.empty()) {
      return builder_.Malformed(where, "column " + names.time + ": " + bad_time);
    }
    double x = 0.0, y = 0.0;
    if (!ParseDouble(Field(col_x_), &x)) {
      return builder_.Malformed(where, "column " + names.x + ": expected a finite number in metres, got " +
                                           Quote(Field(col_x_)));
    }
    if (!ParseDouble(Field(col_y_), &y)) {
      return builder_.Malformed(where, "column " + names.y + ": expected a finite number in metres, got " +
                                           Quote(Field(col_y_)));
    }
    builder_.Add(tag, *t, x, y);
  }

  const std::string source_;
  const RtlsImportOptions& options_;
  TraceBuilder builder_;
  std::vector<std::string_view> fields_;
  std::vector<std::string> scratch_;
  int col_tag_ = -1, col_time_ = -1, col_x_ = -1, col_y_ = -1;
  size_t header_fields_ = 0;
  bool have_header_ = false;
  int64_t line_no_ = 0;
};

}  // namespace

Result<RtlsTrace> ParseRtlsCsv(std::string_view text, const std::string& source, const RtlsImportOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  CsvTraceReader reader(source, options);
  size_t pos = 0;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 byte order mark
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    PS_RETURN_IF_ERROR(reader.AddLine(text.substr(pos, end - pos)));
    pos = end + 1;
  }
  return reader.Finish();
}

namespace {

void AddQuuppaObject(const nlohmann::json& o, const std::string& where, TraceBuilder* builder) {
  if (!o.is_object()) return builder->Malformed(where, "expected a position object");
  const auto id = o.find("tagId");
  if (id == o.end() || !id->is_string() || id->get_ref<const std::string&>().empty()) {
    return builder->Malformed(where, "tagId: expected a non-empty string");
  }
  const auto loc = o.find("location");
  if (loc == o.end() || !loc->is_array() || loc->size() < 2 || !(*loc)[0].is_number() || !(*loc)[1].is_number()) {
    return builder->Malformed(where, "location: expected [x, y(, z)] in metres");
  }
  const double x = (*loc)[0].get<double>(), y = (*loc)[1].get<double>();
  if (!std::isfinite(x) || !std::isfinite(y)) return builder->Malformed(where, "location: not finite");
  const auto ts = o.find("locationTS");
  if (ts == o.end() || !ts->is_number()) return builder->Malformed(where, "locationTS: expected epoch milliseconds");
  if (const std::string bad = CheckTime(ts->get<double>() / 1000.0); !bad.empty()) {
    return builder->Malformed(where, "locationTS: " + bad);
  }
  builder->Add(id->get_ref<const std::string&>(), ts->get<double>() / 1000.0, x, y);
}

}  // namespace

Result<RtlsTrace> ParseQuuppaJson(std::string_view text, const std::string& source, const RtlsImportOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  TraceBuilder builder(source, options);
  size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return MakeError(ErrorCode::kParse, source + ": empty trace");
  // A whole document (array, or object with "tags") if it parses as one; else JSON Lines.
  nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (!doc.is_discarded() && (doc.is_array() || (doc.is_object() && doc.contains("tags")))) {
    const nlohmann::json& arr = doc.is_array() ? doc : doc["tags"];
    const std::string prefix = doc.is_array() ? "element " : "tags[";
    if (!arr.is_array()) return MakeError(ErrorCode::kParse, source + ": tags: expected an array");
    for (size_t i = 0; i < arr.size(); ++i) {
      AddQuuppaObject(arr[i], doc.is_array() ? prefix + std::to_string(i) : prefix + std::to_string(i) + "]", &builder);
    }
    return builder.Finish();
  }
  int64_t line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::string where = "line " + std::to_string(line_no);
    nlohmann::json o = nlohmann::json::parse(line.begin(), line.end(), nullptr, false);
    if (o.is_discarded()) {
      builder.Malformed(where, "not valid JSON");
      continue;
    }
    AddQuuppaObject(o, where, &builder);
  }
  return builder.Finish();
}

namespace {

// The CSV file in pieces: complete lines go to the reader, the rest of a piece
// waits for the next one.
Result<RtlsTrace> LoadRtlsCsvStreaming(const std::filesystem::path& path, const RtlsImportOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  std::ifstream in(path, std::ios::binary);
  if (!in) return MakeError(ErrorCode::kIo, path.string() + ": cannot open: " + std::strerror(errno));
  std::error_code ec;
  const auto total = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  CsvTraceReader reader(path.string(), options);
  constexpr size_t kPiece = 4u << 20;
  std::string buffer;
  int64_t read = 0;
  bool first = true;
  while (in) {
    const size_t keep = buffer.size();
    buffer.resize(keep + kPiece);
    in.read(buffer.data() + keep, static_cast<std::streamsize>(kPiece));
    const auto got = static_cast<size_t>(in.gcount());
    buffer.resize(keep + got);
    read += static_cast<int64_t>(got);
    if (in.bad()) return MakeError(ErrorCode::kIo, path.string() + ": read failed");
    std::string_view text(buffer);
    if (first && text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
    first = false;
    const bool eof = !in;
    size_t pos = 0;
    while (pos < text.size()) {
      const size_t end = text.find('\n', pos);
      if (end == std::string_view::npos && !eof) break;  // an incomplete line: wait for the next piece
      const size_t stop = end == std::string_view::npos ? text.size() : end;
      PS_RETURN_IF_ERROR(reader.AddLine(text.substr(pos, stop - pos)));
      pos = stop + 1;
    }
    buffer.erase(0, std::min(buffer.size(), pos + (buffer.size() - text.size())));
    if (options.progress) options.progress(read, ec ? read : total);
  }
  return reader.Finish();
}

}  // namespace

Result<RtlsTrace> LoadRtlsTrace(const std::filesystem::path& path, const RtlsImportOptions& options) {
  if (options.format == RtlsFormat::kCsv) return LoadRtlsCsvStreaming(path, options);
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return options.format == RtlsFormat::kCsv ? ParseRtlsCsv(*text, path.string(), options)
                                             : ParseQuuppaJson(*text, path.string(), options);
}

std::string DescribeImport(const ImportReport& r) {
  std::ostringstream out;
  out << r.source << ": " << r.rows << " rows, " << r.samples << " samples kept, " << r.duplicates
      << " duplicates removed, " << r.out_of_order << " out of order (sorted), " << r.malformed << " malformed skipped";
  return out.str();
}

}  // namespace plantshadow
