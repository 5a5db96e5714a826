#include "deform/ldl_linear_solver.hpp"

#include <HSLLoader.h>
#include <suitesparse/amd.h>
extern "C" {
#include <suitesparse/ldl.h>  // no C++ guards of its own
}

#include <algorithm>
#include <atomic>
#include <string>

#include "deform/block_kkt_factorisation.hpp"
#include <limits>
#include <cmath>
#include <mutex>
#include <vector>

namespace bb::deform {

struct BlockKktScope::State {
  std::vector<int> group_of_row;
  double max_growth = kMaxGrowth;
  BlockKktFactorisation factorisation;
  bool analysed = false, failed = false;
  std::string why;
  bool dense_next = false;  // the block elimination of the matrix in A was not trusted: dense, once
  int generation = 0;       // analyses so far
  long dense_factorisations = 0;
};

namespace {

thread_local BlockKktScope::State* block_scope = nullptr;

// IW after a block factorisation: a header, then Bunch-Kaufman's pivots (n). A: the nz values,
// then the factors.
constexpr int kBlockMagic = 0x424c4b31;  // "BLK1"
constexpr int kBlockHeader = 4;          // magic, n, 1 where the factors are dense, the analysis's generation

void block_fail(BlockKktScope::State& s, std::string why) {
  if (!s.failed) s.failed = true, s.why = std::move(why);
}

// IW after a factorisation: a header, then Lp (n + 1), Li (nnz(L)) and P (n). A: the matrix's nz
// values (Ipopt's, left in place), then Lx (nnz(L)) and D (n).
constexpr int kMagic = 0x4c444c31;  // "LDL1"
constexpr int kHeader = 4;          // magic, offset of Lx in A, nnz(L), n

int iw_needed(int n, int nnz_l) { return kHeader + (n + 1) + nnz_l + n; }
int a_needed(int n, int nz, int nnz_l) { return nz + nnz_l + n; }

// The full symmetric pattern (both triangles; duplicates kept, LDL sums them) in compressed
// columns, 0-based, and where each triplet's value goes (the second position -1 on the diagonal).
struct Columns {
  std::vector<int> p, i, slot_a, slot_b;
};

// False where an index is out of range.
bool columns(int n, int nz, const int* irn, const int* icn, Columns& c) {
  c.p.assign(static_cast<size_t>(n) + 1, 0);
  for (int t = 0; t < nz; ++t) {
    const int r = irn[t] - 1, s = icn[t] - 1;
    if (r < 0 || r >= n || s < 0 || s >= n) return false;
    ++c.p[static_cast<size_t>(s) + 1];
    if (r != s) ++c.p[static_cast<size_t>(r) + 1];
  }
  for (int k = 0; k < n; ++k) c.p[static_cast<size_t>(k) + 1] += c.p[static_cast<size_t>(k)];
  c.i.resize(static_cast<size_t>(c.p[static_cast<size_t>(n)]));
  c.slot_a.resize(static_cast<size_t>(nz));
  c.slot_b.assign(static_cast<size_t>(nz), -1);
  std::vector<int> next(c.p.begin(), c.p.end() - 1);
  for (int t = 0; t < nz; ++t) {
    const int r = irn[t] - 1, s = icn[t] - 1;
    const int a = next[static_cast<size_t>(s)]++;
    c.i[static_cast<size_t>(a)] = r;
    c.slot_a[static_cast<size_t>(t)] = a;
    if (r == s) continue;
    const int b = next[static_cast<size_t>(r)]++;
    c.i[static_cast<size_t>(b)] = s;
    c.slot_b[static_cast<size_t>(t)] = b;
  }
  return true;
}

extern "C" {
void bb_ldl_ma27a(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
                  int* iflag, int* icntl, double* cntl, int* info, double* ops) {
  ldl_ma27::analyse(n, nz, irn, icn, iw, liw, ikeep, iw1, nsteps, iflag, icntl, cntl, info, ops);
}
void bb_ldl_ma27b(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
                  int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info) {
  ldl_ma27::factorise(n, nz, irn, icn, a, la, iw, liw, ikeep, nsteps, maxfrt, iw1, icntl, cntl, info);
}
void bb_ldl_ma27c(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1,
                  int* nsteps, int* icntl, double* cntl) {
  ldl_ma27::solve(n, a, la, iw, liw, w, maxfrt, rhs, iw1, nsteps, icntl, cntl);
}
void bb_ldl_ma27i(int* icntl, double* cntl) { ldl_ma27::initialise(icntl, cntl); }
}

}  // namespace

void install_ldl_linear_solver() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(bb_ldl_ma27a, bb_ldl_ma27b, bb_ldl_ma27c, bb_ldl_ma27i); });
}

