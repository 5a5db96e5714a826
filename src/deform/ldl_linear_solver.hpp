#pragma once
// A sparse LDL^T factorisation of Ipopt's KKT matrices (SuiteSparse's AMD ordering and LDL), given
// to Ipopt through the MA27 calling convention of its HSL loader (LSL_setMA27), so that Ipopt's
// option linear_solver = ma27 runs it. Every piece of state lives in the arrays Ipopt owns and
// passes in (IKEEP: the ordering and the elimination tree; A and IW: the factors; the block LDL^T
// below keeps its analysis in the thread's BlockKktScope instead), so the solver is reentrant: unlike MUMPS, which keeps global state and allows one solve per process, two
// deformations may run at once on two threads (LinearSolver::kLdl in IpoptOptions).
//
// No pivoting: the ordering is AMD's, fixed at the analysis; a zero pivot is reported as a
// singular matrix (MA27's IFLAG = 3), the inertia is the signs of D (Sylvester). That is sound
// where Ipopt's KKT matrix is H + Sigma + delta_w I, a problem without equality constraints (the
// dense reduced form, ipopt_deformation.hpp): Ipopt asks for no negative eigenvalue, and LDL^T
// without pivoting of a positive definite matrix is the Cholesky factorisation, stable; a negative
// or zero pivot means not positive definite, and Ipopt raises delta_w. It is not sound for saddle
// points [H J^T; J 0] (the sparse form): AMD may eliminate a constraint row first (a zero pivot),
// and past Ipopt's delta_c perturbation the sparse form's factors grew to |L| ~ 1e10 with a wrong
// inertia (measured in session 19 on test_ldl_linear_solver's problems, docs/performance.md).
// Saddle points therefore go to a second factorisation behind the same entry points, the block
// LDL^T of block_kkt_factorisation.hpp, for a problem that says how its KKT rows group
// (BlockKktScope: the sparse deformation's knots); every other problem with constraints runs with
// MUMPS (run_ipopt, ipopt_run.hpp).
#include <memory>
#include <string>
#include <vector>

namespace bb::deform {

/// While one lives on a thread, an Ipopt solve on that thread with linear_solver = ma27 whose KKT
/// matrix has group_of_row.size() rows (Ipopt's order: the variables, then the equality
/// constraints' multipliers) factorises by BlockKktFactorisation with these groups. An elimination
/// it does not trust (a multiplier |L_ij| of the equilibrated matrix above max_growth: a group's
/// Schur complement near singular; or one exactly singular, which K need not be) is done again
/// dense (Bunch-Kaufman over all rows), in a
/// workspace Ipopt enlarges on MA27's "LA too small", up to kMaxDenseRows rows. A larger matrix
/// not trusted, or a matrix of another size (Ipopt's restoration phase: its slacks add rows), fails
/// as fatal and sets failed(): the caller then solves again with MUMPS. Scopes do not nest.
///
/// kMaxGrowth: the sparse form's equilibrated KKT matrices are ill-conditioned in their own right
/// (a knot's spline equations couple its second derivatives by h/6 and the node positions by 1/h:
/// scaled condition numbers of 1e10 at 157 nodes), and multipliers of 1e8-5e8 are common on
/// ch3_general; Ipopt checks every solve's residual and refines it (PDFullSpaceSolver), and
/// perturbs the matrix where refinement fails. Measured on ch3_general (docs/performance.md): with
/// the bound at 1e12, 23 of ~100,000 factorisations are done again dense, and every deformation
/// takes the iterations it takes with no bound at all.
class BlockKktScope {
 public:
  static constexpr double kMaxGrowth = 1e12;
  static constexpr int kMaxDenseRows = 2500;  ///< 5 GFlop: about a second
  explicit BlockKktScope(std::vector<int> group_of_row, double max_growth = kMaxGrowth);
  ~BlockKktScope();
  BlockKktScope(const BlockKktScope&) = delete;
  BlockKktScope& operator=(const BlockKktScope&) = delete;
  [[nodiscard]] bool failed() const;
  [[nodiscard]] const std::string& why() const;  ///< why it failed, one line
  [[nodiscard]] long dense_factorisations() const;  ///< block factorisations done again dense in this scope

  struct State;

 private:
  std::unique_ptr<State> state_;
};

/// Registers the solver with Ipopt's HSL loader (once per process; thread-safe). After it,
/// linear_solver = ma27 in any Ipopt solve of the process means this solver.
void install_ldl_linear_solver();

/// The MA27 entry points, exposed for the tests (Fortran conventions: 1-based indices, every
/// argument by pointer; only the arguments Ipopt's Ma27TSolverInterface uses are meaningful).
namespace ldl_ma27 {
/// Numeric factorisations so far in the process (all threads) by AMD's LDL^T, and by the block
/// LDL^T: how a test sees Ipopt call these solvers.
[[nodiscard]] long factorisations();
[[nodiscard]] long block_factorisations();
[[nodiscard]] long dense_factorisations();  ///< block factorisations done again dense
[[nodiscard]] long block_fallbacks();       ///< block scopes that failed (their solves ran again with MUMPS)
void initialise(int* icntl, double* cntl);
void analyse(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
             int* iflag, int* icntl, double* cntl, int* info, double* ops);
void factorise(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
               int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
void solve(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1, int* nsteps,
           int* icntl, double* cntl);
}  // namespace ldl_ma27

}  // namespace bb::deform
