// ComplianceController on ARMAR-III: static load removal against the Simbody simulator's wrist
// sensors, deadband, the direction of the compliant offset, collision stop, limits, bad input.
#include "components/reactive/compliance_controller.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "tests/unit/reactive/reactive_fixture.hpp"

namespace ambidex::reactive {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

class ComplianceControllerTest : public ::testing::Test {
 protected:
  /// Full tree configuration with the left arm at `arm` (chain order) and the hip at `hip`.
  VectorXd Config(const VectorXd& arm, const Vector3d& hip = Vector3d::Zero()) const {
    VectorXd q = VectorXd::Zero(robot_.tree.num_dofs());
    robot_.left.Scatter(arm, q);
    const char* hips[] = {"hip_pitch", "hip_roll", "hip_yaw"};
    for (int i = 0; i < 3; ++i)
      q[robot_.tree.DofIndex(hips[i])] = hip[i];
    return q;
  }
  /// The wrench the hand's static load alone puts on the sensor (what the sensor reads at rest).
  Wrench6 StaticReading(const ComplianceController& c, const VectorXd& q) const {
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot_.tree.num_links()));
    robot_.tree.ForwardKinematics(q, poses);
    return c.load().SensorLoad(poses, c.params().gravity_base, Vector3d::Zero());
  }
  /// Sensor-frame reading for an external force `f_base` applied at the sensor origin.
  Wrench6 Reading(const ComplianceController& c, const VectorXd& q, const Vector3d& f_base,
                  const Vector3d& tau_base = Vector3d::Zero()) const {
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot_.tree.num_links()));
    robot_.tree.ForwardKinematics(q, poses);
    const Eigen::Matrix3d r = poses[static_cast<std::size_t>(c.load().sensor_link())].linear();
    Wrench6 w = StaticReading(c, q);
    w.force += r.transpose() * f_base;
    w.torque += r.transpose() * tau_base;
    return w;
  }
  /// TCP linear velocity in the base frame produced by a chain velocity.
  Vector3d TcpVelocity(const VectorXd& q, const VectorXd& dq_chain) const {
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot_.tree.num_links()));
    robot_.tree.ForwardKinematics(q, poses);
    Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, robot_.left.size());
    robot_.tree.Jacobian(robot_.left, robot_.left.tip_link(), poses, j);
    return j.topRows<3>() * dq_chain;
  }

  testing::Armar3 robot_;
  const VectorXd none_;  // no joint velocities
};

