#include "plantshadow/flow/flow_truth.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace plantshadow {
namespace {

constexpr std::string_view kHeader = "kind,tag_id,facility_or_from,to,start,end,duration_s,length_m,speed_m_s";
constexpr size_t kMaxProblems = 10;

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool ParseNumber(std::string_view s, double* value) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(*value);
}

void Note(TruthComparison* c, const std::string& problem) {
  if (c->problems.size() < kMaxProblems) c->problems.push_back(problem);
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), format, a, b, c);
  return buf;
}

// The worst error of a matched visit's start, end and duration; a truncated side
// is not compared (a truncated true visit must be reported truncated there).
double VisitError(const Visit& v, const TrueVisit& t, TruthComparison* c) {
  const bool cut = t.start_truncated || t.end_truncated;
  c->true_truncated += cut;
  if (cut) {
    const bool flagged = (!t.start_truncated || v.start_truncated) && (!t.end_truncated || v.end_truncated);
    c->truncation_found += flagged;
    c->truncation_missed += !flagged;
  }
  double e = 0.0;
  if (!t.start_truncated) e = std::max(e, std::abs(v.dwell_start - t.start));
  if (!t.end_truncated) e = std::max(e, std::abs(v.dwell_end - t.end));
  if (!cut) e = std::max(e, std::abs(v.Dwell() - (t.end - t.start)));
  return e;
}

double UnionLength(std::vector<std::pair<double, double>> iv) {
  std::sort(iv.begin(), iv.end());
  double busy = 0.0, a = 0.0, b = -std::numeric_limits<double>::infinity();
  for (const auto& [s, e] : iv) {
    if (s > b) {
      if (std::isfinite(b)) busy += b - a;
      a = s;
      b = e;
    } else {
      b = std::max(b, e);
    }
  }
  return std::isfinite(b) ? busy + b - a : busy;
}

std::vector<UtilisationMatch> UtilisationOf(const FlowResult& flow, const FlowTruth& truth) {
  const double span = flow.Span();
  if (!(span > 0.0)) return {};
  // A true visit counts while its tag reported (a truncated first or last visit
  // is busy only from the tag's first sample: nothing else can be seen).
  std::map<std::string, std::pair<double, double>> seen;
  for (const ProductFlow& p : flow.products) seen[p.tag] = {p.first_seen, p.last_seen};
  std::map<std::string, std::vector<std::pair<double, double>>> busy;
  for (const TrueVisit& v : truth.visits) {
    const auto it = seen.find(v.tag);
    if (it == seen.end()) continue;
    const double a = std::max(v.start, it->second.first), b = std::min(v.end, it->second.second);
    if (b > a) busy[v.facility_id].emplace_back(a, b);
  }
  std::map<std::string, int> true_visits;
  for (const TrueVisit& v : truth.visits) ++true_visits[v.facility_id];
  std::vector<UtilisationMatch> out;
  for (const FacilityFlow& f : flow.facilities) {
    const auto it = busy.find(f.id);
    const double truth_u = it == busy.end() ? 0.0 : UnionLength(it->second) / span;
    out.push_back({f.id, f.utilisation, truth_u, f.visits, true_visits[f.id]});
  }
  return out;
}

}  // namespace

Result<FlowTruth> ParseFlowTruthCsv(std::string_view text, const std::string& source) {
  FlowTruth truth;
  size_t pos = 0;
  int line_no = 0;
  bool header = false;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (!header) {
      if (line != kHeader) return MakeError(ErrorCode::kParse, where + "expected the header " + std::string(kHeader));
      header = true;
      continue;
    }
    const std::vector<std::string_view> f = Split(line);
    if (f.size() != 9) {
      return MakeError(ErrorCode::kParse, where + "expected 9 columns, got " + std::to_string(f.size()));
    }
    if (f[1].empty()) return MakeError(ErrorCode::kParse, where + "column tag_id: empty");
    if (f[2].empty()) return MakeError(ErrorCode::kParse, where + "column facility_or_from: empty");
    Result<double> start = ParseRtlsTimestamp(f[4]);
    if (!start.ok()) return MakeError(ErrorCode::kParse, where + "column start: " + start.error().message);
    Result<double> stop = ParseRtlsTimestamp(f[5]);
    if (!stop.ok()) return MakeError(ErrorCode::kParse, where + "column end: " + stop.error().message);
    if (!(*stop >= *start)) return MakeError(ErrorCode::kParse, where + "end is before start");
    if (f[0] == "visit") {
      truth.visits.push_back({std::string(f[1]), std::string(f[2]), *start, *stop});
    } else if (f[0] == "transport") {
      if (f[3].empty()) return MakeError(ErrorCode::kParse, where + "column to: empty");
      TrueTransport t{std::string(f[1]), std::string(f[2]), std::string(f[3]), *start, *stop, 0.0, 0.0};
      if (!ParseNumber(f[7], &t.length) || !(t.length > 0.0)) {
        return MakeError(ErrorCode::kParse, where + "column length_m: expected a length > 0 in metres, got '" +
                                                std::string(f[7]) + "'");
      }
      if (!ParseNumber(f[8], &t.speed) || !(t.speed > 0.0)) {
        return MakeError(ErrorCode::kParse, where + "column speed_m_s: expected a speed > 0 in m/s, got '" +
                                                std::string(f[8]) + "'");
      }
      truth.transports.push_back(std::move(t));
    } else {
      return MakeError(ErrorCode::kParse,
                       where + "column kind: expected visit or transport, got '" + std::string(f[0]) + "'");
    }
  }
  if (!header) return MakeError(ErrorCode::kParse, source + ": empty (expected the header " + std::string(kHeader) + ")");
  return truth;
}

