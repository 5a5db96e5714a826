#include "deform/bunch_kaufman.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace bb::deform {
namespace {

// The first index of the largest |x_i| of n >= 1 entries `inc` apart, as IDAMAX (a NaN wins only in
// the first place, where the comparisons start).
int largest_magnitude(int n, const double* x, int inc) {
  int best = 0;
  double largest = std::abs(x[0]);
  for (int i = 1; i < n; ++i)
    if (const double v = std::abs(x[static_cast<std::ptrdiff_t>(i) * inc]); v > largest) best = i, largest = v;
  return best;
}

}  // namespace

int bunch_kaufman_factor(int n, double* a, int lda, int* ipiv) {
  auto A = [a, lda](int i, int j) -> double& { return a[i + static_cast<std::ptrdiff_t>(j) * lda]; };
  const double alpha = (1.0 + std::sqrt(17.0)) / 8.0;  // bounds the element growth per step by (1 + 1/alpha)
  int info = 0;
  for (int k = 0; k < n;) {
    int kstep = 1, kp = k;
    const double absakk = std::abs(A(k, k));
    // the largest entry below the diagonal of column k
    int imax = k;
    double colmax = 0.0;
    if (k < n - 1) {
      imax = k + 1 + largest_magnitude(n - k - 1, &A(k + 1, k), 1);
      colmax = std::abs(A(imax, k));
    }
    if (std::max(absakk, colmax) == 0.0 || std::isnan(absakk)) {
      if (info == 0) info = k + 1;  // a zero (or NaN) column: no pivot here
    } else {
      if (!(absakk >= alpha * colmax)) {
        // the largest off-diagonal entry of row imax (left of the diagonal, then below it)
        int jmax = k + largest_magnitude(imax - k, &A(imax, k), lda);
        double rowmax = std::abs(A(imax, jmax));
        if (imax < n - 1) {
          jmax = imax + 1 + largest_magnitude(n - imax - 1, &A(imax + 1, imax), 1);
          rowmax = std::max(rowmax, std::abs(A(jmax, imax)));
        }
        if (absakk >= alpha * colmax * (colmax / rowmax)) {
          kp = k;  // a 1 x 1 pivot in place after all
        } else if (std::abs(A(imax, imax)) >= alpha * rowmax) {
          kp = imax;  // a 1 x 1 pivot, imax to k
        } else {
          kp = imax;  // a 2 x 2 pivot, imax to k + 1
          kstep = 2;
        }
      }
      // interchange rows and columns kk and kp of the trailing block
      const int kk = k + kstep - 1;
      if (kp != kk) {
        for (int i = kp + 1; i < n; ++i) std::swap(A(i, kk), A(i, kp));
        for (int j = kk + 1; j < kp; ++j) std::swap(A(j, kk), A(kp, j));
        std::swap(A(kk, kk), A(kp, kp));
        if (kstep == 2) std::swap(A(k + 1, k), A(kp, k));
      }
      if (kstep == 1) {
        if (k < n - 1) {
          // A(k+1:, k+1:) -= x x^T / d for x = A(k+1:, k) (skipping zero x_j, as DSYR does), then L's column
          const double d11 = 1.0 / A(k, k), scale = -d11;
          if (scale != 0.0)
            for (int j = k + 1; j < n; ++j)
              if (A(j, k) != 0.0) {
                const double temp = scale * A(j, k);
                for (int i = j; i < n; ++i) A(i, j) += A(i, k) * temp;
              }
          for (int i = k + 1; i < n; ++i) A(i, k) = d11 * A(i, k);
        }
      } else if (k < n - 2) {
        // the rank-2 update with the inverse of the 2 x 2 pivot [A(k,k) A(k+1,k); A(k+1,k) A(k+1,k+1)]
        double d21 = A(k + 1, k);
        const double d11 = A(k + 1, k + 1) / d21, d22 = A(k, k) / d21;
        const double t = 1.0 / (d11 * d22 - 1.0);
        d21 = t / d21;
        for (int j = k + 2; j < n; ++j) {
          const double wk = d21 * (d11 * A(j, k) - A(j, k + 1));
          const double wkp1 = d21 * (d22 * A(j, k + 1) - A(j, k));
          for (int i = j; i < n; ++i) A(i, j) = A(i, j) - A(i, k) * wk - A(i, k + 1) * wkp1;
          A(j, k) = wk;
          A(j, k + 1) = wkp1;
        }
      }
    }
    if (kstep == 1) {
      ipiv[k] = kp + 1;
    } else {
      ipiv[k] = -(kp + 1);
      ipiv[k + 1] = -(kp + 1);
    }
    k += kstep;
  }
  return info;
}