TEST_F(ComplianceControllerTest, SimulatorWrenchAtRestIsNoExternalForceInManyConfigurations) {
  for (bool exact : {true, false}) {
    simulation::Simulator sim(testing::kArmar3Dir + "/armar3.urdf", testing::SimParams(exact));
    const testing::JointMap map(robot_.tree, sim);
    const std::size_t left = sim.FtSensorIndex("left");
    const std::size_t right = sim.FtSensorIndex("right");
    ComplianceController lc(robot_.tree, robot_.left, sim.ft_sensor_link(left));
    ComplianceController rc(robot_.tree, robot_.right, sim.ft_sensor_link(right));
    EXPECT_EQ(sim.ft_sensor_link(left), "hand_left");
    EXPECT_NEAR(lc.load().mass(), 6.6, 1e-9);

    std::vector<VectorXd> arms;
    VectorXd a = testing::Armar3::Bent(), b(7), c(7), d = VectorXd::Zero(7);
    b << -0.5, 1.2, 0.6, -1.5, -0.8, 0.3, -0.5;
    c << 0.9, 0.1, -1.0, -0.3, 1.0, -0.4, 0.6;
    arms = {a, b, c, d};
    const std::vector<Vector3d> hips = {Vector3d::Zero(), Vector3d(0.2, -0.1, 0.3)};
    VectorXd q_sim(static_cast<Eigen::Index>(sim.num_joints()));
    VectorXd q = VectorXd::Zero(robot_.tree.num_dofs());
    double worst_force = 0.0, worst_torque = 0.0, raw_force = 0.0;
    for (const Vector3d& hip : hips) {
      for (const VectorXd& arm : arms) {
        VectorXd target = Config(arm, hip);
        robot_.right.Scatter(-arm, target);  // the right arm somewhere else, also loaded
        map.ToSim(target, q_sim);
        sim.SetJointPositions(q_sim);
        lc.Reset();
        rc.Reset();
        for (int k = 0; k < 5; ++k) {
          sim.Step(0.01);
          map.ToTree(sim.joint_state().position, q);
          const simulation::Wrench& wl = sim.wrench(left);
          const simulation::Wrench& wr = sim.wrench(right);
          raw_force = std::max(raw_force, wl.force.norm());
          for (const ComplianceOutput* out : {&lc.Update(wl.time, wl.force, wl.torque, q, none_),
                                              &rc.Update(wr.time, wr.force, wr.torque, q, none_)}) {
            EXPECT_EQ(out->mode, ComplianceMode::kIdle);
            EXPECT_EQ(out->error, ComplianceError::kNone);
            EXPECT_EQ(out->velocity_offset.norm(), 0.0);
            worst_force = std::max(worst_force, out->raw.force.norm());
            worst_torque = std::max(worst_torque, out->raw.torque.norm());
          }
        }
      }
    }
    EXPECT_GT(raw_force, 50.0) << "the sensor does carry the 6.6 kg hand";
    // Exact encoders: only sensor noise (0.05 N per axis). Offsets of 0.005 rad std tilt the
    // believed gravity by up to a few hundredths of a radian: ~1 N of 65 N.
    EXPECT_LT(worst_force, exact ? 0.4 : 2.5) << (exact ? "exact" : "offset") << " encoders";
    EXPECT_LT(worst_torque, exact ? 0.05 : 0.3);
    std::printf(
        "static load removal (%s encoders): raw |F| %.1f N -> residual |F| <= %.3f N, "
        "|tau| <= %.4f Nm\n",
        exact ? "exact" : "offset", raw_force, worst_force, worst_torque);
  }
}

TEST_F(ComplianceControllerTest, HeldObjectWeightJoinsTheStaticLoad) {
  simulation::Simulator sim(testing::kArmar3Dir + "/armar3.urdf", testing::SimParams(true));
  const testing::JointMap map(robot_.tree, sim);
  const VectorXd target = Config(testing::Armar3::Bent());
  VectorXd q_sim(static_cast<Eigen::Index>(sim.num_joints()));
  map.ToSim(target, q_sim);
  sim.SetJointPositions(q_sim);
  simulation::SceneBody can;
  can.name = "can";
  can.shape = geometry::Shape::Cylinder(0.03, 0.1);
  can.pose = sim.TrueLinkPose("tcp_left");
  can.graspable = true;
  can.mass = 0.5;
  sim.AddSceneBody(can);
  ASSERT_EQ(sim.Grasp("hand_left", 0.3), "can");
  sim.Step(0.02);
  ComplianceController c(robot_.tree, robot_.left, "hand_left");
  VectorXd q = VectorXd::Zero(robot_.tree.num_dofs());
  map.ToTree(sim.joint_state().position, q);
  const simulation::Wrench& w = sim.wrench(sim.FtSensorIndex("left"));
  const double without = c.Update(w.time, w.force, w.torque, q, none_).raw.force.norm();
  EXPECT_NEAR(without, 0.5 * 9.81, 0.3) << "the can reads as an external load";
  c.SetHeldObject(0.5, c.tcp_in_sensor());
  c.Reset();
  const ComplianceOutput& out = c.Update(w.time, w.force, w.torque, q, none_);
  EXPECT_LT(out.raw.force.norm(), 0.3);
  EXPECT_LT(out.raw.torque.norm(), 0.05);
  EXPECT_NEAR(c.tcp_in_sensor().z(), 0.13, 1e-9) << "tcp_left is 13 cm along hand_left's z";
}

