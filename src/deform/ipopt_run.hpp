#pragma once
// One Ipopt solve with the toolkit's options (shared by the reduced and the full-space methods, so
// that both are compared under the same settings).
#include <IpTNLP.hpp>
#include <string>
#include <vector>

#include "deform/ipopt_deformation.hpp"

namespace bb::deform {

struct IpoptRun {
  std::string status;  ///< Ipopt's return status, as text
  int iterations = 0;
  /// The block LDL^T refused a factorisation (ldl_linear_solver.hpp: BlockKktScope): the solve is
  /// not to be trusted, and the caller solves again with MUMPS. `why`: one line.
  bool block_factorisation_failed = false;
  std::string block_factorisation_why;
};

/// Limited-memory Hessian, adaptive barrier, tolerance and iteration limit from `options`. Throws
/// bb::InvalidInput naming `what` when Ipopt cannot be initialised. The linear solver: with
/// LinearSolver::kLdl, the toolkit's LDL^T where the problem has no constraints, its block LDL^T
/// where `kkt_groups` says how the KKT rows group (block_kkt_factorisation.hpp), both reentrant, so
/// such solves run at once on several threads; MUMPS otherwise, one solve at a time in the process.
IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const IpoptOptions& options, const std::string& what,
                   const std::vector<int>* kkt_groups = nullptr);

}  // namespace bb::deform
