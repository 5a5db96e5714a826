#pragma once
// A block LDL^T factorisation of a symmetric indefinite matrix whose rows fall into groups that
// couple with a few neighbouring groups only: the KKT matrices of the sparse deformation
// (sparse_deformation.hpp), one group per knot (its node's self-motion position, its knot second
// derivatives and the multipliers of its spline equations), block tridiagonal, cyclic for
// periodic ends, three-banded at not-a-knot ends.
//
//   K = L D L^T,  L unit lower block triangular with the block bandwidth w of the group order,
//   D = diag(S_0, ..., S_{G-1}),  S_p the Schur complement of group p, factorised by Bunch-Kaufman
//   (LAPACK's dsytf2: 1 x 1 and 2 x 2 pivots, symmetric pivoting inside the group).
//
// The inertia of K is the sum of the S_p's (Sylvester: K and D are congruent). There is no
// pivoting between groups: every constraint's pivot partner (its own knot's second derivative,
// whose coefficient in the diagonally dominant spline matrix is the row's largest) lies in its
// group, so a saddle point's zero diagonal is pivoted where it arises. Nothing guarantees that
// every S_p is nonsingular or well conditioned (a leading group's KKT block has the reduced
// Hessian of its own constraints, not a restriction of the whole problem's), so the factorisation
// reports an exactly singular S_p and the largest multiplier |L_ij|, and the caller decides
// (ldl_linear_solver.hpp: the same matrix factorised dense, factorise_dense). A bound on |L| does
// not bound the backward error (|L| |D| |L^T|); Ipopt's residual checks and refinement do.
//
// The groups are ordered by reverse Cuthill-McKee on the group graph (Boost.Graph), so a cyclic
// chain of groups has block bandwidth 2, not G - 1. Storage is the caller's (Ipopt's arrays, as
// MA27 has it): the analysis is allocated once, factorise and solve allocate nothing.
#include <cstddef>
#include <string>
#include <vector>

namespace bb::deform {

class BlockKktFactorisation {
 public:
  enum class Status { kOk, kSingular, kNotFinite };
  struct Outcome {
    Status status = Status::kOk;
    int negative = 0;          ///< negative eigenvalues of K (Sylvester), when kOk
    int rank = 0;              ///< rows eliminated before a singular pivot block
    double growth = 0.0;       ///< the largest multiplier |L_ij| of the equilibrated D K D (L = X S^-1 between groups)
  };

  /// group_of_row[i] in [0, groups) for every row; the pattern (nz triplets of either triangle,
  /// 1-based as MA27 has them). False, with `why`, for an index out of range, an empty group or
  /// a pattern that couples more than `max_block_bandwidth` groups apart after the ordering.
  bool analyse(const std::vector<int>& group_of_row, int n, int nz, const int* irn, const int* icn, std::string* why,
               int max_block_bandwidth = 8);

  [[nodiscard]] int rows() const { return n_; }
  [[nodiscard]] int values() const { return nz_; }  ///< the analysed pattern's triplets
  [[nodiscard]] int groups() const { return static_cast<int>(size_.size()); }
  [[nodiscard]] int block_bandwidth() const { return w_; }
  /// The doubles and ints the factors take (factorise's `factors` and `pivots`).
  [[nodiscard]] std::size_t factor_doubles() const { return factor_doubles_; }
  [[nodiscard]] std::size_t factor_ints() const { return static_cast<std::size_t>(n_); }

  /// Sums the nz values (the analysed pattern's triplets, duplicates added) into blocks and
  /// factorises. A pivot block with an eigenvalue of magnitude at most singular_tolerance times its
  /// group's largest entry stops the elimination: kSingular, rank = the rows eliminated before the
  /// group. The default 0 stops at exact zeros only, as MA27 and MUMPS (without null-pivot
  /// detection) do: a scale-free tolerance cannot tell a tiny pivot from a matrix whose rows differ
  /// in scale by 1e12 (Ipopt's barrier terms near a bound), and the multipliers tell the rest.
  Outcome factorise(const double* values, double* factors, int* pivots, double singular_tolerance = 0.0) const;

  /// rhs := K^-1 rhs with the factors; `work` holds rows() doubles.
  void solve(const double* factors, const int* pivots, double* rhs, double* work) const;

  /// The same matrix factorised dense, for where the block elimination is not trusted: the
  /// equilibrated D K D (rows() x rows()) by LAPACK's dsytrf (Bunch-Kaufman over all rows; its
  /// growth is bounded whatever the groups). O(n^3): the exception, not the rule.
  [[nodiscard]] std::size_t dense_doubles() const;
  Outcome factorise_dense(const double* values, double* factors, int* pivots) const;
  void solve_dense(const double* factors, const int* pivots, double* rhs, double* work) const;

 private:
  void equilibrate(double* factors, double* D) const;
  [[nodiscard]] std::size_t block(int p, int q) const {  // block (p, q), q in [p - w, p]
    return block_offset_[static_cast<std::size_t>(p) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(p - q)];
  }

  int n_ = 0, nz_ = 0, w_ = 0, max_size_ = 0;
  std::vector<int> size_, start_;     // per group position: its rows, its first row in the permuted order
  std::vector<int> row_at_;           // the original row at each permuted position
  std::vector<std::size_t> entry_;    // per triplet: where its value is added (a diagonal block: its lower triangle)
  std::vector<int> entry_rows_;      // per triplet: its row and column in the permuted order
  std::vector<std::size_t> block_offset_;  // per (p, p - q): the block's first double, or npos
  std::size_t blocks_doubles_ = 0, scale_offset_ = 0, factor_doubles_ = 0;
};

}  // namespace bb::deform
