// The Construction concept: the element construction of the guarding
// methods, layered over the numeric Backend concept (backend_concept.hpp) as
// CGAL's geometry traits sit over its kernels. The pipeline (pipeline.cpp) is
// generic over both; what is construction-specific lives behind this seam:
//
//   C::id                              ConstructionId (backends/variant.hpp)
//   C::Context                         per-run parameters: mu (in B::FT), o choice
//   C::guardable(piece, ctx)           step (1): is the piece guardable (BG Def. 3.1 / RBG Def. 5)
//   C::make_guarded(piece, ctx)        tips, envelope (convex polygon), height, box; false if
//                                      the construction degenerated (float rounding only)
//   C::element(piece, side, ctx, net, weights, self_check) -> std::string
//                                      step (4): the curved element's control net and
//                                      weights on one side ("" or what failed); with
//                                      self_check, the construction's own certificate of
//                                      the premise of its injectivity proof is checked
//                                      exactly on the net as built
//
// Models: BgConstruction (construction_bg.hpp), RbgConstruction with its
// three placements of the second row (construction_rbg.hpp).
#pragma once

#include <concepts>
#include <cstddef>
#include <string>

#include "backends/piece.hpp"
#include "backends/variant.hpp"

namespace bguard {

template <class B>
struct ConstructionContext {
  typename B::FT mu{};
  OPoint o_point = OPoint::midpoint;
  bool short_choices = true;  ///< PipelineOptions::short_choices
  /// Where a construction counts placements that used a simpler valid one
  /// (RBG App. A -> Sec. 3.3, rbg_appendix_placement.hpp); null: not counted
  /// (step 4 rebuilds the placements steps 1-2 counted).
  std::size_t* sec33_placements = nullptr;
  /// Where a rounding backend counts App. A placements whose filtered
  /// doubles failed Theorem 1's premise and were rebuilt exactly (then
  /// rounded); null: not counted.
  std::size_t* appendix_exact_placements = nullptr;
  /// Where App. A placements are counted whose net the det J bound did not
  /// certify regular (Sec. 3.3's is used instead); null: not counted.
  std::size_t* appendix_uncertified_placements = nullptr;
  /// Where make_guarded() says what it measured when it fails (null: not said).
  std::string* failure = nullptr;
};

template <class C, class B>
concept Construction = Backend<B> && requires(Piece<B>& p, const Piece<B>& cp, const ConstructionContext<B>& ctx,
                                              Vec2<typename B::FT>* net, typename B::FT* weights) {
  { C::id } -> std::convertible_to<ConstructionId>;
  { C::guardable(cp, ctx) } -> std::same_as<bool>;
  { C::make_guarded(p, ctx) } -> std::same_as<bool>;
  { C::element(cp, 0, ctx, net, weights, true) } -> std::same_as<std::string>;
};

}  // namespace bguard