FlowTruth TruthOf(const SimulatedTrace& sim) { return {sim.visits, sim.transports}; }

namespace {

// The truth of one tag, in the order the comparison walks it.
struct TruthOfTag {
  std::vector<const TrueVisit*> visits;          // by start time
  std::vector<const TrueTransport*> transports;
};

std::map<std::string, TruthOfTag> TruthByTag(const FlowTruth& truth) {
  std::map<std::string, TruthOfTag> by_tag;
  for (const TrueVisit& v : truth.visits) by_tag[v.tag].visits.push_back(&v);
  for (auto& [tag, t] : by_tag) {
    std::sort(t.visits.begin(), t.visits.end(), [](const TrueVisit* a, const TrueVisit* b) { return a->start < b->start; });
  }
  for (const TrueTransport& t : truth.transports) by_tag[t.tag].transports.push_back(&t);
  return by_tag;
}

// Matches the found visits of `p` to its true visits in time order (same
// facility, overlapping in time) and scores each match's dwell. Returns, per
// found visit, the index of its true visit or -1 (invented).
std::vector<int> MatchVisits(const ProductFlow& p, const TruthOfTag& truth, const TruthTolerances& tol,
                             TruthComparison* c) {
  const std::vector<const TrueVisit*>& tv = truth.visits;
  std::vector<int> match(p.visits.size(), -1);
  size_t next = 0;  // true visits before `next` are used or passed
  for (size_t k = 0; k < p.visits.size(); ++k) {
    const Visit& v = p.visits[k];
    for (size_t j = next; j < tv.size(); ++j) {
      if (tv[j]->facility_id == v.facility_id && v.dwell_start <= tv[j]->end && tv[j]->start <= v.dwell_end) {
        match[k] = static_cast<int>(j);
        next = j + 1;
        break;
      }
    }
    if (match[k] < 0) {
      ++c->invented_visits;
      Note(c, p.tag + ": invented visit at " + v.facility_id + " " + FormatIsoTimestamp(v.dwell_start));
      continue;
    }
    ++c->matched_visits;
    const TrueVisit& t = *tv[static_cast<size_t>(match[k])];
    const double e = VisitError(v, t, c);
    c->worst_dwell_error = std::max(c->worst_dwell_error, e);
    c->dwell_within_wide += e <= tol.wide_time_s;
    if (e > tol.time_s) {
      ++c->dwell_over;
      Note(c, p.tag + " at " + t.facility_id + ": dwell" +
                  Format(" %+.2f s at the start, %+.2f s at the end", v.dwell_start - t.start, v.dwell_end - t.end));
    }
  }
  return match;
}

// Scores the found transport `x` against its true transport `t`: duration and speed.
void ScoreTransport(const std::string& tag, const Transport& x, const TrueTransport& t, const TruthTolerances& tol,
                    TruthComparison* c) {
  const std::string name = tag + " " + t.from_id + "->" + t.to_id;
  ++c->matched_transports;
  c->transport_matches.push_back({name, x.start - t.start, x.end - t.end, t.end - t.start, x.Duration(), t.length,
                                  x.path_length, t.speed, x.speed, x.speed_known});
  const double e = std::abs(x.Duration() - (t.end - t.start));
  c->worst_transport_error = std::max(c->worst_transport_error, e);
  if (e > tol.time_s) {
    ++c->transport_over;
    Note(c, name + Format(": transport %.2f s, true %.2f s", x.Duration(), t.end - t.start));
  }
  const double es = x.speed_known ? std::abs(x.speed / t.speed - 1.0) : std::numeric_limits<double>::infinity();
  c->worst_speed_error = std::max(c->worst_speed_error, es);
  if (t.length >= tol.long_hop_m) {
    ++c->long_hops;
    c->long_hop_speed_ok += es <= tol.speed_fraction;
  }
  if (!(es <= tol.speed_fraction)) {
    ++c->speed_over;
    Note(c, x.speed_known ? name + Format(": speed %.3f m/s, true %.3f m/s", x.speed, t.speed) : name + ": speed unknown");
  }
}

// The transports of `p` between two consecutive matched visits, each scored
// against the true transport between the same two true visits.
void ScoreTransports(const ProductFlow& p, const TruthOfTag& truth, const std::vector<int>& match,
                     const TruthTolerances& tol, TruthComparison* c) {
  for (size_t k = 0; k < p.transports.size() && k + 1 < p.visits.size(); ++k) {
    if (match[k] < 0 || match[k + 1] != match[k] + 1) continue;
    const TrueVisit& from = *truth.visits[static_cast<size_t>(match[k])];
    const TrueVisit& to = *truth.visits[static_cast<size_t>(match[k + 1])];
    for (const TrueTransport* t : truth.transports) {
      if (t->from_id == from.facility_id && t->to_id == to.facility_id && t->start == from.end && t->end == to.start) {
        ScoreTransport(p.tag, p.transports[k], *t, tol, c);
        break;
      }
    }
  }
}

}  // namespace

