#include "selfmotion/singular_branches.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "rikc/forward_map.hpp"

namespace bb::selfmotion {
namespace {

struct Geometry {
  TaskJacobian J;
  JointMatrix W;
};

Geometry geometry(const SelfMotionTracer& tracer, const JointVector& q) {
  Geometry g;
  TaskVector x;
  rikc::forward_map(tracer.chain(), tracer.space(), q, x, &g.J);
  rikc::weighting_matrix(tracer.chain(), tracer.options().criterion, q, g.W);
  return g;
}

}  // namespace

std::vector<JointVector> branch_directions(SelfMotionTracer& tracer, const JointVector& q_s, double singular_tolerance) {
  const int n = tracer.chain().joint_coordinates(), m = tracer.space().dim();
  const Geometry g = geometry(tracer, q_s);
  const Eigen::LLT<JointMatrix> llt(g.W);
  BoundedMatrix<kMaxJointCoordinates, kMaxTaskCoordinates> at = g.J.transpose();
  llt.matrixL().solveInPlace(at);
  const TaskJacobian A = at.transpose();  // J W^-1/2
  const Eigen::JacobiSVD<TaskJacobian> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  if (s[m - 1] > singular_tolerance * s[0])
    throw InvalidInput("selfmotion: the configuration is not singular (sigma_min / sigma_max = " +
                       std::to_string(s[m - 1] / s[0]) + ")");
  const TaskVector u = svd.matrixU().col(m - 1);  // left null vector of J
  JointVector d[2];
  for (int k = 0; k < 2; ++k) {
    d[k] = svd.matrixV().col(m - 1 + k);
    llt.matrixU().solveInPlace(d[k]);  // W^-1/2 v
  }
  // B_ij = u^T D^2 f[d_i, d_j] by central differences of J (error ~ h^2 |D^3 f|)
  const double h = 1e-5;
  Eigen::Matrix2d B;
  for (int j = 0; j < 2; ++j) {
    const Geometry gp = geometry(tracer, q_s + h * d[j]), gm = geometry(tracer, q_s - h * d[j]);
    for (int i = 0; i < 2; ++i) B(i, j) = u.dot((gp.J - gm.J) * d[i]) / (2.0 * h);
  }
  B = 0.5 * (B + B.transpose()).eval();
  const double disc = B(0, 1) * B(0, 1) - B(0, 0) * B(1, 1);
  std::vector<JointVector> out;
  if (disc < 0.0) return out;  // an isolated solution: no branch leaves it
  const double r = std::sqrt(disc);
  Eigen::Vector2d ab[2];
  if (std::abs(B(0, 0)) >= std::abs(B(1, 1))) {
    ab[0] = {-B(0, 1) + r, B(0, 0)};
    ab[1] = {-B(0, 1) - r, B(0, 0)};
  } else {
    ab[0] = {B(1, 1), -B(0, 1) + r};
    ab[1] = {B(1, 1), -B(0, 1) - r};
  }
  if (B.cwiseAbs().maxCoeff() == 0.0) ab[0] = {1, 0}, ab[1] = {0, 1};  // degenerate: every direction
  for (const auto& c : ab) {
    JointVector dir = c[0] * d[0] + c[1] * d[1];
    dir /= std::sqrt(dir.dot(g.W * dir));
    out.push_back(dir);
    out.push_back(-dir);
  }
  (void)n;
  return out;
}

SingularBranches trace_branches(SelfMotionTracer& tracer, const TaskVector& x, const JointVector& q_s, double offset) {
  SingularBranches out;
  out.directions = branch_directions(tracer, q_s);
  TraceOptions one_way = tracer.options();
  one_way.both_directions = false;
  SelfMotionTracer forward(tracer.chain(), tracer.space(), one_way);
  const int n = tracer.chain().joint_coordinates(), m = tracer.space().dim();
  const Geometry gs = geometry(tracer, q_s);
  out.branch_of_direction.assign(out.directions.size(), -1);
  for (size_t k = 0; k < out.directions.size(); ++k) {
    if (out.branch_of_direction[k] >= 0) continue;  // the far end of a loop traced already
    const JointVector& d = out.directions[k];
    // first point: a step along d, corrected orthogonally to d (augmented Newton, regular here)
    JointVector q = q_s + offset * d;
    TaskVector fx, e;
    TaskJacobian J;
    for (int it = 0; it < 30; ++it) {
      rikc::forward_map(tracer.chain(), tracer.space(), q, fx, &J);
      rikc::task_difference(tracer.space(), fx, x, e);
      if (e.lpNorm<Eigen::Infinity>() < 1e-13) break;
      JointMatrix M(n, n);
      M.topRows(m) = J;
      M.row(m) = (gs.W * d).transpose();
      JointVector rhs = JointVector::Zero(n);
      rhs.head(m) = -e;
      q += M.partialPivLu().solve(rhs);
    }
    const SelfMotionPath path = forward.trace(x, q, &d);
    const double first = std::sqrt((q - q_s).dot(gs.W * (q - q_s)));
    std::vector<double> psi{0.0};
    std::vector<JointVector> qs{q_s}, dqs{d};
    for (const double v : path.arc_lengths()) psi.push_back(first + v);
    for (const JointVector& v : path.configurations()) qs.push_back(v);
    for (const JointVector& v : path.tangents()) dqs.push_back(v);
    SelfMotionStop lower{StopReason::kSingularity, 0.0, -1, false, 0.0};
    SelfMotionStop upper = path.upper_stop();
    upper.psi += first;
    const int index = static_cast<int>(out.branches.size());
    out.branch_of_direction[k] = index;
    // A branch that ends back at q_s arrives along the reverse of another direction: one loop.
    if (upper.reason == StopReason::kSingularity && wrapped_difference(qs.back(), q_s, path.angle_coordinates()).norm() < 1e-6) {
      // the arrival direction: the chord from the last sample farther than 1e-3 (closer ones are
      // bent by the unfolding of the bifurcation at the Newton tolerance)
      size_t j0 = qs.size() - 2;
      while (j0 > 0 && wrapped_difference(qs.back(), qs[j0], path.angle_coordinates()).norm() < 1e-3) --j0;
      const JointVector arrival = -wrapped_difference(qs.back(), qs[j0], path.angle_coordinates());
      for (size_t j = 0; j < out.directions.size(); ++j) {
        if (j == k || out.branch_of_direction[j] >= 0) continue;
        const double c = arrival.dot(out.directions[j]) / (arrival.norm() * out.directions[j].norm());
        if (c > 0.99) out.branch_of_direction[j] = index;
      }
    }
    out.branches.emplace_back(std::move(psi), std::move(qs), std::move(dqs), lower, upper, path.angle_coordinates());
  }
  return out;
}

}  // namespace bb::selfmotion