namespace ldl_ma27 {

std::atomic<long> factorisation_count{0}, block_factorisation_count{0}, dense_factorisation_count{0}, block_fallback_count{0};

long factorisations() { return factorisation_count.load(std::memory_order_relaxed); }
long block_factorisations() { return block_factorisation_count.load(std::memory_order_relaxed); }
long dense_factorisations() { return dense_factorisation_count.load(std::memory_order_relaxed); }
long block_fallbacks() { return block_fallback_count.load(std::memory_order_relaxed); }

namespace {
// MA27's sizes are ints: a workspace beyond them is refused (fatal)
bool fits_int(long size) { return size <= std::numeric_limits<int>::max(); }

void block_analyse(BlockKktScope::State& s, int N, int NZ, const int* irn, const int* icn, int* ikeep, int* nsteps, int* info,
                   double* ops) {
  std::string why;
  s.analysed = false;
  if (N != static_cast<int>(s.group_of_row.size())) {
    // Ipopt's restoration phase (its slacks add rows), or a variable Ipopt removed
    block_fail(s, "a KKT matrix of " + std::to_string(N) + " rows, not the grouped " + std::to_string(s.group_of_row.size()));
    info[0] = -1;
    return;
  }
  if (!s.factorisation.analyse(s.group_of_row, N, NZ, irn, icn, &why)) {
    block_fail(s, "the block factorisation's analysis: " + why);
    info[0] = -1;
    return;
  }
  const long need_a = NZ + static_cast<long>(s.factorisation.factor_doubles());
  const long need_iw = kBlockHeader + static_cast<long>(s.factorisation.factor_ints());
  if (!fits_int(need_a) || !fits_int(need_iw)) {
    block_fail(s, "a block factorisation of " + std::to_string(need_a) + " doubles, beyond MA27's int sizes");
    info[0] = -1;
    return;
  }
  s.analysed = true;
  s.dense_next = false;
  // the analysis is the scope's, not in Ipopt's arrays: its generation in IKEEP (and, after a
  // factorisation, in IW) lets a factorisation or solve of another analysis's arrays be caught
  ikeep[0] = ++s.generation;
  *nsteps = 1;
  *ops = static_cast<double>(s.factorisation.factor_doubles()) * s.factorisation.block_bandwidth();
  info[4] = static_cast<int>(need_a);
  info[5] = static_cast<int>(need_iw);
}

void block_factorise(BlockKktScope::State& s, int N, int NZ, double* a, int la, int* iw, int liw, const int* ikeep,
                     int* maxfrt, int* info) {
  if (!s.analysed || N != s.factorisation.rows() || NZ != s.factorisation.values() || ikeep[0] != s.generation) {
    block_fail(s, "a factorisation without its analysis");
    info[0] = -1;  // Ipopt: fatal
    return;
  }
  const long need_block = NZ + static_cast<long>(s.factorisation.factor_doubles());
  const long need_dense = NZ + static_cast<long>(s.factorisation.dense_doubles());
  const int need_iw = kBlockHeader + static_cast<int>(s.factorisation.factor_ints());
  if (liw < need_iw) {
    info[0] = -3, info[1] = need_iw;
    return;
  }
  if (la < need_block) {
    info[0] = -4, info[1] = static_cast<int>(need_block);
    return;
  }
  iw[0] = 0, iw[1] = N, iw[2] = 0, iw[3] = s.generation;  // no factors until they are complete
  *maxfrt = N;  // the solve's workspace W holds the permuted right-hand side
  BlockKktFactorisation::Outcome out;
  if (!s.dense_next) {
    out = s.factorisation.factorise(a, a + NZ, iw + kBlockHeader);
    block_factorisation_count.fetch_add(1, std::memory_order_relaxed);
    const bool trusted = out.status == BlockKktFactorisation::Status::kOk && out.growth <= s.max_growth;
    if (out.status != BlockKktFactorisation::Status::kNotFinite && !trusted) {
      // not trusted, or a group's Schur complement exactly singular (K need not be): the same
      // matrix dense (dsytrf), in a workspace Ipopt enlarges when asked
      if (N > BlockKktScope::kMaxDenseRows) {
        if (out.status == BlockKktFactorisation::Status::kSingular) {
          info[0] = 3, info[1] = out.rank;  // Ipopt perturbs
          return;
        }
        block_fail(s, "a multiplier of " + std::to_string(out.growth) + " in the block factorisation, and " +
                          std::to_string(N) + " rows, too many to factorise dense");
        info[0] = -1;  // Ipopt: fatal (the solve stops, and runs again with MUMPS)
        return;
      }
      if (!fits_int(need_dense)) {
        block_fail(s, "a dense factorisation of " + std::to_string(need_dense) + " doubles, beyond MA27's int sizes");
        info[0] = -1;
        return;
      }
      s.dense_next = true;
      if (la < need_dense) {
        info[0] = -4, info[1] = static_cast<int>(need_dense);  // Ipopt reallocates A and calls again
        return;
      }
    }
  }
  if (s.dense_next) {
    if (la < need_dense) {
      info[0] = -4, info[1] = static_cast<int>(need_dense);
      return;
    }
    s.dense_next = false;
    out = s.factorisation.factorise_dense(a, a + NZ, iw + kBlockHeader);
    ++s.dense_factorisations;
    dense_factorisation_count.fetch_add(1, std::memory_order_relaxed);
    iw[2] = 1;
  }
  switch (out.status) {
    case BlockKktFactorisation::Status::kNotFinite: info[0] = -5; return;  // Ipopt: singular, and it perturbs
    case BlockKktFactorisation::Status::kSingular: info[0] = 3, info[1] = out.rank; return;  // Ipopt perturbs
    case BlockKktFactorisation::Status::kOk: break;
  }
  info[14] = out.negative;
  iw[0] = kBlockMagic;
}
}  // namespace

void initialise(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;  // MA27's pivot tolerance (unused: no pivoting)
}

// MA27A: the ordering (AMD on the pattern) and the symbolic factorisation; IKEEP keeps P, the
// elimination tree and the column counts of L for the factorisations (Ipopt frees IW after this).
void analyse(int* n, int* nz, const int* irn, const int* icn, int*, int*, int* ikeep, int*, int* nsteps, int*, int*,
             double*, int* info, double* ops) {
  std::fill(info, info + 20, 0);
  const int N = *n, NZ = *nz;
  if (block_scope) return block_analyse(*block_scope, N, NZ, irn, icn, ikeep, nsteps, info, ops);
  Columns c;
  if (N < 1 || NZ < 0 || !columns(N, NZ, irn, icn, c)) {
    info[0] = -1;  // Ipopt treats any nonzero flag of the analysis as fatal
    return;
  }
  int* P = ikeep;
  int* parent = ikeep + N;
  int* lnz = ikeep + 2 * N;
  const int status = amd_order(N, c.p.data(), c.i.data(), P, nullptr, nullptr);
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) {
    info[0] = -1;
    return;
  }
  std::vector<int> lp(static_cast<size_t>(N) + 1), flag(static_cast<size_t>(N)), pinv(static_cast<size_t>(N));
  ldl_symbolic(N, c.p.data(), c.i.data(), lp.data(), parent, lnz, flag.data(), P, pinv.data());
  const int nnz_l = lp[static_cast<size_t>(N)];
  double flops = 0.0;
  for (int k = 0; k < N; ++k) flops += static_cast<double>(lnz[k]) * (lnz[k] + 3);
  *ops = flops;
  *nsteps = 1;
  info[4] = a_needed(N, NZ, nnz_l);
  info[5] = iw_needed(N, nnz_l);
}

