#pragma once
// Bunch-Kaufman's symmetric indefinite factorisation of a small dense block, A = P L D L^T P^T from
// A's lower triangle (1 x 1 and 2 x 2 pivots, symmetric pivoting inside the block; Bunch & Kaufman,
// Math. Comp. 31 (1977), with the partial pivoting threshold alpha = (1 + sqrt 17) / 8), and the
// solve with its factors. The same algorithm, the same storage (column-major, L below the diagonal,
// LAPACK's 1-based pivot signs) and the same arithmetic, operation for operation, as the reference
// LAPACK's unblocked dsytf2 / dsytrs with UPLO = 'L' over the reference BLAS (Debian's liblapack3 and
// libblas3, the toolkit's dependencies; compiled without fused multiply-adds), so the factors and
// solutions agree with those to the bit (tests/deform/test_bunch_kaufman.cpp compares them); what it
// saves is a library call per BLAS-1/2 operation, which dominated the block KKT factorisation's
// groups of a few rows (block_kkt_factorisation.hpp).
namespace bb::deform {

/// Factorises the n x n block `a` (leading dimension lda) in place. Returns 0, or the 1-based
/// index of the first exactly zero (or NaN) pivot column, as dsytf2's INFO (the factorisation
/// goes on past it, as dsytf2's does).
int bunch_kaufman_factor(int n, double* a, int lda, int* ipiv);

/// B := A^-1 B for the nrhs columns of b (leading dimension ldb), with the factors and pivots of
/// bunch_kaufman_factor.
void bunch_kaufman_solve(int n, int nrhs, const double* a, int lda, const int* ipiv, double* b, int ldb);

}  // namespace bb::deform
