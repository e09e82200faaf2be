// The exact verifier (issue 3): runs every check on a bguard mesh against its
// input curves and returns a report. certified() is true only when every check
// certified its property; "undecided" anywhere means not certified.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "verify/check_result.hpp"
#include "verify/jacobian_bound.hpp"
#include "verify/partition.hpp"
#include "verify/quality.hpp"

namespace bguard::verify {

struct VerifyOptions {
  JacobianBoundOptions jacobian;
  bool quality = true;  ///< compute the double-precision quality figures
  /// exact: curve edges are the input restrictions; rounded: their nearest
  /// doubles (float meshes, conformance.hpp). The report states the mode.
  ConformanceMode conformance = ConformanceMode::exact;
  /// The domain mode the mesh must have: auto = the one the curves file
  /// requests (if any); closed / bbox = as `bguard mesh --domain` overrode it.
  DomainMode domain = DomainMode::auto_detect;
};

struct ElementReport {
  ElementStatus status = ElementStatus::undecided;
  double lower_bound = 0;  ///< rigorous lower bound of det J (rational: W^3 det J), rounded down
  std::size_t subdivisions = 0;
  bool exact = false;      ///< decided by exact arithmetic rather than the interval filter
  ElementQuality quality;  ///< only when VerifyOptions::quality
  /// Irregular elements: a barycentric point where det J <= 0 and its exact
  /// value (ElementBound::witness).
  bool has_witness = false;
  std::array<Rational, 3> witness;
  Rational witness_value;
};

struct VerifyReport {
  std::vector<CheckResult> checks;  ///< regularity, conformance, continuity, partition
  std::vector<ElementReport> elements;
  JacobianStats jacobian;
  PartitionFigures partition;
  std::size_t regular = 0, irregular = 0, undecided = 0;
  std::size_t degenerate_in_double = 0;  ///< elements not regular after rounding to doubles
  double min_lower_bound = 0;
  double seconds = 0;
  bool quality_computed = false;
  ConformanceMode conformance = ConformanceMode::exact;  ///< the mode the conformance check ran in
  /// Conformance passed with every curve edge exactly on its curve (in
  /// rounded mode: no rounding was needed, so exact mode would certify too).
  bool conforms_exactly = false;

  bool certified() const;
  const CheckResult* check(const std::string& name) const;
  /// True iff check `name` recorded a finding with `code`.
  bool has(const std::string& name, const std::string& code) const;
  /// Multi-line human-readable summary (one line per check, then figures).
  std::string summary() const;
  /// JSON report: per-check results and per-element figures; numbers lossless
  /// (doubles in round-trip form, exact areas as "p/q" strings).
  std::string to_json() const;
};

VerifyReport verify_mesh(const Mesh<Rational>& mesh, const CurveSet& curves, const VerifyOptions& opt = {});

/// Only the checks that need no input curves: regularity (per element) and
/// continuity (shared edges), plus the quality figures. For meshes from other
/// tools (bguard verify MESH.msh): conformance and partition are not run, and
/// the report lists them as not applicable with `reason`.
VerifyReport verify_regularity(const Mesh<Rational>& mesh, const VerifyOptions& opt, const std::string& reason);

}  // namespace bguard::verify
