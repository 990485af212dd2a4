// Simbody implementation of the Simulator (C++17 translation unit: Simbody 3.7 headers do not
// compile as C++20).
//
// Debian's Simbody 3.7 is built without NDEBUG, and SimTK::StateImpl (inline in the headers) has
// extra members unless NDEBUG is defined: a translation unit compiled with -DNDEBUG (Release,
// RelWithDebInfo) disagrees with the library about the layout and crashes in realizeTopology().
// So this file, the only one that includes <Simbody.h>, always compiles without NDEBUG.
#undef NDEBUG
#include "components/simulation/simulator.hpp"

#include <Simbody.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "components/simulation/body_plan_internal.hpp"
#include "components/simulation/command_channel.hpp"
#include "components/simulation/encoder_model.hpp"
#include "components/simulation/random_streams.hpp"
#include "components/simulation/scene_contact.hpp"
#include "components/simulation/tree_dynamics_internal.hpp"
#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::simulation {
namespace {

SimTK::Vec3 ToSimTK(const Eigen::Vector3d& v) {
  return SimTK::Vec3(v.x(), v.y(), v.z());
}
Eigen::Vector3d ToEigen(const SimTK::Vec3& v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

SimTK::Transform ToSimTK(const Eigen::Isometry3d& x) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m(i, j) = x.linear()(i, j);
  return SimTK::Transform(SimTK::Rotation(m, true), ToSimTK(Eigen::Vector3d(x.translation())));
}

Eigen::Isometry3d ToEigen(const SimTK::Transform& X) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      x.linear()(i, j) = X.R().asMat33()(i, j);
  x.translation() = ToEigen(X.p());
  return x;
}

/// A rotation whose `axis` column (z for pins, x for sliders) is the unit vector a.
SimTK::Rotation AlignAxis(const Eigen::Vector3d& a, SimTK::CoordinateAxis axis) {
  return SimTK::Rotation(SimTK::UnitVec3(ToSimTK(a)), axis);
}

struct Push {
  int body = 0;
  Eigen::Vector3d point_B;
  Eigen::Vector3d force_G;
  double start = 0.0, end = 0.0;
};

/// Everything outside the multibody that loads it: scripted pushes, grasped payloads and scene
/// contact. Read by LoadForce whenever Simbody realizes Stage::Dynamics.
struct Loads {
  const SimTK::SimbodyMatterSubsystem* matter = nullptr;
  const std::vector<SimTK::MobilizedBodyIndex>* body_index = nullptr;
  SimTK::Vec3 gravity;
  std::vector<Push> pushes;
  SceneContact contact;
  mutable std::vector<BodyPose> body_poses;  ///< scratch for the contact query
  mutable std::vector<ContactForce> contact_forces;
  mutable double contact_force_total = 0.0;

  void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces) const {
    const double t = s.getTime();
    for (const Push& p : pushes) {
      if (t + 1e-12 < p.start || t + 1e-12 >= p.end) continue;
      matter->getMobilizedBody((*body_index)[p.body])
          .applyForceToBodyPoint(s, ToSimTK(p.point_B), ToSimTK(p.force_G), body_forces);
    }
    // Grasped objects hang on their hand; contact pushes on the touching links.
    contact.ForEachPayload([&](int body, const Eigen::Vector3d& com_B, double mass) {
      matter->getMobilizedBody((*body_index)[body])
          .applyForceToBodyPoint(s, ToSimTK(com_B), mass * gravity, body_forces);
    });
    if (contact.empty()) {
      contact_force_total = 0.0;
      return;
    }
    auto& poses = body_poses;
    for (std::size_t b = 0; b < poses.size(); ++b) {
      poses[b].pose = ToEigen(matter->getMobilizedBody((*body_index)[b]).getBodyTransform(s));
    }
    contact.Compute(poses, contact_forces);
    contact_force_total = 0.0;
    for (const ContactForce& f : contact_forces) {
      const SimTK::MobilizedBody& mobod = matter->getMobilizedBody((*body_index)[f.body]);
      const SimTK::Vec3 point_B = ~mobod.getBodyTransform(s) * ToSimTK(f.point_world);
      mobod.applyForceToBodyPoint(s, point_B, ToSimTK(f.force_world), body_forces);
      contact_force_total += f.force_world.norm();
    }
  }
};

