#include "deform/block_kkt_factorisation.hpp"

#include "deform/bunch_kaufman.hpp"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>
#include <cmath>
#include <limits>
#include <utility>

extern "C" {
// LAPACK (Fortran conventions: every argument by pointer, the hidden length of a character argument last)
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work, const int* lwork, int* info,
             std::size_t uplo_length);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv, double* b,
             const int* ldb, int* info, std::size_t uplo_length);
}

namespace bb::deform {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();


// The eigenvalues of Bunch-Kaufman's pivot block at k (1 x 1, or 2 x 2 where ipiv[k] < 0; column-major
// s x s, UPLO = 'L': D(k, k), D(k + 1, k), D(k + 1, k + 1)); `finite` false where one is not
int pivot_block(const double* d, int s, const int* ipiv, int k, double& smallest, int& negative, bool& finite) {
  if (ipiv[k] > 0) {
    const double a = d[static_cast<std::size_t>(k) * s + k];
    finite = finite && std::isfinite(a);
    smallest = std::min(smallest, std::abs(a));
    negative += a < 0.0 ? 1 : 0;
    return 1;
  }
  const double a = d[static_cast<std::size_t>(k) * s + k], b = d[static_cast<std::size_t>(k) * s + k + 1],
               c = d[static_cast<std::size_t>(k + 1) * s + k + 1];
  const double mean = 0.5 * (a + c), radius = std::hypot(0.5 * (a - c), b);
  const double hi = mean + radius, lo = mean - radius;
  finite = finite && std::isfinite(hi) && std::isfinite(lo);
  smallest = std::min({smallest, std::abs(hi), std::abs(lo)});
  negative += (hi < 0.0 ? 1 : 0) + (lo < 0.0 ? 1 : 0);
  return 2;
}

}  // namespace

