// The tests' oracle on a pipeline result: the verifier's verdict (exact
// conformance for exact meshes, rounded conformance for double meshes, as
// the brief defines "conforming" for float output). Shared by the typed
// construction x backend tests.
#pragma once

#include <type_traits>

#include "backends/pipeline.hpp"
#include "core/mesh.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {

template <class FT>
verify::VerifyReport certify(const PipelineResult<FT>& r, const CurveSet& set) {
  verify::VerifyOptions vo;
  vo.quality = false;
  if (!std::is_same_v<FT, Rational>) vo.conformance = verify::ConformanceMode::rounded;
  return verify::verify_mesh(exact_copy(r.mesh), set, vo);
}

}  // namespace bguard::test
