// Floors of a real hall: the flatness limits of DIN 18202 Table 3, the virtual
// camera's floor (a seeded smooth height field within such a limit), and what
// the plant file says the user knows about the floor (a tolerance, or surveyed
// heights that are interpolated). docs/plant-file.md, sections `floor:` and
// `simulation.floor`.
//
// DIN 18202:2019-07, Table 3 ("Ebenheitstoleranzen"), limits of the Stichmaß
// (the gap under a straightedge laid on two points a measuring distance d
// apart), in mm at d = 0.1 / 1 / 4 / 10 / 15 m:
//   row 3, finished floors (screeds, floor coverings):         2 / 4 / 10 / 12 / 15
//   row 4, as row 3 with increased requirements:               1 / 3 /  9 / 12 / 15
// (the table as reprinted in the ZDB's "Handbuch für das Estrich- und
// Belaggewerbe", Tabelle 3 "Ebenheitstoleranzen (aus DIN 18202 erweiterte
// Tabelle)"; values between the points are interpolated linearly, as the
// standard says; beyond 15 m the 15 m value holds).
//
// Truth (FloorField): h(x, y) = s * sum_k a_k cos(k_k . (x, y) + phi_k) - mean,
// 48 plane waves of wavelengths 1.5 m .. 1.5 x the hall (log-uniform, amplitude
// proportional to the wavelength, directions and phases uniform), drawn from
// the seed; s is chosen so that the worst Stichmaß over sampled chords of every
// tabled distance that fits in the hall, and the field's whole range over the
// hall against twice the 15 m limit, are at most `fill` times their limit. The
// mean over the hall is 0: half the floor lies below the nominal z = 0.
//
// Knowledge (FloorKnowledge::PriorAt): the height the plan assumes at (x, y) and
// its σ:
//   nothing surveyed:  0 ± σ, σ = the stated `sigma`, else half the row's 15 m
//                      limit (7.5 mm for rows 3 and 4: the largest allowed step
//                      taken as 2σ), 0 for `flat`;
//   a surveyed grid:   bilinear between the four nodes, σ² = σ_survey² +
//                      (limit(spacing) / 2)² (a node's neighbours are `spacing`
//                      apart; outside the grid the nearest edge, with the
//                      distance to it added to the spacing);
//   surveyed points:   inverse-distance weights (power 2), σ² = σ_survey² +
//                      (limit(2 d) / 2)² with d the distance to the nearest point.
// With `sigma` stated and a survey, `sigma` replaces the row's limit term.
// Preconditions of the functions: finite inputs (PS_CHECK); the plant file
// reader refuses bad input with file:line: field messages.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace plantshadow {

enum class FloorTolerance { kFlat, kDin18202Row3, kDin18202Row4 };

const char* ToString(FloorTolerance tolerance);  // "flat" | "din18202-row3" | "din18202-row4"
std::optional<FloorTolerance> ParseFloorTolerance(const std::string& name);
std::vector<std::string> FloorToleranceNames();

// The Stichmaß limit in metres at a measuring distance in metres (0 for kFlat).
double FlatnessLimit(FloorTolerance tolerance, double distance);

// The virtual camera's floor (simulation.floor).
struct FloorTruthSpec {
  FloorTolerance tolerance = FloorTolerance::kFlat;
  unsigned seed = 1;
  double fill = 0.85;  // the worst sampled Stichmaß as a fraction of the limit, (0, 1]
};

class FloorField {
 public:
  FloorField() = default;  // flat
  static FloorField Make(const FloorTruthSpec& spec, double length, double width);
  double HeightAt(double x, double y) const;
  // The largest sampled Stichmaß / limit over the tabled distances (0 when flat).
  double WorstLimitRatio() const { return worst_ratio_; }

 private:
  struct Wave {
    Eigen::Vector2d k;
    double phase = 0.0;
    double amplitude = 0.0;
  };
  double RawHeight(const Eigen::Vector2d& p) const;
  std::vector<Wave> waves_;
  double scale_ = 0.0;
  double offset_ = 0.0;
  double worst_ratio_ = 0.0;
};

// A levelled grid: heights[j * nx + i] at (x0 + i * spacing, y0 + j * spacing).
struct FloorGrid {
  double x0 = 0.0;
  double y0 = 0.0;
  double spacing = 1.0;
  int nx = 0;
  int ny = 0;
  std::vector<double> heights;
};

struct FloorHeightPrior {
  double height = 0.0;  // metres, plant z
  double sigma = 0.0;   // metres
};

// What the plant file states (`floor:`).
struct FloorKnowledge {
  FloorTolerance tolerance = FloorTolerance::kDin18202Row3;
  std::optional<double> sigma;  // a stated σ of the floor height, instead of the row's
  double survey_sigma = 0.002;  // metres, of every surveyed height
  std::vector<Eigen::Vector3d> survey_points;
  std::optional<FloorGrid> survey_grid;

  bool Surveyed() const { return survey_grid.has_value() || !survey_points.empty(); }
  FloorHeightPrior PriorAt(double x, double y) const;
  // The largest |floor height| the knowledge allows (plant check: how far below
  // z = 0 a facility may stand): max |surveyed height| plus 3 σ of the unsurveyed prior.
  double DepthAllowance() const;
};

}  // namespace plantshadow
