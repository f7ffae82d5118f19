#include "gnc/orbit/hill_frame.hpp"

#include <cmath>

#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::gnc {
namespace {

struct UnitWithRates {
  Vec3 n, nd, ndd;  // w/|w| and its first two derivatives
  double s, sd, sdd;  // |w| and its first two derivatives
};

// n = w/s, s = |w|:  s' = n.w',  s'' = (w'.w' + w.w'' - s'^2)/s,
// n' = (w' - s' n)/s,  n'' = (w'' - 2 s' n' - s'' n)/s  (from w = s n differentiated twice).
UnitWithRates unit_with_rates(const Vec3& w, const Vec3& wd, const Vec3& wdd) {
  UnitWithRates u{};
  u.s = w.norm();
  u.n = w / u.s;
  u.sd = u.n.dot(wd);
  u.sdd = (wd.squaredNorm() + w.dot(wdd) - u.sd * u.sd) / u.s;
  u.nd = (wd - u.sd * u.n) / u.s;
  u.ndd = (wdd - 2.0 * u.sd * u.nd - u.sdd * u.n) / u.s;
  return u;
}

}  // namespace

LeaderKinematics leader_kinematics_j2(const Vec3& r, const Vec3& v, const GravityModel& model) {
  LeaderKinematics k;
  k.r = r;
  k.v = v;
  k.a = gravity_j2(r, model);
  k.j = gravity_j2_gradient(r, model) * v;
  return k;
}

HillFrame hill_frame(const LeaderKinematics& l) {
  // R1 = r/|r|; R3 = h/|h| with h = r x v, h' = r x a, h'' = v x a + r x j; R2 = R3 x R1.
  const UnitWithRates radial = unit_with_rates(l.r, l.v, l.a);
  const Vec3 h = l.r.cross(l.v);
  const Vec3 hd = l.r.cross(l.a);
  const Vec3 hdd = l.v.cross(l.a) + l.r.cross(l.j);
  const UnitWithRates normal = unit_with_rates(h, hd, hdd);

  const Vec3& e1 = radial.n;
  const Vec3& e1d = radial.nd;
  const Vec3& e1dd = radial.ndd;
  const Vec3& e3 = normal.n;
  const Vec3& e3d = normal.nd;
  const Vec3& e3dd = normal.ndd;
  const Vec3 e2 = e3.cross(e1);
  const Vec3 e2d = e3d.cross(e1) + e3.cross(e1d);
  const Vec3 e2dd = e3dd.cross(e1) + 2.0 * e3d.cross(e1d) + e3.cross(e1dd);

  HillFrame f;
  f.R.row(0) = e1.transpose();
  f.R.row(1) = e2.transpose();
  f.R.row(2) = e3.transpose();
  f.Rd.row(0) = e1d.transpose();
  f.Rd.row(1) = e2d.transpose();
  f.Rd.row(2) = e3d.transpose();
  f.Rdd.row(0) = e1dd.transpose();
  f.Rdd.row(1) = e2dd.transpose();
  f.Rdd.row(2) = e3dd.transpose();
  f.rL = radial.s;
  f.rLd = radial.sd;
  f.rLdd = radial.sdd;
  return f;
}

void hill_to_eci(const HillFrame& hill, const Vec3& x, const Vec3& xd, Vec3* X, Vec3* Xd) {
  const Vec3 p = x + Vec3(hill.rL, 0.0, 0.0);
  const Vec3 pd = xd + Vec3(hill.rLd, 0.0, 0.0);
  *X = hill.R.transpose() * p;                                  // Eq. (16) inverted (R orthogonal)
  *Xd = hill.R.transpose() * pd + hill.Rd.transpose() * p;      // its time derivative
}

void eci_to_hill(const HillFrame& hill, const Vec3& X, const Vec3& Xd, Vec3* x, Vec3* xd) {
  *x = hill.R * X - Vec3(hill.rL, 0.0, 0.0);                    // Eq. (16)
  *xd = hill.Rd * X + hill.R * Xd - Vec3(hill.rLd, 0.0, 0.0);
}

}  // namespace fsw::gnc