bool BlockKktFactorisation::analyse(const std::vector<int>& group_of_row, int n, int nz, const int* irn, const int* icn,
                                    std::string* why, int max_block_bandwidth) {
  *this = BlockKktFactorisation{};  // a failed analysis leaves none (rows() 0)
  auto fail = [this, why](std::string text) {
    *this = BlockKktFactorisation{};
    if (why) *why = std::move(text);
    return false;
  };
  if (n < 1 || nz < 0) return fail("no rows");
  if (static_cast<int>(group_of_row.size()) != n)
    return fail(std::to_string(n) + " rows, " + std::to_string(group_of_row.size()) + " grouped");
  const int G = 1 + *std::max_element(group_of_row.begin(), group_of_row.end());
  if (*std::min_element(group_of_row.begin(), group_of_row.end()) < 0) return fail("a negative group");
  std::vector<int> members(static_cast<std::size_t>(G), 0);
  for (int g : group_of_row) ++members[static_cast<std::size_t>(g)];
  if (std::find(members.begin(), members.end(), 0) != members.end()) return fail("an empty group");
  for (int t = 0; t < nz; ++t)
    if (irn[t] < 1 || irn[t] > n || icn[t] < 1 || icn[t] > n) return fail("an index out of range");

  // the group graph, ordered by reverse Cuthill-McKee
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                      boost::property<boost::vertex_color_t, boost::default_color_type,
                                                      boost::property<boost::vertex_degree_t, int>>>;
  std::vector<std::pair<int, int>> edges;
  for (int t = 0; t < nz; ++t) {
    int a = group_of_row[static_cast<std::size_t>(irn[t] - 1)], b = group_of_row[static_cast<std::size_t>(icn[t] - 1)];
    if (a == b) continue;
    if (a < b) std::swap(a, b);
    edges.emplace_back(a, b);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Graph graph(static_cast<std::size_t>(G));
  for (const auto& [a, b] : edges) boost::add_edge(static_cast<std::size_t>(a), static_cast<std::size_t>(b), graph);
  std::vector<std::size_t> order(static_cast<std::size_t>(G));
  boost::cuthill_mckee_ordering(graph, order.rbegin(), boost::get(boost::vertex_color, graph), boost::make_degree_map(graph));
  std::vector<int> position(static_cast<std::size_t>(G));
  for (int p = 0; p < G; ++p) position[order[static_cast<std::size_t>(p)]] = p;
  w_ = 0;
  for (const auto& [a, b] : edges)
    w_ = std::max(w_, std::abs(position[static_cast<std::size_t>(a)] - position[static_cast<std::size_t>(b)]));
  if (w_ > max_block_bandwidth)
    return fail("the groups couple " + std::to_string(w_) + " apart (at most " + std::to_string(max_block_bandwidth) + ")");

  n_ = n, nz_ = nz;
  size_.assign(static_cast<std::size_t>(G), 0);
  start_.assign(static_cast<std::size_t>(G) + 1, 0);
  for (int g = 0; g < G; ++g) size_[static_cast<std::size_t>(position[static_cast<std::size_t>(g)])] = members[static_cast<std::size_t>(g)];
  for (int p = 0; p < G; ++p) start_[static_cast<std::size_t>(p) + 1] = start_[static_cast<std::size_t>(p)] + size_[static_cast<std::size_t>(p)];
  max_size_ = *std::max_element(size_.begin(), size_.end());
  row_at_.assign(static_cast<std::size_t>(n), 0);
  std::vector<int> local(static_cast<std::size_t>(n)), fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) {  // a group's rows in their original order
    const int p = position[static_cast<std::size_t>(group_of_row[static_cast<std::size_t>(i)])];
    const int k = fill[static_cast<std::size_t>(p)]++;
    row_at_[static_cast<std::size_t>(k)] = i;
    local[static_cast<std::size_t>(i)] = k - start_[static_cast<std::size_t>(p)];
  }
  block_offset_.assign(static_cast<std::size_t>(G) * static_cast<std::size_t>(w_ + 1), kNone);
  std::size_t offset = 0;
  for (int p = 0; p < G; ++p)
    for (int q = std::max(0, p - w_); q <= p; ++q) {
      block_offset_[static_cast<std::size_t>(p) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(p - q)] = offset;
      offset += static_cast<std::size_t>(size_[static_cast<std::size_t>(p)]) * static_cast<std::size_t>(size_[static_cast<std::size_t>(q)]);
    }
  blocks_doubles_ = offset;
  // scratch: S_p^-1 X_q^T for the w groups below p
  scale_offset_ = blocks_doubles_ + static_cast<std::size_t>(max_size_) * static_cast<std::size_t>(max_size_) * static_cast<std::size_t>(std::max(1, w_));
  factor_doubles_ = scale_offset_ + static_cast<std::size_t>(n);
  entry_.resize(static_cast<std::size_t>(nz));
  entry_rows_.resize(2 * static_cast<std::size_t>(nz));
  for (int t = 0; t < nz; ++t) {
    int i = irn[t] - 1, j = icn[t] - 1;
    int pi = position[static_cast<std::size_t>(group_of_row[static_cast<std::size_t>(i)])];
    int pj = position[static_cast<std::size_t>(group_of_row[static_cast<std::size_t>(j)])];
    if (pi < pj || (pi == pj && local[static_cast<std::size_t>(i)] < local[static_cast<std::size_t>(j)])) std::swap(i, j), std::swap(pi, pj);
    entry_rows_[2 * static_cast<std::size_t>(t)] = start_[static_cast<std::size_t>(pi)] + local[static_cast<std::size_t>(i)];
    entry_rows_[2 * static_cast<std::size_t>(t) + 1] = start_[static_cast<std::size_t>(pj)] + local[static_cast<std::size_t>(j)];
    entry_[static_cast<std::size_t>(t)] = block(pi, pj) + static_cast<std::size_t>(local[static_cast<std::size_t>(j)]) * static_cast<std::size_t>(size_[static_cast<std::size_t>(pi)]) +
                                           static_cast<std::size_t>(local[static_cast<std::size_t>(i)]);
  }
  return true;
}