class LoadForce final : public SimTK::Force::Custom::Implementation {
 public:
  explicit LoadForce(const Loads* loads) : loads_(loads) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& /*mobility_forces*/) const override {
    loads_->Apply(s, body_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& /*s*/) const override { return 0.0; }

 private:
  const Loads* loads_;
};

/// The servo's motor torques as Simbody mobility forces: the torques of the last servo tick
/// (owned by the Simulator, held constant over the servo period). Only the sensor samples
/// realize the system's forces; the servo tick itself calls the matter operators directly.
class ServoForce final : public SimTK::Force::Custom::Implementation {
 public:
  ServoForce(const Eigen::VectorXd* tau, const std::vector<int>* u_index)
      : tau_(tau), u_index_(u_index) {}
  void calcForce(const SimTK::State& /*s*/, SimTK::Vector_<SimTK::SpatialVec>& /*body_forces*/,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& mobility_forces) const override {
    for (std::size_t j = 0; j < u_index_->size(); ++j)
      mobility_forces[(*u_index_)[j]] += (*tau_)[static_cast<Eigen::Index>(j)];
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& /*s*/) const override { return 0.0; }

 private:
  const Eigen::VectorXd* tau_;
  const std::vector<int>* u_index_;
};

}  // namespace

struct Simulator::Impl {
  SimulatorParams params;
  internal::BodyPlan plan;
  std::string urdf_path;
  std::vector<std::string> joint_names;
  std::vector<std::string> sensor_names;
  Eigen::VectorXd lower, upper, velocity_limit;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBodyIndex> body_index;
  std::vector<int> q_index;
  std::vector<int> u_index;
  SimTK::State state;
  Loads loads;
  // The servo tick's dynamics and scratch (sized once; the tick does not allocate).
  std::unique_ptr<internal::TreeDynamics> dynamics;
  Eigen::VectorXd udot_desired, needed, bias, torque_excess, udot_correction;

  double dt = 1e-3;
  std::uint64_t steps = 0;
  std::uint64_t joint_state_every = 10;
  std::uint64_t wrench_every = 10;

  CommandChannel channel;
  EncoderModel encoder;
  Eigen::VectorXd target;        ///< latest delivered command
  Eigen::VectorXd rate;          ///< reference velocity of the servo (command after the limits)
  Eigen::VectorXd acceleration;  ///< reference acceleration over the coming tick
  Eigen::VectorXd rate_next;     ///< reference velocity at the end of the coming tick
  Eigen::VectorXd q_ref;         ///< reference position: the integrated reference velocity
  Eigen::VectorXd q;             ///< true positions
  Eigen::VectorXd u;             ///< true velocities
  Eigen::VectorXd udot;          ///< true accelerations of the last tick
  Eigen::VectorXd tau;           ///< motor torques of the last tick (within effort_limit)
  Eigen::VectorXd effort_limit;  ///< per-joint torque limit [Nm or N]
  bool saturated = false;        ///< a joint was at its torque limit in the last tick
  double last_command_time = -std::numeric_limits<double>::infinity();
  bool watchdog = true;

  JointState measured;
  JointState truth;
  std::vector<Wrench> wrenches;
  std::mt19937_64 ft_rng;
  std::normal_distribution<double> normal{0.0, 1.0};

  bool paced = false;
  std::chrono::steady_clock::time_point wall_origin;
  double sim_origin = 0.0;

