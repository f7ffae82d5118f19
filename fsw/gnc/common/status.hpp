// Result codes of GNC computations. The library never throws and never returns NaN in
// place of an error: a function that cannot produce a valid result says why.
#pragma once

#include <cstdint>

namespace fsw::gnc {

enum class Status : std::uint8_t {
  kOk = 0,
  kInvalidInput,           // NaN/Inf or out-of-domain argument
  kSingularOrbitConstraints,  // A11 * A11^T not invertible (dependent orbital constraints)
  kPointingSingular,       // theta = 90 deg: T3 * xi = 0, A22 loses rank (Appendix A)
  kNonUnitQuaternion,      // |u|^2 - 1 beyond the accepted tolerance
  kSingularMatrix,         // any other matrix that had to be inverted was singular
  kNoSolution,             // an equation had no root in the searched range
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidInput: return "invalid input";
    case Status::kSingularOrbitConstraints: return "singular orbit constraints";
    case Status::kPointingSingular: return "pointing singular (theta = 90 deg)";
    case Status::kNonUnitQuaternion: return "non-unit quaternion";
    case Status::kSingularMatrix: return "singular matrix";
    case Status::kNoSolution: return "no solution";
  }
  return "unknown";
}

}  // namespace fsw::gnc