TEST_F(ComplianceControllerTest, DeadbandAndSustainGateTheYield) {
  ComplianceParams params;
  params.filter_cutoff_hz = 0.0;  // see the deadband alone
  params.sustain_s = 0.03;
  ComplianceController c(robot_.tree, robot_.left, "hand_left", params);
  const VectorXd q = Config(testing::Armar3::Bent());
  double t = 0.0;
  auto feed = [&](const Vector3d& f) {
    const Wrench6 w = Reading(c, q, f);
    t += 0.01;
    return c.Update(t, w.force, w.torque, q, none_);
  };
  for (int k = 0; k < 20; ++k) {
    const ComplianceOutput& out = feed(Vector3d(0.0, 3.5, 0.0));  // below the 4 N deadband
    EXPECT_EQ(out.mode, ComplianceMode::kIdle);
    EXPECT_EQ(out.velocity_offset.norm(), 0.0);
    EXPECT_NEAR(out.raw.force.y(), 3.5, 1e-9);
  }
  // 8 N: Idle for the first sustain_s, then Yield with a twist of (8 - 4) N * gain.
  std::vector<ComplianceMode> modes;
  for (int k = 0; k < 6; ++k)
    modes.push_back(feed(Vector3d(0.0, 8.0, 0.0)).mode);
  EXPECT_EQ(modes, (std::vector<ComplianceMode>{ComplianceMode::kIdle, ComplianceMode::kIdle,
                                                ComplianceMode::kIdle, ComplianceMode::kYield,
                                                ComplianceMode::kYield, ComplianceMode::kYield}));
  EXPECT_NEAR(c.output().linear_velocity.y(), 4.0 * params.force_gain, 1e-9);
  EXPECT_NEAR(c.output().linear_velocity.norm(), 4.0 * params.force_gain, 1e-9);
  // Released: back to Idle at once.
  EXPECT_EQ(feed(Vector3d::Zero()).mode, ComplianceMode::kIdle);
  EXPECT_EQ(c.output().velocity_offset.norm(), 0.0);
}

TEST_F(ComplianceControllerTest, LowPassDelaysAndSmoothsTheWrench) {
  ComplianceParams params;
  params.filter_cutoff_hz = 5.0;
  ComplianceController c(robot_.tree, robot_.left, "hand_left", params);
  const VectorXd q = Config(testing::Armar3::Bent());
  const Wrench6 rest = Reading(c, q, Vector3d::Zero());
  const Wrench6 push = Reading(c, q, Vector3d(10.0, 0.0, 0.0));
  c.Update(0.0, rest.force, rest.torque, q, none_);
  c.Update(0.01, push.force, push.torque, q, none_);
  const double tau = 1.0 / (2.0 * M_PI * 5.0);
  EXPECT_NEAR(c.output().filtered.force.x(), 10.0 * 0.01 / (0.01 + tau), 1e-9);
  EXPECT_NEAR(c.output().raw.force.x(), 10.0, 1e-9);
  for (int k = 2; k < 60; ++k)
    c.Update(0.01 * k, push.force, push.torque, q, none_);
  EXPECT_NEAR(c.output().filtered.force.x(), 10.0, 0.01);
}