  Impl(const std::string& path, SimulatorParams p)
      : params((p.Validate(), std::move(p))),
        plan(internal::PlanBodies(path, params)),
        urdf_path(path),
        channel(plan.joints.size(),
                CommandChannelParams{params.command_lag_s, params.command_drop_probability, 256,
                                     params.seed}),
        encoder(plan.joints.size(),
                EncoderModelParams{params.encoder_offset_std, params.encoder_noise_std,
                                   params.encoder_quantum, params.seed}),
        ft_rng(MakeStream(params.seed, RandomStream::kForceTorqueNoise)) {
    const auto n = static_cast<Eigen::Index>(plan.joints.size());
    lower.resize(n);
    upper.resize(n);
    velocity_limit.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const internal::PlannedJoint& joint = plan.joints[j];
      joint_names.push_back(joint.name);
      lower[j] = joint.lower;
      upper[j] = joint.upper;
      velocity_limit[j] = joint.velocity;
    }
    effort_limit.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double e = plan.joints[static_cast<std::size_t>(j)].effort;
      effort_limit[j] = e > 0.0 && std::isfinite(e) ? e : params.default_effort_limit;
    }
    for (const auto& [name, offset] : params.encoder_offsets) {
      const auto it = std::find(joint_names.begin(), joint_names.end(), name);
      AMBIDEX_THROW_UNLESS(it != joint_names.end(), InputError,
                           "SimulatorParams.encoder_offsets: '{}' is not a joint of {} "
                           "(joints: {})",
                           name, path, fmt::join(joint_names, ", "));
      encoder.SetOffset(static_cast<std::size_t>(it - joint_names.begin()), offset);
    }
    for (const internal::PlannedSensor& s : plan.sensors)
      sensor_names.push_back(s.name);
    dt = 1.0 / params.servo_rate_hz;
    joint_state_every =
        static_cast<std::uint64_t>(std::llround(params.servo_rate_hz / params.joint_state_rate_hz));
    wrench_every =
        static_cast<std::uint64_t>(std::llround(params.servo_rate_hz / params.wrench_rate_hz));

    target = Eigen::VectorXd::Zero(n);
    q = Eigen::VectorXd::Zero(n);
    u = Eigen::VectorXd::Zero(n);
    udot = Eigen::VectorXd::Zero(n);
    tau = Eigen::VectorXd::Zero(n);
    Build();
    for (Eigen::Index j = 0; j < n; ++j)
      q[j] = std::clamp(0.0, lower[j], upper[j]);
    q_ref = q;
    for (JointState* js : {&measured, &truth}) {
      js->position = Eigen::VectorXd::Zero(n);
      js->velocity = Eigen::VectorXd::Zero(n);
      js->effort = Eigen::VectorXd::Zero(n);
    }
    wrenches.resize(plan.sensors.size());
    WriteState();
    ComputeTorques();
    SampleTruth();
  }

  void Build() {
    matter.setShowDefaultGeometry(false);
    SimTK::Force::Gravity(forces, matter, ToSimTK(params.gravity));
    body_index.resize(plan.bodies.size());
    body_index[0] = SimTK::GroundIndex;
    rate = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(plan.joints.size()));
    acceleration = Eigen::VectorXd::Zero(rate.size());
    rate_next = Eigen::VectorXd::Zero(rate.size());
    for (std::size_t b = 1; b < plan.bodies.size(); ++b) {
      const internal::PlannedBody& pb = plan.bodies[b];
      SimTK::Mat33 inertia;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
          inertia(i, k) = pb.inertia(i, k);
      const SimTK::Body::Rigid body(
          SimTK::MassProperties(pb.mass, ToSimTK(pb.com), SimTK::Inertia(inertia)));
      SimTK::MobilizedBody& parent = matter.updMobilizedBody(body_index[pb.parent]);
      const SimTK::Transform X_PF0 = ToSimTK(pb.X_PF);
      switch (pb.kind) {
        case internal::MobilizerKind::kPin:
        case internal::MobilizerKind::kSlider: {
          const bool pin = pb.kind == internal::MobilizerKind::kPin;
          const SimTK::Rotation R_FA =
              pin ? AlignAxis(pb.axis, SimTK::ZAxis) : AlignAxis(pb.axis, SimTK::XAxis);
          const SimTK::Transform X_PF(X_PF0.R() * R_FA, X_PF0.p());
          const SimTK::Transform X_BM(R_FA, SimTK::Vec3(0));
          SimTK::MobilizedBody mobod =
              pin ? SimTK::MobilizedBody(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM))
                  : SimTK::MobilizedBody(SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM));
          body_index[b] = mobod.getMobilizedBodyIndex();
          break;
        }
        case internal::MobilizerKind::kWeld: {
          SimTK::MobilizedBody::Weld weld(parent, X_PF0, body, SimTK::Transform());
          body_index[b] = weld.getMobilizedBodyIndex();
          break;
        }
        case internal::MobilizerKind::kGround:
          break;
      }
    }
    SimTK::Force::Custom(forces, new LoadForce(&loads));
    SimTK::Force::Custom(forces, new ServoForce(&tau, &u_index));
    loads.matter = &matter;
    loads.body_index = &body_index;
    loads.gravity = ToSimTK(params.gravity);
    loads.body_poses.resize(plan.bodies.size());
    std::vector<RobotShape> shapes;
    for (const HandContactSpec& h : params.hand_contact) {
      AMBIDEX_THROW_UNLESS(plan.link_index.count(h.link) != 0, InputError,
                           "SimulatorParams.hand_contact: no link '{}' in {}", h.link, urdf_path);
    }
    auto add = [&](const internal::PlannedLink& link, const geometry::PlacedShape& shape,
                   ShapePhase phase) {
      RobotShape r;
      r.body = link.body;
      r.shape.shape = shape.shape;
      r.shape.pose = link.X_BL * shape.pose;
      r.phase = phase;
      shapes.push_back(r);
    };
    for (const internal::PlannedLink& link : plan.links) {
      const auto hand = std::find_if(params.hand_contact.begin(), params.hand_contact.end(),
                                     [&](const HandContactSpec& h) { return h.link == link.name; });
      if (hand == params.hand_contact.end()) {
        for (const geometry::PlacedShape& shape : link.collision)
          add(link, shape, ShapePhase::kAlways);
        continue;
      }
      // The hand's contact model replaces the link's URDF collision geometry.
      for (const geometry::PlacedShape& shape : hand->open)
        add(link, shape, ShapePhase::kOpen);
      for (const geometry::PlacedShape& shape : hand->closed)
        add(link, shape, ShapePhase::kClosed);
    }
    loads.contact.Configure(
        std::move(shapes), params.contact_stiffness,
        ObjectPush{params.push_objects, params.object_friction, params.gravity});

    system.realizeTopology();
    state = system.getDefaultState();
    system.realizeModel(state);
    for (std::size_t j = 0; j < plan.joints.size(); ++j) {
      const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(body_index[plan.joints[j].body]);
      q_index.push_back(mobod.getFirstQIndex(state));
      u_index.push_back(mobod.getFirstUIndex(state));
    }
    AMBIDEX_DEMAND(state.getNU() == static_cast<int>(plan.joints.size()));
    dynamics = std::make_unique<internal::TreeDynamics>(plan, params.gravity);
    const auto n = static_cast<Eigen::Index>(plan.joints.size());
    udot_desired = Eigen::VectorXd::Zero(n);
    needed = Eigen::VectorXd::Zero(n);
    bias = Eigen::VectorXd::Zero(n);
    torque_excess = Eigen::VectorXd::Zero(n);
    udot_correction = Eigen::VectorXd::Zero(n);
  }

  /// Writes the true q and u into the Simbody state.
  void WriteState() {
    SimTK::Vector& Q = state.updQ();
    for (std::size_t j = 0; j < q_index.size(); ++j)
      Q[q_index[j]] = q[static_cast<Eigen::Index>(j)];
    SimTK::Vector& U = state.updU();
    for (std::size_t j = 0; j < u_index.size(); ++j)
      U[u_index[j]] = u[static_cast<Eigen::Index>(j)];
  }

  /// The servo law for the current state and references: the joint accelerations it asks for
  /// (reference acceleration + damping on the velocity error + stiffness on the integrated
  /// position error, the same closed-loop dynamics for every joint because the torque is
  /// computed through the joint-space inertia), the motor torques that produce them (O(n)
  /// inverse dynamics with gravity, pushes, payloads and contact), limited to the effort limits,
  /// and the accelerations those torques really give (the desired ones unless a joint
  /// saturated). Real-time safe.
  void ComputeTorques() {
    internal::TreeDynamics& d = *dynamics;
    d.SetState(q, u);
    const double t = static_cast<double>(steps) * dt;
    for (const Push& p : loads.pushes) {
      if (t + 1e-12 < p.start || t + 1e-12 >= p.end) continue;
      const Eigen::Isometry3d& X = d.poses()[static_cast<std::size_t>(p.body)].pose;
      d.AddForce(p.body, X * p.point_B, p.force_G);
    }
    loads.contact.ForEachPayload([&](int body, const Eigen::Vector3d& com_B, double mass) {
      const Eigen::Isometry3d& X = d.poses()[static_cast<std::size_t>(body)].pose;
      d.AddForce(body, X * com_B, mass * params.gravity);
    });
    loads.contact_force_total = 0.0;
    if (!loads.contact.empty()) {
      loads.contact.Advance(d.poses());  // pushed objects slide first (when push_objects)
      loads.contact.Compute(d.poses(), loads.contact_forces);
      for (const ContactForce& f : loads.contact_forces) {
        d.AddForce(f.body, f.point_world, f.force_world);
        loads.contact_force_total += f.force_world.norm();
      }
    }
    // rate and q_ref are the reference now, acceleration the reference's over the coming tick:
    // a joint on its reference follows it exactly.
    const double kd = params.servo_damping, kp = params.servo_stiffness;
    udot_desired = acceleration + kd * (rate - u) + kp * (q_ref - q);
    d.InverseDynamics(udot_desired, needed);
    saturated = ((needed.array().abs() - effort_limit.array()) > 0.0).any();
    if (!saturated) {
      tau = needed;
      udot = udot_desired;
      return;
    }
    // Over a torque limit: scale the whole desired acceleration down until every torque fits
    // (the motion keeps its direction in joint space instead of the coupled joints fighting),
    // and clamp what still does not fit (a load beyond a limit: the joint gives).
    udot_correction.setZero();
    d.InverseDynamics(udot_correction, bias);  // udot = 0: gravity, velocity terms, loads
    double scale = 1.0;
    for (Eigen::Index j = 0; j < needed.size(); ++j) {
      const double limit = effort_limit[j];
      if (std::abs(needed[j]) <= limit) continue;
      if (std::abs(bias[j]) >= limit) {
        scale = 0.0;
        continue;
      }
      const double bound = (std::copysign(limit, needed[j]) - bias[j]) / (needed[j] - bias[j]);
      scale = std::min(scale, std::clamp(bound, 0.0, 1.0));
    }
    needed = bias + scale * (needed - bias);
    tau = needed.cwiseMax(-effort_limit).cwiseMin(effort_limit);
    torque_excess = tau - needed;
    udot = scale * udot_desired;
    if ((torque_excess.array() != 0.0).any()) {
      d.SolveMass(torque_excess, udot_correction);
      udot += udot_correction;
    }
  }

  /// One servo period: deliver commands, run the watchdog and the reference limits, compute the
  /// torques, integrate (semi-explicit Euler), enforce the velocity and position limits.
  void Tick() {
    const double t = static_cast<double>(steps) * dt;
    if (channel.Receive(t, target)) last_command_time = t;
    watchdog = params.watchdog_s > 0.0 && t - last_command_time > params.watchdog_s + 1e-9;
    const double a = params.max_acceleration;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      double v = watchdog ? 0.0 : target[j];
      if (!std::isfinite(v)) v = 0.0;
      v = std::clamp(v, -velocity_limit[j], velocity_limit[j]);
      if (a > 0.0) {
        v = std::clamp(v, rate[j] - a * dt, rate[j] + a * dt);
        // Brake in time: never faster than the speed from which the limit is reachable at rest.
        if (std::isfinite(upper[j]))
          v = std::min(v, std::sqrt(2.0 * a * std::max(0.0, upper[j] - q_ref[j])));
        if (std::isfinite(lower[j]))
          v = std::max(v, -std::sqrt(2.0 * a * std::max(0.0, q_ref[j] - lower[j])));
      }
      if (std::isfinite(upper[j])) v = std::min(v, (upper[j] - q_ref[j]) / dt);
      if (std::isfinite(lower[j])) v = std::max(v, (lower[j] - q_ref[j]) / dt);
      acceleration[j] = (v - rate[j]) / dt;
      rate_next[j] = v;
    }
    ComputeTorques();
    // Semi-explicit Euler: u_{n+1} = u_n + dt udot_n, q_{n+1} = q_n + dt u_{n+1}. A joint never
    // exceeds its velocity limit (a load beyond the torque limit drags it at most that fast) and
    // stops dead at a position limit (an inelastic end stop).
    const double e = params.servo_max_position_error;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      double v = std::clamp(u[j] + dt * udot[j], -velocity_limit[j], velocity_limit[j]);
      double p = q[j] + dt * v;
      if (p >= upper[j]) {
        p = upper[j];
        v = std::min(v, 0.0);
      } else if (p <= lower[j]) {
        p = lower[j];
        v = std::max(v, 0.0);
      }
      q[j] = p;
      u[j] = v;
      // The reference moves on with the reference velocity, within servo_max_position_error of
      // the joint; a tick at a torque limit drops the position lag (anti-windup: no catch-up
      // burst once the load or the demand is back within the limits).
      rate[j] = rate_next[j];
      q_ref[j] = saturated ? q[j]
                           : std::clamp(std::clamp(q_ref[j] + dt * rate[j], q[j] - e, q[j] + e),
                                        lower[j], upper[j]);
    }
    WriteState();
    ++steps;
    state.updTime() = static_cast<double>(steps) * dt;
    const bool sample_joints = steps % joint_state_every == 0;
    const bool sample_wrench = steps % wrench_every == 0;
    if (sample_joints || sample_wrench) {
      // The torques at the sampled state (same references, the reference acceleration held), so
      // the effort and Simbody's wrist reactions belong to the same instant as the positions.
      ComputeTorques();
      system.realize(state, SimTK::Stage::Acceleration);
    }
    if (sample_joints) SampleJoints();
    if (sample_wrench) SampleWrenches();
  }

  void SampleTruth() {
    truth.time = state.getTime();
    ++truth.seq;
    truth.position = q;
    truth.velocity = u;
    truth.effort = tau;
  }

  /// Poses of all bodies now, for scene queries.
  const std::vector<BodyPose>& AllBodyPoses() const {
    for (std::size_t b = 0; b < loads.body_poses.size(); ++b)
      loads.body_poses[b].pose = PoseOfBody(static_cast<int>(b));
    return loads.body_poses;
  }

  /// The truth after a Step.
  void SampleTruthLight() { SampleTruth(); }

  void SampleJoints() {
    SampleTruth();
    measured.time = truth.time;
    ++measured.seq;
    encoder.Read(truth.position, measured.position);
    measured.velocity = truth.velocity;
    measured.effort = truth.effort;
  }

  Wrench ComputeWrench(std::size_t i) const {
    system.realize(state, SimTK::Stage::Acceleration);
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(body_index[plan.sensors[i].body]);
    // Reaction of the weld on the hand at the hand frame origin, in ground; the sensor reads the
    // opposite: the load the hand puts on the forearm, in the hand (sensor) frame.
    const SimTK::SpatialVec reaction = mobod.findMobilizerReactionOnBodyAtMInGround(state);
    const SimTK::Rotation& R_GB = mobod.getBodyTransform(state).R();
    Wrench w;
    w.time = state.getTime();
    w.torque = ToEigen(~R_GB * -reaction[0]);
    w.force = ToEigen(~R_GB * -reaction[1]);
    return w;
  }

  void SampleWrenches() {
    for (std::size_t i = 0; i < wrenches.size(); ++i) {
      const std::uint64_t seq = wrenches[i].seq;
      wrenches[i] = ComputeWrench(i);
      wrenches[i].seq = seq + 1;
      for (int k = 0; k < 3; ++k) {
        wrenches[i].force[k] += params.ft_force_noise_std * normal(ft_rng);
        wrenches[i].torque[k] += params.ft_torque_noise_std * normal(ft_rng);
      }
    }
  }

  const internal::PlannedLink& Link(const std::string& name) const {
    const auto it = plan.link_index.find(name);
    AMBIDEX_THROW_UNLESS(it != plan.link_index.end(), InputError, "no link '{}' in {}", name,
                         urdf_path);
    return plan.links[static_cast<std::size_t>(it->second)];
  }

  Eigen::Isometry3d PoseOfBody(int body) const {
    system.realize(state, SimTK::Stage::Position);
    return ToEigen(matter.getMobilizedBody(body_index[static_cast<std::size_t>(body)])
                       .getBodyTransform(state));
  }

  void Pace() {
    if (params.realtime_factor <= 0.0) return;
    if (!paced) {
      paced = true;
      wall_origin = std::chrono::steady_clock::now();
      sim_origin = state.getTime();
      return;
    }
    const auto due =
        wall_origin +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>((state.getTime() - sim_origin) / params.realtime_factor));
    std::this_thread::sleep_until(due);
  }
};

