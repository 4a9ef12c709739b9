// A flow analysis against a known truth (a simulated trace's, or the shipped
// sample's truth file): the issue-7 acceptance rule in one place, for the tests,
// the benchmark and `plantshadow demo`.
//
// Matching, per tag: found visit v matches true visit w when both name the same
// facility and their intervals [dwell_start, dwell_end] overlap; each true visit
// is matched at most once, in time order. Found visits without a match are
// invented, true visits without one are missing. A found transport between two
// found visits that match consecutive true visits of the tag is compared with
// the true transport between them; any other transport is unmatched.
// Tolerances (issue 7): dwell start, end and duration and transport duration
// within +-time_s; transport speed within +-speed_fraction of the true speed
// (a transport whose speed is unknown fails). A true visit that is truncated
// (the tag reported only after its start or until before its end) must be
// reported truncated on that side (else it counts in truncation_missed); its
// error is taken on the other side only. Issue 18's figures: the share of
// matched visits within time_s and within wide_time_s, of matched transports
// within time_s, of matched transports of true length >= long_hop_m within
// speed_fraction, and the worst utilisation error per facility (busy = union
// of the true dwell intervals while their tag reported, over the trace span).
// Truth CSV (SimulationTruthToCsv, trace_sim.h):
//   kind,tag_id,facility_or_from,to,start,end,duration_s,length_m,speed_m_s
//   visit,P001,RC1,,2025-12-12T12:00:00.000Z,2025-12-12T12:01:53.427Z,113.427,,
//   transport,P001,RC1,CH1,<start>,<end>,12.343,9.876,0.8001
// Errors: a malformed row, named by its line and column.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/trace_sim.h"

namespace plantshadow {

struct FlowTruth {
  std::vector<TrueVisit> visits;
  std::vector<TrueTransport> transports;
};

Result<FlowTruth> ParseFlowTruthCsv(std::string_view text, const std::string& source);
FlowTruth TruthOf(const SimulatedTrace& sim);

struct TruthTolerances {
  double time_s = 2.0;
  double speed_fraction = 0.05;
  double wide_time_s = 5.0;
  double long_hop_m = 5.0;
};

// One matched transport against its truth (for diagnosis: which part of the
// speed is off, the times or the length).
struct TransportMatch {
  std::string name;                       // "P001 RC1->CH1"
  double start_error = 0.0, end_error = 0.0;  // s, found - true
  double true_duration = 0.0, found_duration = 0.0;
  double true_length = 0.0, found_length = 0.0;  // m, found = path_length
  double true_speed = 0.0, found_speed = 0.0;    // m/s
  bool speed_known = false;
};

// One facility's utilisation, found and true (fractions of the trace span).
struct UtilisationMatch {
  std::string id;
  double found = 0.0, truth = 0.0;
  int found_visits = 0, true_visits = 0;
};

struct TruthComparison {
  int true_visits = 0, found_visits = 0, matched_visits = 0, missing_visits = 0, invented_visits = 0;
  int true_transports = 0, matched_transports = 0;
  int dwell_over = 0;      // matched visits with start, end or duration off by > time_s
  int transport_over = 0;  // matched transports with a duration off by > time_s
  int speed_over = 0;      // matched transports with a speed off by > speed_fraction (or unknown)
  double worst_dwell_error = 0.0;      // s, over start, end and duration
  double worst_transport_error = 0.0;  // s
  double worst_speed_error = 0.0;      // fraction
  int dwell_within_wide = 0;           // matched visits with every error <= wide_time_s
  int long_hops = 0, long_hop_speed_ok = 0;
  int true_truncated = 0, truncation_found = 0, truncation_missed = 0;
  double worst_utilisation_error = 0.0;  // fraction (0.01 = 1 percentage point)
  std::vector<std::string> problems;   // the first few, for people
  std::vector<TransportMatch> transport_matches;   // every matched transport
  std::vector<UtilisationMatch> utilisation;       // per facility of the flow result

  bool Ok() const {
    return missing_visits == 0 && invented_visits == 0 && matched_transports == true_transports && dwell_over == 0 &&
           transport_over == 0 && speed_over == 0;
  }
};

TruthComparison CompareWithTruth(const FlowResult& flow, const FlowTruth& truth, const TruthTolerances& tolerances);

// A few lines for the terminal: per facility visits and mean dwell found/true,
// then the worst errors against the tolerances and the verdict.
std::string TruthComparisonTable(const FlowResult& flow, const FlowTruth& truth, const TruthComparison& comparison,
                                 const TruthTolerances& tolerances);

}  // namespace plantshadow