// MA27B: the numeric factorisation of the nz values in A[0, nz) (triplets irn, icn).
void factorise(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep, int*,
               int* maxfrt, int*, int*, double*, int* info) {
  std::fill(info, info + 20, 0);
  const int N = *n, NZ = *nz;
  if (block_scope) return block_factorise(*block_scope, N, NZ, a, *la, iw, *liw, ikeep, maxfrt, info);
  const int* P = ikeep;
  int* parent = ikeep + N;
  std::vector<int> lnz(ikeep + 2 * N, ikeep + 3 * N);  // LDL rewrites its copy (partly, when it stops)
  int nnz_l = 0;
  for (int k = 0; k < N; ++k) nnz_l += lnz[static_cast<size_t>(k)];
  if (*liw < iw_needed(N, nnz_l)) {
    info[0] = -3, info[1] = iw_needed(N, nnz_l);
    return;
  }
  if (*la < a_needed(N, NZ, nnz_l)) {
    info[0] = -4, info[1] = a_needed(N, NZ, nnz_l);
    return;
  }
  Columns c;
  if (!columns(N, NZ, irn, icn, c)) {
    info[0] = -1;
    return;
  }
  std::vector<double> ax(c.i.size());
  for (int t = 0; t < NZ; ++t) {
    ax[static_cast<size_t>(c.slot_a[static_cast<size_t>(t)])] = a[t];
    if (c.slot_b[static_cast<size_t>(t)] >= 0) ax[static_cast<size_t>(c.slot_b[static_cast<size_t>(t)])] = a[t];
  }
  iw[1] = NZ, iw[2] = nnz_l, iw[3] = N;
  int* lp = iw + kHeader;
  int* li = lp + N + 1;
  int* p_copy = li + nnz_l;
  lp[0] = 0;
  for (int k = 0; k < N; ++k) lp[k + 1] = lp[k] + lnz[static_cast<size_t>(k)];
  std::copy(P, P + N, p_copy);
  double* lx = a + NZ;
  double* d = lx + nnz_l;
  std::vector<double> y(static_cast<size_t>(N));
  std::vector<int> pattern(static_cast<size_t>(N)), flag(static_cast<size_t>(N)), pinv(static_cast<size_t>(N));
  for (int k = 0; k < N; ++k) pinv[static_cast<size_t>(P[k])] = k;
  iw[0] = 0;  // no factors until they are complete (a solve after a failure gives NaN, never reads half of them)
  const int rank = ldl_numeric(N, c.p.data(), c.i.data(), ax.data(), lp, parent, lnz.data(), li, lx, d, y.data(),
                               pattern.data(), flag.data(), const_cast<int*>(P), pinv.data());
  factorisation_count.fetch_add(1, std::memory_order_relaxed);
  int negative = 0;
  for (int k = 0; k < rank; ++k) negative += d[k] < 0.0 ? 1 : 0;
  const bool finite = std::all_of(d, d + rank, [](double x) { return std::isfinite(x); });
  *maxfrt = N;  // the solve's workspace W (size maxfrt) holds the permuted right-hand side
  info[14] = negative;
  // a zero pivot, in AMD's order without pivoting: a leading principal minor vanished, reported as
  // MA27's "singular" (INFO(2) the pivot's index, where MA27 gives the rank), and Ipopt perturbs
  // the matrix. Exact only for a positive semidefinite matrix; rare in floating point otherwise.
  if (!finite) info[0] = -5;
  else if (rank < N) info[0] = 3, info[1] = rank;
  else iw[0] = kMagic;
}

