// Baumgarte gains (Eqs. 8-9) for a group of up to three constraint rows.
#pragma once

namespace fsw::gnc::fk {

struct BaumgarteGainSet {
  double alpha[3];
  double beta[3];
};

using OrbitGains = BaumgarteGainSet;
using AttitudeGains = BaumgarteGainSet;

}  // namespace fsw::gnc::fk