// D K D with D_i = 1 / sqrt(max_j |K_ij|) (one pass of symmetric equilibration, on the summed
// entries): the pivots and the multipliers are judged on rows of one scale (Ipopt's barrier terms
// near a bound are 1e10 times the spline equations' entries). The blocks hold K; afterwards D K D.
void BlockKktFactorisation::equilibrate(double* factors, double* D) const {
  std::fill(D, D + n_, 0.0);
  for (int p = 0; p < groups(); ++p)
    for (int q = std::max(0, p - w_); q <= p; ++q) {
      const int sp = size_[static_cast<std::size_t>(p)], sq = size_[static_cast<std::size_t>(q)];
      const double* B = factors + block(p, q);
      double* dp = D + start_[static_cast<std::size_t>(p)];
      double* dq = D + start_[static_cast<std::size_t>(q)];
      for (int j = 0; j < sq; ++j)
        for (int i = 0; i < sp; ++i) {  // (a diagonal block's upper triangle holds zeros)
          const double v = std::abs(B[static_cast<std::size_t>(j) * sp + i]);
          dp[i] = std::max(dp[i], v), dq[j] = std::max(dq[j], v);
        }
    }
  for (int k = 0; k < n_; ++k) D[k] = D[k] > 0.0 ? 1.0 / std::sqrt(D[k]) : 1.0;
  for (int p = 0; p < groups(); ++p)
    for (int q = std::max(0, p - w_); q <= p; ++q) {
      const int sp = size_[static_cast<std::size_t>(p)], sq = size_[static_cast<std::size_t>(q)];
      double* B = factors + block(p, q);
      const double* dp = D + start_[static_cast<std::size_t>(p)];
      const double* dq = D + start_[static_cast<std::size_t>(q)];
      for (int j = 0; j < sq; ++j)
        for (int i = 0; i < sp; ++i) B[static_cast<std::size_t>(j) * sp + i] *= dp[i] * dq[j];
    }
}