TruthComparison CompareWithTruth(const FlowResult& flow, const FlowTruth& truth, const TruthTolerances& tol) {
  TruthComparison c;
  c.true_visits = static_cast<int>(truth.visits.size());
  c.true_transports = static_cast<int>(truth.transports.size());
  std::map<std::string, TruthOfTag> by_tag = TruthByTag(truth);
  for (const ProductFlow& p : flow.products) {
    c.found_visits += static_cast<int>(p.visits.size());
    const TruthOfTag& tag_truth = by_tag[p.tag];
    const std::vector<int> match = MatchVisits(p, tag_truth, tol, &c);
    ScoreTransports(p, tag_truth, match, tol, &c);
  }
  c.utilisation = UtilisationOf(flow, truth);
  for (const UtilisationMatch& u : c.utilisation) {
    c.worst_utilisation_error = std::max(c.worst_utilisation_error, std::abs(u.found - u.truth));
  }
  c.missing_visits = c.true_visits - c.matched_visits;
  if (c.missing_visits > 0) Note(&c, std::to_string(c.missing_visits) + " true visits not found");
  if (c.matched_transports < c.true_transports) {
    Note(&c, std::to_string(c.true_transports - c.matched_transports) + " true transports not found");
  }
  return c;
}

std::string TruthComparisonTable(const FlowResult& flow, const FlowTruth& truth, const TruthComparison& c,
                                 const TruthTolerances& tol) {
  struct Sums {
    int visits = 0;
    double dwell = 0.0;
  };
  std::map<std::string, Sums> true_of;
  for (const TrueVisit& v : truth.visits) {
    ++true_of[v.facility_id].visits;
    true_of[v.facility_id].dwell += v.end - v.start;
  }
  std::string out = "against the truth      visits found/true   mean dwell found/true\n";
  char buf[200];
  for (const FacilityFlow& f : flow.facilities) {
    const Sums& t = true_of[f.id];
    if (f.visits == 0 && t.visits == 0) continue;
    std::snprintf(buf, sizeof(buf), "  %-20s %6d / %-6d %10.1f s / %.1f s\n", f.id.c_str(), f.visits, t.visits,
                  f.mean_dwell, t.visits > 0 ? t.dwell / t.visits : 0.0);
    out += buf;
  }
  std::snprintf(buf, sizeof(buf), "  visits: %d of %d found, %d invented\n", c.matched_visits, c.true_visits,
                c.invented_visits);
  out += buf;
  std::snprintf(buf, sizeof(buf), "  dwell: worst error %.2f s (tolerance %.0f s)\n", c.worst_dwell_error, tol.time_s);
  out += buf;
  std::snprintf(buf, sizeof(buf), "  transports: %d of %d found, worst time error %.2f s (tolerance %.0f s)\n",
                c.matched_transports, c.true_transports, c.worst_transport_error, tol.time_s);
  out += buf;
  std::snprintf(buf, sizeof(buf), "  speeds: worst error %.1f %% (tolerance %.0f %%)\n", 100.0 * c.worst_speed_error,
                100.0 * tol.speed_fraction);
  out += buf;
  out += c.Ok() ? "  every figure within its tolerance\n" : "  NOT within the tolerances:\n";
  for (const std::string& p : c.problems) out += "    " + p + "\n";
  return out;
}

}  // namespace plantshadow
