#pragma once
// One Ipopt solve with the toolkit's options (shared by the reduced and the full-space methods, so
// that both are compared under the same settings).
#include <IpTNLP.hpp>
#include <string>

#include "deform/ipopt_deformation.hpp"

namespace bb::deform {

struct IpoptRun {
  std::string status;  ///< Ipopt's return status, as text
  int iterations = 0;
};

/// Limited-memory Hessian, adaptive barrier, tolerance and iteration limit from `options`. Throws
/// bb::InvalidInput naming `what` when Ipopt cannot be initialised.
IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const IpoptOptions& options, const std::string& what);

}  // namespace bb::deform