TEST_F(ComplianceControllerTest, OffsetMovesTheTcpWithThePush) {
  for (JointMapping mapping : {JointMapping::kDampedPseudoinverse, JointMapping::kTranspose}) {
    for (WrenchReference reference : {WrenchReference::kSensor, WrenchReference::kTcp}) {
      ComplianceParams params;
      params.mapping = mapping;
      params.reference = reference;
      params.filter_cutoff_hz = 0.0;
      params.sustain_s = 0.0;
      ComplianceController c(robot_.tree, robot_.left, "hand_left", params);
      const VectorXd q = Config(testing::Armar3::Bent(), Vector3d(0.1, 0.0, -0.2));
      std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot_.tree.num_links()));
      robot_.tree.ForwardKinematics(q, poses);
      const Vector3d lever = poses[static_cast<std::size_t>(robot_.left.tip_link())].translation() -
                             poses[static_cast<std::size_t>(c.load().sensor_link())].translation();
      double t = 0.0;
      const std::vector<Vector3d> dirs = {Vector3d(1, 0, 0), Vector3d(-1, 0, 0),
                                          Vector3d(0, 1, 0), Vector3d(0, -1, 0),
                                          Vector3d(0, 0, 1), Vector3d(0, 0, -1)};
      for (const Vector3d& dir : dirs) {
        c.Reset();
        // A 20 N push at the TCP: at the sensor it is the force plus its moment.
        const Vector3d f = 20.0 * dir;
        const Wrench6 w = Reading(c, q, f, lever.cross(f));
        const ComplianceOutput& out = c.Update(t += 0.01, w.force, w.torque, q, none_);
        ASSERT_EQ(out.mode, ComplianceMode::kYield);
        const Vector3d v = TcpVelocity(q, out.velocity_offset);
        const double cosine = v.normalized().dot(dir);
        const char* what = ToString(mapping);
        if (mapping == JointMapping::kDampedPseudoinverse && reference == WrenchReference::kTcp) {
          // Zero moment at the TCP: a pure translation of the TCP along the push.
          EXPECT_GT(cosine, 0.995) << what << " dir " << dir.transpose();
          const double expected = 16.0 * params.force_gain;  // (20 - 4) N beyond the deadband
          const double use =
              (out.velocity_offset.cwiseAbs().array() / c.max_joint_velocity().array()).maxCoeff();
          if (use < 1.0 - 1e-9) {
            EXPECT_NEAR(v.norm(), expected, 0.05 * expected) << "dir " << dir.transpose();
          } else {  // scaled down uniformly into the joint limits: same direction, slower
            EXPECT_LT(v.norm(), expected);
          }
        } else {
          // The transpose only guarantees a non-negative power along the twist.
          EXPECT_GT(cosine, 0.3) << what << " " << ToString(reference) << " dir "
                                 << dir.transpose();
        }
      }
    }
  }
}

TEST_F(ComplianceControllerTest, WristPushTranslatesTheWristAlongIt) {
  // The default reference is the sensor: a push at the wrist (sensor origin) has no moment
  // there, so the wrist translates along it; with hold_orientation the hand does not turn, so
  // the TCP moves along the push too.
  for (bool hold : {false, true}) {
    ComplianceParams params;
    params.filter_cutoff_hz = 0.0;
    params.sustain_s = 0.0;
    params.hold_orientation = hold;
    params.default_max_joint_velocity = 10.0;  // see the mapping, not the limits
    ComplianceController c(robot_.tree, robot_.left, "hand_left", params);
    const VectorXd q = Config(testing::Armar3::Bent());
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot_.tree.num_links()));
    robot_.tree.ForwardKinematics(q, poses);
    Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, 7);
    robot_.tree.Jacobian(robot_.left, c.load().sensor_link(), poses, j);
    const std::vector<Vector3d> dirs = {Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, -1)};
    double t = 0.0;
    for (const Vector3d& dir : dirs) {
      c.Reset();
      const Wrench6 w = Reading(c, q, 20.0 * dir);
      const ComplianceOutput& out = c.Update(t += 0.01, w.force, w.torque, q, none_);
      ASSERT_EQ(out.mode, ComplianceMode::kYield);
      EXPECT_NEAR(out.angular_velocity.norm(), 0.0, 1e-12);
      const Eigen::Matrix<double, 6, 1> twist = j * out.velocity_offset;
      const Vector3d expected = 16.0 * params.force_gain * dir;
      EXPECT_LT((twist.head<3>() - expected).norm(), 0.05 * expected.norm())
          << "hold " << hold << " wrist velocity " << twist.head<3>().transpose();
      if (hold) {
        EXPECT_LT(twist.tail<3>().norm(), 0.05) << "the hand does not turn";
        EXPECT_GT(TcpVelocity(q, out.velocity_offset).normalized().dot(dir), 0.99);
      }
    }
  }
}

