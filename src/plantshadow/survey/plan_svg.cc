#include "plantshadow/survey/plan_svg.h"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

class Plan {
 public:
  Plan(const Hall& hall, double ppm) : hall_(hall), ppm_(ppm) {}
  double X(double x) const { return margin_ + x * ppm_; }
  double Y(double y) const { return margin_ + (hall_.width - y) * ppm_; }
  double Width() const { return 2 * margin_ + hall_.length * ppm_ + legend_; }
  double Height() const { return 2 * margin_ + hall_.width * ppm_; }
  double LegendX() const { return 2 * margin_ + hall_.length * ppm_; }
  double ppm() const { return ppm_; }

 private:
  const Hall& hall_;
  double ppm_;
  double margin_ = 20.0;
  double legend_ = 260.0;
};

void Polygon(std::ostringstream& out, const Plan& p, const std::vector<Eigen::Vector2d>& pts, const char* style) {
  out << "<polygon points=\"";
  for (const auto& q : pts) out << p.X(q.x()) << ',' << p.Y(q.y()) << ' ';
  out << "\" style=\"" << style << "\"/>\n";
}

std::vector<Eigen::Vector2d> Footprint(const Facility& f, const PlanarPose& pose) {
  const Eigen::Vector3d size = f.shape.kind == Shape::Kind::kBox ? f.shape.size : Eigen::Vector3d(0.5, 0.5, 0.5);
  const Eigen::Vector3d origin = f.shape.kind == Shape::Kind::kBox ? f.shape.origin : Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> pts;
  for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const Eigen::Vector3d corner(origin.x() + sx * size.x() / 2, origin.y() + sy * size.y() / 2, 0.0);
    pts.push_back((pose * corner).head<2>());
  }
  return pts;
}

}  // namespace

std::string PlanSvg(const Plant& plant, const Shadow& shadow, const PlanSvgOptions& options) {
  const Plan p(plant.hall, options.pixels_per_metre);
  std::ostringstream out;
  out.precision(6);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << p.Width() << "\" height=\"" << p.Height()
      << "\" viewBox=\"0 0 " << p.Width() << ' ' << p.Height() << "\" font-family=\"sans-serif\">\n"
      << "<title>" << Escape(plant.name) << " — captured layout</title>\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << p.Width() << "\" height=\"" << p.Height() << "\" fill=\"white\"/>\n";
  Polygon(out, p, {{0, 0}, {plant.hall.length, 0}, {plant.hall.length, plant.hall.width}, {0, plant.hall.width}},
          "fill:#f4f4f4;stroke:#222;stroke-width:3");
  for (const auto& c : plant.hall.columns) {
    const Eigen::Vector2d h = c.size / 2;
    Polygon(out, p, {c.centre - h, {c.centre.x() + h.x(), c.centre.y() - h.y()}, c.centre + h,
                     {c.centre.x() - h.x(), c.centre.y() + h.y()}},
            "fill:#888;stroke:#444");
  }
  std::vector<std::string> missing;
  for (const Facility& f : plant.facilities) {
    const FacilityResult* r = shadow.FindFacility(f.id);
    if (!r || !r->found) {
      missing.push_back(f.id + " " + f.name);
      continue;
    }
    Polygon(out, p, Footprint(f, r->plant_from_facility), "fill:#cfe0f5;stroke:#2a5d9f;stroke-width:1.5");
    const Eigen::Vector3d m = r->plant_from_marker.position;
    out << "<rect x=\"" << p.X(m.x()) - 3 << "\" y=\"" << p.Y(m.y()) - 3
        << "\" width=\"6\" height=\"6\" fill=\"black\"><title>tag " << f.tag_id << "</title></rect>\n";
    // 3-sigma ellipse of (x, y), magnified.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(r->covariance.topLeftCorner<2, 2>());
    const Eigen::Vector2d axes = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt() * 3.0 * options.ellipse_scale * p.ppm();
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    const double angle = -RadToDeg(std::atan2(major.y(), major.x()));
    const Eigen::Vector3d c = r->plant_from_facility.position;
    out << "<ellipse cx=\"" << p.X(c.x()) << "\" cy=\"" << p.Y(c.y()) << "\" rx=\"" << std::max(axes(1), 0.5)
        << "\" ry=\"" << std::max(axes(0), 0.5) << "\" transform=\"rotate(" << angle << ' ' << p.X(c.x()) << ' '
        << p.Y(c.y()) << ")\" style=\"fill:none;stroke:#d62728;stroke-width:1.2\"/>\n";
    out << "<text x=\"" << p.X(c.x()) + 4 << "\" y=\"" << p.Y(c.y()) - 4 << "\" font-size=\"11\">" << Escape(f.id)
        << "<title>" << Escape(f.name) << ": x " << c.x() << " m, y " << c.y() << " m, yaw "
        << RadToDeg(r->plant_from_facility.yaw) << " deg, sigma_xy " << r->SigmaXy() * 1e3
        << " mm</title></text>\n";
  }
  for (const Landmark& l : plant.landmarks) {
    bool rejected = false;
    for (const auto& lr : shadow.landmarks) rejected = rejected || (lr.id == l.id && lr.rejected);
    const double x = p.X(l.position.x());
    const double y = p.Y(l.position.y());
    out << "<polygon points=\"" << x << ',' << y - 7 << ' ' << x - 6 << ',' << y + 5 << ' ' << x + 6 << ',' << y + 5
        << "\" style=\"fill:" << (rejected ? "#fff" : "#2ca02c") << ";stroke:#185c18\"><title>landmark "
        << Escape(l.id) << (rejected ? " (rejected)" : "") << "</title></polygon>\n";
    if (rejected)
      out << "<path d=\"M" << x - 7 << ',' << y - 7 << " L" << x + 7 << ',' << y + 7 << " M" << x + 7 << ',' << y - 7
          << " L" << x - 7 << ',' << y + 7 << "\" stroke=\"#d62728\" stroke-width=\"2\"/>\n";
  }
  const Eigen::Vector3d cam = shadow.plant_from_camera.translation;
  out << "<circle cx=\"" << p.X(cam.x()) << "\" cy=\"" << p.Y(cam.y())
      << "\" r=\"7\" style=\"fill:#ff7f0e;stroke:#000\"><title>camera at z " << cam.z() << " m</title></circle>\n";
  double ly = 30;
  const double lx = p.LegendX();
  auto line = [&](const std::string& text) {
    out << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-size=\"12\">" << Escape(text) << "</text>\n";
    ly += 16;
  };
  line(plant.name);
  line("captured " + shadow.captured_at);
  line("method " + shadow.method + ", strategy " + shadow.strategy);
  line("blue: facility footprint, black: mark");
  line("red: 3-sigma ellipse x" + std::to_string(static_cast<int>(options.ellipse_scale)));
  line("green triangle: landmark; orange: camera");
  if (!missing.empty()) {
    line("not seen:");
    for (const auto& m : missing) line("  " + m);
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace plantshadow