BlockKktFactorisation::Outcome BlockKktFactorisation::factorise(const double* values, double* factors, int* pivots,
                                                                double singular_tolerance) const {
  Outcome out;
  std::fill(factors, factors + blocks_doubles_, 0.0);
  bool finite = true;
  for (int t = 0; t < nz_; ++t) {
    finite = finite && std::isfinite(values[t]);
    factors[entry_[static_cast<std::size_t>(t)]] += values[t];
  }
  if (!finite) {
    out.status = Status::kNotFinite;
    return out;
  }
  equilibrate(factors, factors + scale_offset_);
  double* scratch = factors + blocks_doubles_;
  const int G = groups();
  for (int p = 0; p < G; ++p) {
    const int sp = size_[static_cast<std::size_t>(p)];
    double* S = factors + block(p, p);
    int* ipiv = pivots + start_[static_cast<std::size_t>(p)];
    double scale = 0.0;
    for (int j = 0; j < sp; ++j)
      for (int i = j; i < sp; ++i) scale = std::max(scale, std::abs(S[static_cast<std::size_t>(j) * sp + i]));
    const int info = bunch_kaufman_factor(sp, S, sp, ipiv);  // S_p = P L D L^T P^T (dsytf2's, to the bit)
    double smallest = std::numeric_limits<double>::infinity();
    int negative = 0;
    for (int k = 0; k < sp;) k += pivot_block(S, sp, ipiv, k, smallest, negative, finite);
    if (!finite) {
      out.status = Status::kNotFinite;
      return out;
    }
    if (info > 0 || smallest <= singular_tolerance * scale) {
      out.status = Status::kSingular;
      out.rank = start_[static_cast<std::size_t>(p)];
      return out;
    }
    out.negative += negative;
    const int last = std::min(G - 1, p + w_);
    if (last == p) continue;
    // Y = S_p^-1 [X_{p+1} ... X_last]^T, X_q = K(q, p) (s_q x s_p): one solve, s_p x (s_{p+1} + ... + s_last)
    int columns = 0;
    for (int q = p + 1; q <= last; ++q) {
      const int sq = size_[static_cast<std::size_t>(q)];
      const double* X = factors + block(q, p);
      double* Y = scratch + static_cast<std::size_t>(columns) * static_cast<std::size_t>(sp);
      for (int i = 0; i < sq; ++i)
        for (int j = 0; j < sp; ++j) Y[static_cast<std::size_t>(i) * sp + j] = X[static_cast<std::size_t>(j) * sq + i];
      columns += sq;
    }
    bunch_kaufman_solve(sp, columns, S, sp, ipiv, scratch, sp);
    // K(q, r) -= X_q Y_r for p < r <= q (the Schur complement of group p); small blocks, so plain loops
    int yr = 0;
    for (int r = p + 1; r <= last; ++r) {
      const int sr = size_[static_cast<std::size_t>(r)];
      const double* Y = scratch + static_cast<std::size_t>(yr) * static_cast<std::size_t>(sp);
      for (int q = r; q <= last; ++q) {
        const int sq = size_[static_cast<std::size_t>(q)];
        const double* X = factors + block(q, p);
        double* K = factors + block(q, r);
        for (int j = 0; j < sr; ++j)
          for (int l = 0; l < sp; ++l) {
            const double y = Y[static_cast<std::size_t>(j) * sp + l];
            const double* x = X + static_cast<std::size_t>(l) * sq;
            double* k = K + static_cast<std::size_t>(j) * sq;
            for (int i = 0; i < sq; ++i) k[i] -= x[i] * y;
          }
      }
      yr += sr;
    }
    // L(q, p) = X_q S_p^-1 = Y_q^T, in X_q's place
    yr = 0;
    for (int q = p + 1; q <= last; ++q) {
      const int sq = size_[static_cast<std::size_t>(q)];
      const double* Y = scratch + static_cast<std::size_t>(yr) * static_cast<std::size_t>(sp);
      double* L = factors + block(q, p);
      for (int i = 0; i < sq; ++i)
        for (int j = 0; j < sp; ++j) {
          const double y = Y[static_cast<std::size_t>(i) * sp + j];
          finite = finite && std::isfinite(y);
          out.growth = std::max(out.growth, std::abs(y));
          L[static_cast<std::size_t>(j) * sq + i] = y;
        }
      yr += sq;
    }
  }
  if (!finite) out.status = Status::kNotFinite;
  out.rank = n_;
  return out;
}

void BlockKktFactorisation::solve(const double* factors, const int* pivots, double* rhs, double* work) const {
  const double* D = factors + scale_offset_;  // K^-1 = D (D K D)^-1 D
  for (int k = 0; k < n_; ++k) work[k] = rhs[row_at_[static_cast<std::size_t>(k)]] * D[k];
  const int G = groups();
  for (int p = 0; p < G; ++p) {  // z := L^-1 z
    const int sp = size_[static_cast<std::size_t>(p)];
    double* z = work + start_[static_cast<std::size_t>(p)];
    for (int q = std::max(0, p - w_); q < p; ++q) {
      const double* L = factors + block(p, q);
      const double* y = work + start_[static_cast<std::size_t>(q)];
      for (int j = 0; j < size_[static_cast<std::size_t>(q)]; ++j)
        for (int i = 0; i < sp; ++i) z[i] -= L[static_cast<std::size_t>(j) * sp + i] * y[j];
    }
  }
  for (int p = 0; p < G; ++p) {  // z := D^-1 z
    const int sp = size_[static_cast<std::size_t>(p)];
    bunch_kaufman_solve(sp, 1, factors + block(p, p), sp, pivots + start_[static_cast<std::size_t>(p)],
                        work + start_[static_cast<std::size_t>(p)], sp);
  }
  for (int p = G - 1; p >= 0; --p) {  // z := L^-T z
    const int sp = size_[static_cast<std::size_t>(p)];
    double* x = work + start_[static_cast<std::size_t>(p)];
    for (int q = p + 1; q <= std::min(G - 1, p + w_); ++q) {
      const int sq = size_[static_cast<std::size_t>(q)];
      const double* L = factors + block(q, p);
      const double* y = work + start_[static_cast<std::size_t>(q)];
      for (int j = 0; j < sp; ++j) {
        double sum = 0.0;
        for (int i = 0; i < sq; ++i) sum += L[static_cast<std::size_t>(j) * sq + i] * y[i];
        x[j] -= sum;
      }
    }
  }
  for (int k = 0; k < n_; ++k) rhs[row_at_[static_cast<std::size_t>(k)]] = work[k] * D[k];
}

