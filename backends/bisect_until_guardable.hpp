// Step (1) of BG Sec. 3.4 / RBG Sec. 4: while a curve is not guardable (BG
// Def. 3.1, RBG Def. 5: the construction decides), replace it by its two
// halves. Terminates for regular curves (BG Prop. 3.2, RBG Lemmas 2-3).
#pragma once

#include <string>
#include <vector>

#include "backends/construction.hpp"
#include "backends/pipeline_types.hpp"

namespace bguard {

/// Splits `root` into guardable pieces, appended to `out` in curve order.
/// Returns an empty string on success, else the reason (budget exceeded, or
/// a numerically irregular sub-curve in the float backend).
template <Backend B, class C>
std::string bisect_until_guardable(const Piece<B>& root, const ConstructionContext<B>& ctx, const PipelineOptions& opt,
                                   std::vector<Piece<B>>& out, std::size_t& bisections) {
  std::vector<Piece<B>> stack{root};  // depth-first, right child pushed first: curve order
  while (!stack.empty()) {
    Piece<B> p = std::move(stack.back());
    stack.pop_back();
    if (C::guardable(p, ctx)) {
      out.push_back(std::move(p));
      continue;
    }
    if (p.c[0] == p.c[1] || p.c[p.c.size() - 1] == p.c[p.c.size() - 2])
      return "sub-curve on [" + rational_to_string(p.s0) + ", " + rational_to_string(p.s1) +
             "] became irregular (coincident end control points) after bisection";
    if (p.depth >= opt.max_depth)
      return "not guardable after " + std::to_string(p.depth) + " bisections (budget max_depth)";
    auto [a, b] = bisect_piece(p);
    ++bisections;
    stack.push_back(std::move(b));
    stack.push_back(std::move(a));
  }
  return "";
}

}  // namespace bguard