Simulator::Simulator(const std::string& urdf_path, SimulatorParams params)
    : impl_(std::make_unique<Impl>(urdf_path, std::move(params))) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const std::vector<std::string>& Simulator::joint_names() const {
  return impl_->joint_names;
}
std::size_t Simulator::num_joints() const {
  return impl_->joint_names.size();
}
const Eigen::VectorXd& Simulator::lower_limits() const {
  return impl_->lower;
}
const Eigen::VectorXd& Simulator::upper_limits() const {
  return impl_->upper;
}
const Eigen::VectorXd& Simulator::velocity_limits() const {
  return impl_->velocity_limit;
}
const SimulatorParams& Simulator::params() const {
  return impl_->params;
}

std::size_t Simulator::JointIndex(const std::string& name) const {
  const auto& names = impl_->joint_names;
  const auto it = std::find(names.begin(), names.end(), name);
  AMBIDEX_THROW_UNLESS(it != names.end(), InputError, "no actuated joint '{}' in {}", name,
                       impl_->urdf_path);
  return static_cast<std::size_t>(it - names.begin());
}

void Simulator::SetJointPositions(const Eigen::VectorXd& q) {
  Impl& m = *impl_;
  AMBIDEX_THROW_UNLESS(q.size() == m.q.size(), InputError,
                       "SetJointPositions: {} values for {} joints", q.size(), m.q.size());
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    AMBIDEX_THROW_UNLESS(std::isfinite(q[j]), InputError,
                         "SetJointPositions: joint '{}' is not finite",
                         m.joint_names[static_cast<std::size_t>(j)]);
    m.q[j] = std::clamp(q[j], m.lower[j], m.upper[j]);
  }
  m.q_ref = m.q;
  m.u.setZero();
  m.rate.setZero();
  m.acceleration.setZero();
  m.WriteState();
  m.ComputeTorques();  // the holding torques, for the effort of the first sample
  m.SampleTruth();
}

