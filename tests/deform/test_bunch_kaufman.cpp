// The small-block Bunch-Kaufman factorisation and solve (bunch_kaufman.hpp) against LAPACK's
// dsytf2 / dsytrs (UPLO = 'L'; the reference LAPACK and BLAS the toolkit depends on, Debian's
// liblapack3 / libblas3: an optimised BLAS in their place may round otherwise, and the residual
// check below is the part that holds whatever the library): the same factors, pivots, INFO and
// solutions, compared bit for bit,
// on random symmetric blocks of 1 to 10 rows (definite, indefinite, with zero diagonals that force
// 2 x 2 pivots, saddle-point KKT blocks, rows scaled over twelve decades, and singular ones).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "deform/bunch_kaufman.hpp"

extern "C" {
void dsytf2_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, int* info, std::size_t uplo_length);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv, double* b,
             const int* ldb, int* info, std::size_t uplo_length);
}

namespace bb::deform {
namespace {

enum class Kind { kRandom, kDefinite, kZeroDiagonal, kSaddle, kScaled, kSingular };

// an n x n symmetric matrix, column-major with leading dimension lda >= n (the padding holds 7s,
// which neither routine may read or write)
std::vector<double> block(int n, int lda, Kind kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(static_cast<size_t>(lda) * static_cast<size_t>(n), 7.0);
  auto at = [&](int i, int j) -> double& { return a[static_cast<size_t>(i + j * lda)]; };
  std::vector<double> scale(static_cast<size_t>(n), 1.0);
  if (kind == Kind::kScaled)
    for (auto& s : scale) s = std::pow(10.0, 6.0 * u(rng));
  const int constraints = kind == Kind::kSaddle ? n / 2 : 0;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      double v = u(rng);
      if (i == j && kind == Kind::kDefinite) v = n + 1.0 + std::abs(v);
      if (i == j && kind == Kind::kZeroDiagonal) v = 0.0;
      if (i >= n - constraints && j >= n - constraints) v = 0.0;  // the constraints' zero block
      at(i, j) = at(j, i) = v * scale[static_cast<size_t>(i)] * scale[static_cast<size_t>(j)];
    }
  if (kind == Kind::kSingular && n >= 2) {  // a zero row and column: no pivot there
    const int z = static_cast<int>(rng() % static_cast<unsigned>(n));
    for (int k = 0; k < n; ++k) at(z, k) = at(k, z) = 0.0;
  }
  return a;
}

bool same_bits(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return false;
  for (size_t i = 0; i < x.size(); ++i)
    if (std::bit_cast<std::uint64_t>(x[i]) != std::bit_cast<std::uint64_t>(y[i])) return false;
  return true;
}

TEST(BunchKaufman, FactorsAndSolvesAsLapackToTheBit) {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int two_by_two = 0, singular = 0, cases = 0;
  for (const Kind kind : {Kind::kRandom, Kind::kDefinite, Kind::kZeroDiagonal, Kind::kSaddle, Kind::kScaled, Kind::kSingular})
    for (int n = 1; n <= 10; ++n)
      for (int trial = 0; trial < 40; ++trial) {
        const int lda = n + static_cast<int>(rng() % 3);
        const std::vector<double> a0 = block(n, lda, kind, rng);
        std::vector<double> ours = a0, lapack = a0;
        std::vector<int> ours_pivots(static_cast<size_t>(n)), lapack_pivots(static_cast<size_t>(n));
        const int info = bunch_kaufman_factor(n, ours.data(), lda, ours_pivots.data());
        int lapack_info = 0;
        dsytf2_("L", &n, lapack.data(), &lda, lapack_pivots.data(), &lapack_info, 1);
        ++cases;
        ASSERT_EQ(info, lapack_info) << "n " << n << " trial " << trial;
        ASSERT_EQ(ours_pivots, lapack_pivots) << "n " << n << " trial " << trial;
        ASSERT_TRUE(same_bits(ours, lapack)) << "factors, n " << n << " trial " << trial;
        for (const int p : ours_pivots) two_by_two += p < 0 ? 1 : 0;
        if (info != 0) {
          ++singular;
          continue;  // (no solve with a zero pivot)
        }
        for (const int nrhs : {1, 3}) {
          const int ldb = n + 1;
          std::vector<double> b(static_cast<size_t>(ldb * nrhs), 7.0);
          for (int j = 0; j < nrhs; ++j)
            for (int i = 0; i < n; ++i) b[static_cast<size_t>(i + j * ldb)] = i == 0 && j == 1 ? 0.0 : u(rng);
          std::vector<double> ours_x = b, lapack_x = b;
          bunch_kaufman_solve(n, nrhs, ours.data(), lda, ours_pivots.data(), ours_x.data(), ldb);
          int solve_info = 0;
          dsytrs_("L", &n, &nrhs, lapack.data(), &lda, lapack_pivots.data(), lapack_x.data(), &ldb, &solve_info, 1);
          ASSERT_EQ(solve_info, 0);
          ASSERT_TRUE(same_bits(ours_x, lapack_x)) << "solution, n " << n << " nrhs " << nrhs << " trial " << trial;
          // and, whatever LAPACK says, a solution: the residual |A x - b| within 1e-10 |A| |x| + |b|
          // (Bunch-Kaufman's backward error: the growth, at most 2.57^(n-1) < 5e3 here, times n eps)
          for (int j = 0; j < nrhs; ++j) {
            double residual = 0.0, scale = 0.0;
            for (int i = 0; i < n; ++i) {
              double r = -b[static_cast<size_t>(i + j * ldb)], row = 0.0;
              for (int k = 0; k < n; ++k) {
                const double aik = a0[static_cast<size_t>(i >= k ? i + k * lda : k + i * lda)];
                r += aik * ours_x[static_cast<size_t>(k + j * ldb)];
                row += std::abs(aik) * std::abs(ours_x[static_cast<size_t>(k + j * ldb)]);
              }
              residual = std::max(residual, std::abs(r));
              scale = std::max(scale, row + std::abs(b[static_cast<size_t>(i + j * ldb)]));
            }
            EXPECT_LE(residual, 1e-10 * scale) << "n " << n << " nrhs " << nrhs << " trial " << trial;
          }
        }
      }
  // the comparison reached both pivot kinds and the singular path
  EXPECT_GT(two_by_two, 100) << cases << " cases";
  EXPECT_GT(singular, 20);
}

}  // namespace
}  // namespace bb::deform
