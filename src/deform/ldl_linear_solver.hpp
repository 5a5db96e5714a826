#pragma once
// A sparse LDL^T factorisation of Ipopt's KKT matrices (SuiteSparse's AMD ordering and LDL), given
// to Ipopt through the MA27 calling convention of its HSL loader (LSL_setMA27), so that Ipopt's
// option linear_solver = ma27 runs it. Every piece of state lives in the arrays Ipopt owns and
// passes in (IKEEP: the ordering and the elimination tree; A and IW: the factors), so the solver
// is reentrant: unlike MUMPS, which keeps global state and allows one solve per process, two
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
// run_ipopt (ipopt_run.hpp) therefore runs every problem with constraints with MUMPS, whatever
// the option says.

namespace bb::deform {

/// Registers the solver with Ipopt's HSL loader (once per process; thread-safe). After it,
/// linear_solver = ma27 in any Ipopt solve of the process means this solver.
void install_ldl_linear_solver();

/// The MA27 entry points, exposed for the tests (Fortran conventions: 1-based indices, every
/// argument by pointer; only the arguments Ipopt's Ma27TSolverInterface uses are meaningful).
namespace ldl_ma27 {
/// Numeric factorisations so far in the process (all threads): how a test sees Ipopt call this solver.
[[nodiscard]] long factorisations();
void initialise(int* icntl, double* cntl);
void analyse(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
             int* iflag, int* icntl, double* cntl, int* info, double* ops);
void factorise(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
               int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
void solve(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1, int* nsteps,
           int* icntl, double* cntl);
}  // namespace ldl_ma27

}  // namespace bb::deform
