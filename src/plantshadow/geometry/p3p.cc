#include "plantshadow/geometry/p3p.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/umeyama.h"

namespace plantshadow {
namespace {

// Real roots of c4 v^4 + c3 v^3 + c2 v^2 + c1 v + c0 (c4 != 0) from the
// companion matrix; imaginary parts up to `imag_tol` are taken as real (near a
// double root), the polishing step decides.
int RealQuarticRoots(const double c[5], double roots[4]) {
  if (std::abs(c[4]) < 1e-300) return 0;
  Eigen::Matrix4d comp = Eigen::Matrix4d::Zero();
  comp(1, 0) = comp(2, 1) = comp(3, 2) = 1.0;
  for (int i = 0; i < 4; ++i) comp(i, 3) = -c[i] / c[4];
  const Eigen::EigenSolver<Eigen::Matrix4d> es(comp, false);
  if (es.info() != Eigen::Success) return 0;
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> r = es.eigenvalues()(i);
    if (std::abs(r.imag()) <= 1e-3 * std::max(1.0, std::abs(r.real()))) roots[n++] = r.real();
  }
  return n;
}

}  // namespace

std::vector<Rigid3d> SolveP3P(const std::array<Eigen::Vector3d, 3>& f, const std::array<Eigen::Vector3d, 3>& x) {
  for (const auto& fi : f) PS_CHECK(std::abs(fi.norm() - 1.0) < 1e-9, "P3P bearings must be unit vectors");
  std::vector<Rigid3d> out;
  const double a2 = (x[1] - x[2]).squaredNorm();
  const double b2 = (x[0] - x[2]).squaredNorm();
  const double c2 = (x[0] - x[1]).squaredNorm();
  if (!(b2 > 0.0) || !(a2 > 0.0) || !(c2 > 0.0)) return out;
  const double ca = f[1].dot(f[2]);
  const double cb = f[0].dot(f[2]);
  const double cg = f[0].dot(f[1]);
  // Haralick et al. 1994, Eq. (9)-(10) of section 2.1 (Grunert's quartic).
  const double amc = (a2 - c2) / b2;
  const double apc = (a2 + c2) / b2;
  const double bmc = (b2 - c2) / b2;
  const double bma = (b2 - a2) / b2;
  double coeff[5];
  coeff[4] = (amc - 1.0) * (amc - 1.0) - 4.0 * c2 / b2 * ca * ca;
  coeff[3] = 4.0 * (amc * (1.0 - amc) * cb - (1.0 - apc) * ca * cg + 2.0 * c2 / b2 * ca * ca * cb);
  coeff[2] = 2.0 * (amc * amc - 1.0 + 2.0 * amc * amc * cb * cb + 2.0 * bmc * ca * ca - 4.0 * apc * ca * cb * cg +
                    2.0 * bma * cg * cg);
  coeff[1] = 4.0 * (-amc * (1.0 + amc) * cb + 2.0 * a2 / b2 * cg * cg * cb - (1.0 - apc) * ca * cg);
  coeff[0] = (1.0 + amc) * (1.0 + amc) - 4.0 * a2 / b2 * cg * cg;
  double roots[4];
  const int nroots = RealQuarticRoots(coeff, roots);
  const double scale2 = std::max({a2, b2, c2});
  for (int k = 0; k < nroots; ++k) {
    const double v = roots[k];
    const double den = 2.0 * (cg - v * ca);
    if (std::abs(den) < 1e-14) continue;
    const double u = ((-1.0 + amc) * v * v - 2.0 * amc * cb * v + 1.0 + amc) / den;
    const double q = 1.0 + v * v - 2.0 * v * cb;
    if (!(q > 0.0)) continue;
    Eigen::Vector3d s;
    s(0) = std::sqrt(b2 / q);
    s(1) = u * s(0);
    s(2) = v * s(0);
    // Newton on F(s) = [s2^2+s3^2-2 s2 s3 ca - a2, s1^2+s3^2-2 s1 s3 cb - b2, s1^2+s2^2-2 s1 s2 cg - c2].
    Eigen::Vector3d fval;
    for (int it = 0; it < 8; ++it) {
      fval << s(1) * s(1) + s(2) * s(2) - 2.0 * s(1) * s(2) * ca - a2,
          s(0) * s(0) + s(2) * s(2) - 2.0 * s(0) * s(2) * cb - b2,
          s(0) * s(0) + s(1) * s(1) - 2.0 * s(0) * s(1) * cg - c2;
      if (fval.cwiseAbs().maxCoeff() < 1e-15 * scale2) break;
      Eigen::Matrix3d jac;
      jac << 0.0, 2.0 * s(1) - 2.0 * s(2) * ca, 2.0 * s(2) - 2.0 * s(1) * ca,  //
          2.0 * s(0) - 2.0 * s(2) * cb, 0.0, 2.0 * s(2) - 2.0 * s(0) * cb,     //
          2.0 * s(0) - 2.0 * s(1) * cg, 2.0 * s(1) - 2.0 * s(0) * cg, 0.0;
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(jac);
      if (!lu.isInvertible()) break;
      s -= lu.solve(fval);
    }
    fval << s(1) * s(1) + s(2) * s(2) - 2.0 * s(1) * s(2) * ca - a2,
        s(0) * s(0) + s(2) * s(2) - 2.0 * s(0) * s(2) * cb - b2,
        s(0) * s(0) + s(1) * s(1) - 2.0 * s(0) * s(1) * cg - c2;
    if (!(s.minCoeff() > 0.0) || !(fval.cwiseAbs().maxCoeff() < 1e-8 * scale2)) continue;
    const std::vector<Eigen::Vector3d> in_camera = {s(0) * f[0], s(1) * f[1], s(2) * f[2]};
    const std::vector<Eigen::Vector3d> in_world = {x[0], x[1], x[2]};
    const auto align = AlignUmeyama(in_camera, in_world, UmeyamaScale::kFixedToOne);
    if (!align.ok()) continue;
    // Two roots can polish to the same solution: keep one.
    bool duplicate = false;
    for (const auto& prev : out) {
      if ((prev.translation - align->dst_from_src.translation).norm() < 1e-9 * std::sqrt(scale2) &&
          prev.rotation.angularDistance(align->dst_from_src.rotation) < 1e-9) {
        duplicate = true;
      }
    }
    if (!duplicate) out.push_back(align->dst_from_src);
  }
  return out;
}

}  // namespace plantshadow
