// The executive's boundary between the wire and the GNC library: a validated sensor packet
// (LCM formation_sensor_t) becomes a gnc::Measurement here, once, and nowhere else.
#pragma once

#include "gnc/common/measurement.hpp"

extern "C" {
#include "formation_sensor_t.h"
}

namespace fsw::executive {

template <int N>
gnc::Vec<N> to_vec(const double (&a)[N]) {
  gnc::Vec<N> v;
  for (int i = 0; i < N; ++i) {
    v(i) = a[i];
  }
  return v;
}

inline gnc::Measurement to_measurement(const formation_sensor_t& m) {
  gnc::Measurement g;
  g.step = m.step;
  g.t = m.t;
  g.dt = m.dt;
  g.leader_r = to_vec(m.leader_r);
  g.leader_v = to_vec(m.leader_v);
  g.X = to_vec(m.X);
  g.Xd = to_vec(m.Xd);
  g.u = to_vec(m.u);
  g.ud = to_vec(m.ud);
  return g;
}

}  // namespace fsw::executive