// MA27C: rhs := A^-1 rhs with the factors in A and IW.
void solve(int* n, double* a, int*, int* iw, int*, double* w, int*, double* rhs, int*, int*, int*, double*) {
  if (block_scope && iw[0] == kBlockMagic && iw[1] == *n && iw[3] == block_scope->generation &&
      block_scope->factorisation.rows() == *n) {
    // the nz values precede the factors: their count is the analysis's (entry per triplet)
    const double* factors = a + block_scope->factorisation.values();
    if (iw[2] == 1) block_scope->factorisation.solve_dense(factors, iw + kBlockHeader, rhs, w);
    else block_scope->factorisation.solve(factors, iw + kBlockHeader, rhs, w);
    return;
  }
  if (iw[0] != kMagic) {  // no complete factors (a failed factorisation): no answer, and not a silent one
    std::fill(rhs, rhs + *n, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int N = iw[3], nnz_l = iw[2];
  int* lp = iw + kHeader;
  int* li = lp + N + 1;
  int* P = li + nnz_l;
  double* lx = a + iw[1];
  double* d = lx + nnz_l;
  ldl_perm(N, w, rhs, P);
  ldl_lsolve(N, w, lp, li, lx);
  ldl_dsolve(N, w, d);
  ldl_ltsolve(N, w, lp, li, lx);
  ldl_permt(N, rhs, w, P);
}

}  // namespace ldl_ma27

BlockKktScope::BlockKktScope(std::vector<int> group_of_row, double max_growth) : state_(std::make_unique<State>()) {
  state_->group_of_row = std::move(group_of_row);
  state_->max_growth = max_growth;
  block_scope = state_.get();
}
BlockKktScope::~BlockKktScope() {
  if (state_->failed) ldl_ma27::block_fallback_count.fetch_add(1, std::memory_order_relaxed);
  block_scope = nullptr;
}
bool BlockKktScope::failed() const { return state_->failed; }
const std::string& BlockKktScope::why() const { return state_->why; }
long BlockKktScope::dense_factorisations() const { return state_->dense_factorisations; }

}  // namespace bb::deform