void bunch_kaufman_solve(int n, int nrhs, const double* a, int lda, const int* ipiv, double* b, int ldb) {
  auto A = [a, lda](int i, int j) { return a[i + static_cast<std::ptrdiff_t>(j) * lda]; };
  auto B = [b, ldb](int i, int j) -> double& { return b[i + static_cast<std::ptrdiff_t>(j) * ldb]; };
  auto swap_rows = [&](int r, int s) {
    for (int j = 0; j < nrhs; ++j) std::swap(B(r, j), B(s, j));
  };
  // B(from:, :) -= x B(row, :) for x = A(from:, column) (skipping zero entries of the row, as DGER does)
  auto eliminate = [&](int from, int column, int row) {
    for (int j = 0; j < nrhs; ++j)
      if (B(row, j) != 0.0) {
        const double temp = -B(row, j);
        for (int i = from; i < n; ++i) B(i, j) += A(i, column) * temp;
      }
  };
  // B(row, :) -= x^T B(from:, :) for x = A(from:, column) (DGEMV with the transpose)
  auto substitute = [&](int from, int column, int row) {
    for (int j = 0; j < nrhs; ++j) {
      double temp = 0.0;
      for (int i = from; i < n; ++i) temp += B(i, j) * A(i, column);
      B(row, j) -= temp;
    }
  };
  // L D X = B
  for (int k = 0; k < n;) {
    if (ipiv[k] > 0) {
      if (const int kp = ipiv[k] - 1; kp != k) swap_rows(k, kp);
      if (k < n - 1) eliminate(k + 1, k, k);
      const double r = 1.0 / A(k, k);
      for (int j = 0; j < nrhs; ++j) B(k, j) = r * B(k, j);
      k += 1;
    } else {
      if (const int kp = -ipiv[k] - 1; kp != k + 1) swap_rows(k + 1, kp);
      if (k < n - 2) {
        eliminate(k + 2, k, k);
        eliminate(k + 2, k + 1, k + 1);
      }
      const double akm1k = A(k + 1, k), akm1 = A(k, k) / akm1k, ak = A(k + 1, k + 1) / akm1k;
      const double denom = akm1 * ak - 1.0;
      for (int j = 0; j < nrhs; ++j) {
        const double bkm1 = B(k, j) / akm1k, bk = B(k + 1, j) / akm1k;
        B(k, j) = (ak * bkm1 - bk) / denom;
        B(k + 1, j) = (akm1 * bk - bkm1) / denom;
      }
      k += 2;
    }
  }
  // L^T X = B
  for (int k = n - 1; k >= 0;) {
    if (ipiv[k] > 0) {
      if (k < n - 1) substitute(k + 1, k, k);
      if (const int kp = ipiv[k] - 1; kp != k) swap_rows(k, kp);
      k -= 1;
    } else {
      if (k < n - 1) {
        substitute(k + 1, k, k);
        substitute(k + 1, k - 1, k - 1);
      }
      if (const int kp = -ipiv[k] - 1; kp != k) swap_rows(k, kp);
      k -= 2;
    }
  }
}

}  // namespace bb::deform