void Simulator::CommandJointVelocities(const Eigen::VectorXd& velocity) {
  AMBIDEX_THROW_UNLESS(velocity.size() == impl_->q.size(), InputError,
                       "CommandJointVelocities: {} values for {} joints", velocity.size(),
                       impl_->q.size());
  impl_->channel.Send(impl_->state.getTime(), velocity);
}

void Simulator::Step(double dt) {
  AMBIDEX_THROW_UNLESS(std::isfinite(dt) && dt >= 0.0, InputError,
                       "Step: dt must be finite and >= 0 (got {})", dt);
  const auto ticks = std::max<std::int64_t>(1, std::llround(dt / impl_->dt));
  for (std::int64_t i = 0; i < ticks; ++i)
    impl_->Tick();
  impl_->SampleTruthLight();
  impl_->Pace();
}

double Simulator::time() const {
  return impl_->state.getTime();
}
std::uint64_t Simulator::step_count() const {
  return impl_->steps;
}
const JointState& Simulator::joint_state() const {
  return impl_->measured;
}
const JointState& Simulator::true_joint_state() const {
  return impl_->truth;
}
const Eigen::VectorXd& Simulator::true_accelerations() const {
  return impl_->udot;
}
Eigen::VectorXd Simulator::ReferenceAccelerations() const {
  Impl& m = *impl_;
  m.system.realize(m.state, SimTK::Stage::Acceleration);
  const SimTK::Vector& udot = m.state.getUDot();
  Eigen::VectorXd out(m.q.size());
  for (std::size_t j = 0; j < m.u_index.size(); ++j)
    out[static_cast<Eigen::Index>(j)] = udot[m.u_index[j]];
  return out;
}
const Eigen::VectorXd& Simulator::effort_limits() const {
  return impl_->effort_limit;
}
const Eigen::VectorXd& Simulator::encoder_offsets() const {
  return impl_->encoder.offsets();
}
bool Simulator::watchdog_active() const {
  return impl_->watchdog;
}