TEST_F(ComplianceControllerTest, CollisionForceStopsAndLatchesUntilReset) {
  ComplianceController c(robot_.tree, robot_.left, "hand_left");
  const VectorXd q = Config(testing::Armar3::Bent());
  const Wrench6 rest = Reading(c, q, Vector3d::Zero());
  const Wrench6 hit = Reading(c, q, Vector3d(0.0, -80.0, 0.0));
  EXPECT_EQ(c.Update(0.00, rest.force, rest.torque, q, none_).mode, ComplianceMode::kIdle);
  const ComplianceOutput& out = c.Update(0.01, hit.force, hit.torque, q, none_);
  EXPECT_EQ(out.mode, ComplianceMode::kStop) << "on the first sample: no filter delay";
  EXPECT_EQ(out.stop_cause, StopCause::kForce);
  EXPECT_EQ(out.velocity_offset.norm(), 0.0);
  for (int k = 2; k < 30; ++k) {
    EXPECT_EQ(c.Update(0.01 * k, rest.force, rest.torque, q, none_).mode, ComplianceMode::kStop)
        << "latched after the force is gone";
  }
  EXPECT_TRUE(c.stop_latched());
  c.Reset();
  EXPECT_FALSE(c.stop_latched());
  EXPECT_EQ(c.Update(0.5, rest.force, rest.torque, q, none_).mode, ComplianceMode::kIdle);
}

TEST_F(ComplianceControllerTest, SuddenJumpStopsWhileARampedPushOfTheSameSizeYields) {
  const VectorXd q = Config(testing::Armar3::Bent());
  // A push that ramps to 40 N over 0.2 s (200 N/s): Yield, never Stop.
  {
    ComplianceController c(robot_.tree, robot_.left, "hand_left");
    bool yielded = false;
    for (int k = 0; k <= 40; ++k) {
      const double f = std::min(40.0, 2.0 * k);
      const Wrench6 w = Reading(c, q, Vector3d(0.0, 0.0, f));
      const ComplianceOutput& out = c.Update(0.01 * k, w.force, w.torque, q, none_);
      ASSERT_NE(out.mode, ComplianceMode::kStop) << "k " << k;
      yielded = yielded || out.mode == ComplianceMode::kYield;
    }
    EXPECT_TRUE(yielded);
  }
  // The same 40 N within one 10 ms sample (4000 N/s > 3000 N/s): Stop by the rate.
  {
    ComplianceController c(robot_.tree, robot_.left, "hand_left");
    const Wrench6 rest = Reading(c, q, Vector3d::Zero());
    const Wrench6 hit = Reading(c, q, Vector3d(0.0, 0.0, 40.0));
    c.Update(0.0, rest.force, rest.torque, q, none_);
    const ComplianceOutput& out = c.Update(0.01, hit.force, hit.torque, q, none_);
    EXPECT_EQ(out.mode, ComplianceMode::kStop);
    EXPECT_EQ(out.stop_cause, StopCause::kForceRate);
    EXPECT_NEAR(out.force_rate, 4000.0, 1e-6);
  }
}

TEST_F(ComplianceControllerTest, EveryOutputStaysWithinItsLimits) {
  ComplianceParams params;
  params.force_gain = 1.0;  // absurd gains: the caps must hold
  params.torque_gain = 10.0;
  params.max_linear_speed = 0.1;
  params.max_angular_speed = 0.3;
  params.max_joint_velocity = VectorXd::Constant(7, 0.2);
  params.max_joint_velocity[3] = 0.05;
  params.filter_cutoff_hz = 0.0;
  params.sustain_s = 0.0;
  params.collision_force_rate = 0.0;
  ComplianceController c(robot_.tree, robot_.left, "hand_left", params);
  std::vector<VectorXd> arms = {testing::Armar3::Bent(), VectorXd::Zero(7)};  // zero: singular-ish
  double t = 0.0;
  for (const VectorXd& arm : arms) {
    const VectorXd q = Config(arm);
    for (int k = 0; k < 50; ++k) {
      const Vector3d f =
          55.0 * Vector3d(std::sin(k), std::cos(3 * k), std::sin(7 * k)).normalized();
      const Vector3d tau = 12.0 * Vector3d(std::cos(k), std::sin(2 * k), 0.3).normalized();
      const Wrench6 w = Reading(c, q, f, tau);
      const ComplianceOutput& out = c.Update(t += 0.01, w.force, w.torque, q, none_);
      ASSERT_EQ(out.mode, ComplianceMode::kYield);
      EXPECT_LE(out.linear_velocity.norm(), 0.1 + 1e-12);
      EXPECT_LE(out.angular_velocity.norm(), 0.3 + 1e-12);
      for (int i = 0; i < 7; ++i)
        EXPECT_LE(std::abs(out.velocity_offset[i]), params.max_joint_velocity[i] + 1e-12);
      EXPECT_TRUE(out.velocity_offset.allFinite());
    }
  }
  // Default limits: min(0.5 rad/s, the joint's own limit).
  ComplianceController d(robot_.tree, robot_.left, "hand_left");
  for (int i = 0; i < 7; ++i)
    EXPECT_LE(d.max_joint_velocity()[i], 0.5);
}