namespace {
constexpr int kDenseWorkPerRow = 64;  // dsytrf's workspace: n times its block size
}

std::size_t BlockKktFactorisation::dense_doubles() const {
  return static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(n_) +
         static_cast<std::size_t>(kDenseWorkPerRow) * static_cast<std::size_t>(n_);
}

BlockKktFactorisation::Outcome BlockKktFactorisation::factorise_dense(const double* values, double* factors, int* pivots) const {
  Outcome out;
  const std::size_t N = static_cast<std::size_t>(n_);
  double* D = factors + N * N;
  double* work = D + N;
  std::fill(factors, factors + N * N, 0.0);
  bool finite = true;
  for (int t = 0; t < nz_; ++t) {  // the lower triangle in the permuted order
    const std::size_t i = static_cast<std::size_t>(entry_rows_[2 * static_cast<std::size_t>(t)]);
    const std::size_t j = static_cast<std::size_t>(entry_rows_[2 * static_cast<std::size_t>(t) + 1]);
    finite = finite && std::isfinite(values[t]);
    factors[j * N + i] += values[t];
  }
  if (!finite) {
    out.status = Status::kNotFinite;
    return out;
  }
  std::fill(D, D + N, 0.0);  // the equilibration of equilibrate(), on the summed lower triangle
  for (std::size_t j = 0; j < N; ++j)
    for (std::size_t i = j; i < N; ++i) {
      const double v = std::abs(factors[j * N + i]);
      D[i] = std::max(D[i], v), D[j] = std::max(D[j], v);
    }
  for (std::size_t k = 0; k < N; ++k) D[k] = D[k] > 0.0 ? 1.0 / std::sqrt(D[k]) : 1.0;
  for (std::size_t j = 0; j < N; ++j)
    for (std::size_t i = j; i < N; ++i) factors[j * N + i] *= D[i] * D[j];
  const char lower = 'L';
  const int lwork = kDenseWorkPerRow * n_;
  int info = 0;
  dsytrf_(&lower, &n_, factors, &n_, pivots, work, &lwork, &info, 1);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_;) k += pivot_block(factors, n_, pivots, k, smallest, out.negative, finite);
  if (!finite) {
    out.status = Status::kNotFinite;
    return out;
  }
  if (info > 0 || smallest <= 0.0) {
    out.status = Status::kSingular;
    out.rank = info > 0 ? info - 1 : n_ - 1;
    return out;
  }
  out.rank = n_;
  return out;
}

void BlockKktFactorisation::solve_dense(const double* factors, const int* pivots, double* rhs, double* z) const {
  const std::size_t N = static_cast<std::size_t>(n_);
  const double* D = factors + N * N;
  for (int k = 0; k < n_; ++k) z[k] = rhs[row_at_[static_cast<std::size_t>(k)]] * D[k];
  const char lower = 'L';
  const int one = 1;
  int info = 0;
  dsytrs_(&lower, &n_, &one, factors, &n_, pivots, z, &n_, &info, 1);
  for (int k = 0; k < n_; ++k) rhs[row_at_[static_cast<std::size_t>(k)]] = z[k] * D[k];
}

}  // namespace bb::deform