double Simulator::last_command_time() const {
  return impl_->last_command_time;
}
std::uint64_t Simulator::commands_sent() const {
  return impl_->channel.sent();
}
std::uint64_t Simulator::commands_delivered() const {
  return impl_->channel.delivered();
}

const std::vector<std::string>& Simulator::ft_sensor_names() const {
  return impl_->sensor_names;
}
std::size_t Simulator::FtSensorIndex(const std::string& name) const {
  const auto& names = impl_->sensor_names;
  const auto it = std::find(names.begin(), names.end(), name);
  AMBIDEX_THROW_UNLESS(it != names.end(), InputError, "no F/T sensor '{}'", name);
  return static_cast<std::size_t>(it - names.begin());
}
const Wrench& Simulator::wrench(std::size_t index) const {
  return impl_->wrenches.at(index);
}
Wrench Simulator::TrueWrench(std::size_t index) const {
  AMBIDEX_THROW_UNLESS(index < impl_->wrenches.size(), InputError, "no F/T sensor #{}", index);
  return impl_->ComputeWrench(index);
}
const std::string& Simulator::ft_sensor_link(std::size_t index) const {
  return impl_->plan.sensors.at(index).link;
}

Eigen::Isometry3d Simulator::TrueLinkPose(const std::string& link) const {
  const internal::PlannedLink& l = impl_->Link(link);
  return impl_->PoseOfBody(l.body) * l.X_BL;
}