TEST_F(ComplianceControllerTest, BadInputGivesIdleWithAnErrorAndNeverReleasesAStop) {
  ComplianceController c(robot_.tree, robot_.left, "hand_left");
  const VectorXd q = Config(testing::Armar3::Bent());
  const Wrench6 push = Reading(c, q, Vector3d(0.0, 0.0, 30.0));
  const double nan = std::nan("");
  c.Update(0.0, push.force, push.torque, q, none_);
  EXPECT_EQ(c.Update(0.1, Vector3d(nan, 0, 0), push.torque, q, none_).error,
            ComplianceError::kNonFinite);
  EXPECT_EQ(c.output().mode, ComplianceMode::kIdle);
  EXPECT_EQ(c.output().velocity_offset.norm(), 0.0);
  VectorXd bad_q = q;
  bad_q[2] = nan;
  EXPECT_EQ(c.Update(0.2, push.force, push.torque, bad_q, none_).error,
            ComplianceError::kNonFinite);
  EXPECT_EQ(c.Update(nan, push.force, push.torque, q, none_).error, ComplianceError::kNonFinite);
  EXPECT_EQ(c.Update(0.3, push.force, push.torque, VectorXd::Zero(3), none_).error,
            ComplianceError::kWrongSize);
  EXPECT_EQ(c.Update(0.3, push.force, push.torque, q, VectorXd::Zero(2)).error,
            ComplianceError::kWrongSize);
  EXPECT_EQ(c.Update(0.0, push.force, push.torque, q, none_).error,
            ComplianceError::kTimeNotRising);
  EXPECT_EQ(c.Update(0.4, push.force, push.torque, q, none_).error, ComplianceError::kNone);
  // Latched Stop survives bad samples.
  const Wrench6 hit = Reading(c, q, Vector3d(0.0, 0.0, 100.0));
  EXPECT_EQ(c.Update(0.41, hit.force, hit.torque, q, none_).mode, ComplianceMode::kStop);
  EXPECT_EQ(c.Update(0.42, Vector3d(nan, 0, 0), hit.torque, q, none_).mode, ComplianceMode::kStop);
}

TEST_F(ComplianceControllerTest, InvalidSetupIsRejectedNamingTheField) {
  auto expect_error = [&](const ComplianceParams& p, const char* field) {
    try {
      ComplianceController c(robot_.tree, robot_.left, "hand_left", p);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ComplianceParams p;
  p.force_deadband = -1.0;
  expect_error(p, "force_deadband");
  p = {};
  p.damping = 0.0;
  expect_error(p, "damping");
  p = {};
  p.max_joint_velocity = VectorXd::Ones(3);
  expect_error(p, "max_joint_velocity");
  p = {};
  p.collision_force = 2.0;
  expect_error(p, "collision_force");
  p = {};
  p.gravity_base = Vector3d(std::nan(""), 0, 0);
  expect_error(p, "gravity_base");
  EXPECT_THROW(ComplianceController(robot_.tree, robot_.left, "hand_right"), InputError);
  EXPECT_THROW(ComplianceController(robot_.tree, robot_.left, "upperarm_left_link"), InputError);
  EXPECT_THROW(ComplianceController(robot_.tree, robot_.left, "no_such_link"), InputError);
  EXPECT_THROW(ComplianceController(robot_.tree, robot_.left, "tcp_left"), InputError)
      << "no mass below the TCP";
}

}  // namespace
}  // namespace ambidex::reactive
