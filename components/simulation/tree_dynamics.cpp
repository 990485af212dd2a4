#include "components/simulation/tree_dynamics_internal.hpp"

namespace ambidex::simulation::internal {

// ldlt_ is sized in place: Eigen 3.4's LDLT(size) leaves its ComputationInfo unset, and
// assigning such an LDLT reads that indeterminate enum (UBSan: invalid enum load).
TreeDynamics::TreeDynamics(const BodyPlan& plan, const Eigen::Vector3d& gravity)
    : gravity_(gravity), ldlt_(static_cast<Eigen::Index>(plan.joints.size())) {
  const auto n = static_cast<Eigen::Index>(plan.joints.size());
  bodies_.resize(plan.bodies.size());
  for (std::size_t b = 1; b < plan.bodies.size(); ++b) {
    const PlannedBody& pb = plan.bodies[b];
    Body& body = bodies_[b];
    body.parent = pb.parent;
    body.kind = pb.kind;
    body.joint = pb.joint;
    body.R_PF = pb.X_PF.linear();
    body.p_PF = pb.X_PF.translation();
    body.axis = pb.axis.normalized();
    body.mass = pb.mass;
    body.com = pb.com;
    const Eigen::Vector3d& c = pb.com;
    body.I_com =
        pb.inertia - pb.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  work_.resize(bodies_.size());
  poses_.resize(bodies_.size());
  u_ = Eigen::VectorXd::Zero(n);
  mass_ = Eigen::MatrixXd::Zero(n, n);
  unit_ = Eigen::VectorXd::Zero(n);
  column_ = Eigen::VectorXd::Zero(n);
}

void TreeDynamics::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  u_ = u;
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const Work& P = work_[static_cast<std::size_t>(body.parent)];
    Work& W = work_[b];
    W.R = P.R * body.R_PF;
    W.p = P.p + P.R * body.p_PF;
    W.a = W.R * body.axis;
    const double qj = body.joint >= 0 ? q[body.joint] : 0.0;
    const double uj = body.joint >= 0 ? u[body.joint] : 0.0;
    const Eigen::Vector3d r = W.p - P.p;  // before the slider's travel: rigid in the parent
    W.w = P.w;
    W.v = P.v + P.w.cross(r);
    if (body.kind == MobilizerKind::kPin) {
      W.R = W.R * Eigen::AngleAxisd(qj, body.axis).toRotationMatrix();
      W.w += W.a * uj;
    } else if (body.kind == MobilizerKind::kSlider) {
      W.p += W.a * qj;
      W.v += P.w.cross(W.a * qj) + W.a * uj;
    }
    W.f_ext.setZero();
    W.n_ext.setZero();
    poses_[b].pose.linear() = W.R;
    poses_[b].pose.translation() = W.p;
  }
}

void TreeDynamics::AddForce(int body, const Eigen::Vector3d& point_world,
                            const Eigen::Vector3d& force_world) {
  Work& W = work_[static_cast<std::size_t>(body)];
  W.f_ext += force_world;
  W.n_ext += (point_world - W.p).cross(force_world);
}

void TreeDynamics::InverseDynamics(const Eigen::VectorXd& udot, Eigen::VectorXd& tau) {
  Rnea(udot, true, tau);
}

void TreeDynamics::Rnea(const Eigen::VectorXd& udot, bool full, Eigen::VectorXd& tau) {
  // Gravity as an upward acceleration of the ground (the classic RNEA trick).
  work_[0].alpha.setZero();
  work_[0].acc = full ? Eigen::Vector3d(-gravity_) : Eigen::Vector3d::Zero();
  work_[0].w.setZero();
  work_[0].v.setZero();
  work_[0].f.setZero();
  work_[0].n.setZero();
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const Work& P = work_[static_cast<std::size_t>(body.parent)];
    Work& W = work_[b];
    const double uj = full && body.joint >= 0 ? u_[body.joint] : 0.0;
    const double ud = body.joint >= 0 ? udot[body.joint] : 0.0;
    const Eigen::Vector3d r = W.p - P.p;
    const Eigen::Vector3d wp = full ? P.w : Eigen::Vector3d::Zero();
    W.alpha = P.alpha;
    W.acc = P.acc + P.alpha.cross(r) + wp.cross(wp.cross(r));
    if (body.kind == MobilizerKind::kPin) {
      W.alpha += W.a * ud + wp.cross(W.a * uj);
    } else if (body.kind == MobilizerKind::kSlider) {
      W.acc += 2.0 * wp.cross(W.a * uj) + W.a * ud;
    }
    const Eigen::Vector3d w = full ? W.w : Eigen::Vector3d::Zero();
    const Eigen::Vector3d rc = W.R * body.com;
    const Eigen::Vector3d a_c = W.acc + W.alpha.cross(rc) + w.cross(w.cross(rc));
    const Eigen::Matrix3d I = W.R * body.I_com * W.R.transpose();
    const Eigen::Vector3d m_a = body.mass * a_c;
    W.f = m_a;
    W.n = I * W.alpha + w.cross(I * w) + rc.cross(m_a);
    if (full) {
      W.f -= W.f_ext;
      W.n -= W.n_ext;
    }
  }
  for (std::size_t b = bodies_.size() - 1; b >= 1; --b) {
    const Body& body = bodies_[b];
    Work& W = work_[b];
    if (body.joint >= 0) {
      tau[body.joint] = body.kind == MobilizerKind::kPin ? W.a.dot(W.n) : W.a.dot(W.f);
    }
    Work& P = work_[static_cast<std::size_t>(body.parent)];
    P.f += W.f;
    P.n += W.n + (W.p - P.p).cross(W.f);
  }
}

void TreeDynamics::SolveMass(const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  const Eigen::Index n = mass_.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    unit_.setZero();
    unit_[j] = 1.0;
    Rnea(unit_, false, column_);
    mass_.col(j) = column_;
  }
  ldlt_.compute(mass_);
  out = ldlt_.solve(x);
}

}  // namespace ambidex::simulation::internal