double Simulator::SubtreeMass(const std::string& link) const {
  return impl_->Link(link).subtree_mass;
}

void Simulator::ApplyExternalForce(const ExternalForce& force) {
  const internal::PlannedLink& l = impl_->Link(force.link);
  AMBIDEX_THROW_UNLESS(force.force_world.allFinite() && force.point_link.allFinite(), InputError,
                       "ApplyExternalForce on '{}': force and point must be finite", force.link);
  AMBIDEX_THROW_UNLESS(std::isfinite(force.start_s) && force.duration_s > 0.0, InputError,
                       "ApplyExternalForce on '{}': duration must be > 0 (got {})", force.link,
                       force.duration_s);
  Push p;
  p.body = l.body;
  p.point_B = l.X_BL * force.point_link;
  p.force_G = force.force_world;
  p.start = force.start_s;
  p.end = force.start_s + force.duration_s;
  auto& pushes = impl_->loads.pushes;
  const double now = impl_->state.getTime();
  pushes.erase(std::remove_if(pushes.begin(), pushes.end(),
                              [now](const Push& old) { return old.end <= now; }),
               pushes.end());
  pushes.push_back(p);
  impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

void Simulator::AddSceneBody(const SceneBody& body) {
  impl_->loads.contact.AddBody(body);
  impl_->loads.contact_forces.reserve(impl_->loads.contact.max_contacts());  // none in Step()
  impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

std::size_t Simulator::num_scene_bodies() const {
  return impl_->loads.contact.num_bodies();
}
const SceneBody& Simulator::scene_body(std::size_t i) const {
  return impl_->loads.contact.body(i);
}
Eigen::Isometry3d Simulator::SceneBodyPose(std::size_t i) const {
  return impl_->loads.contact.Pose(i, impl_->AllBodyPoses());
}

Eigen::Isometry3d Simulator::SceneBodyPose(const std::string& name) const {
  return impl_->loads.contact.Pose(name, impl_->AllBodyPoses());
}

std::string Simulator::Grasp(const std::string& link, double max_distance) {
  const internal::PlannedLink& l = impl_->Link(link);
  const Eigen::Isometry3d body_pose = impl_->PoseOfBody(l.body);
  const std::string name = impl_->loads.contact.Attach(
      l.body, body_pose, (body_pose * l.X_BL).translation(), max_distance);
  impl_->loads.contact.SetClosed(l.body, true);
  impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  return name;
}

std::string Simulator::Release(const std::string& link) {
  const internal::PlannedLink& l = impl_->Link(link);
  const std::string name = impl_->loads.contact.Detach(l.body, impl_->PoseOfBody(l.body));
  impl_->loads.contact.SetClosed(l.body, false);
  impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  return name;
}

bool Simulator::HandClosed(const std::string& link) const {
  return impl_->loads.contact.closed(impl_->Link(link).body);
}

double Simulator::contact_force() const {
  return impl_->loads.contact_force_total;
}

}  // namespace ambidex::simulation
