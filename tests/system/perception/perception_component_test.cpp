// perception::Perception on DDS (loopback, a private domain per test). In-process with the
// simulation (one Runtime): the perceived target equals the truth seen through the believed head
// (checked against the DDS-free library computing the same), hand markers come at the frame rate
// with the configured latency, bodies that leave the view are no longer reported. Against
// topics the test publishes itself: NaN joint states skip frames. Bad parameters are named.
#include "components/perception/component/perception_component.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/perception/scene_localizer.hpp"
#include "components/simulation/component/simulation_component.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::perception {
namespace {

using namespace std::chrono_literals;
using component::Qos;

const std::string kScene = AMBIDEX_SOURCE_DIR "/tests/system/perception/kitchen_head_down.yaml";
constexpr double kLatency = 0.1;  // s
constexpr double kRate = 30.0;    // Hz

double Seconds(const ambidex_msgs_Time& t) {
  return std::chrono::duration<double>(msgs::FromTime(t)).count();
}

Eigen::Isometry3d PoseOf(const ambidex_msgs_Pose& p) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() =
      Eigen::Quaterniond(p.orientation[3], p.orientation[0], p.orientation[1], p.orientation[2])
          .toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  return out;
}

/// A received Scene, copied out of the sample.
struct SceneCopy {
  double stamp = 0.0;
  std::string frame;
  std::map<std::string, Eigen::Isometry3d> obstacles;
  std::string target;
  Eigen::Isometry3d target_pose = Eigen::Isometry3d::Identity();
  std::map<std::string, std::size_t> grasps;  ///< eef -> count
};

SceneCopy Copy(const ambidex_msgs_Scene& m) {
  SceneCopy s;
  s.stamp = Seconds(m.header.stamp);
  s.frame = msgs::View(m.header.frame_id);
  for (const auto& o : msgs::View(m.obstacles))
    s.obstacles[std::string(msgs::View(o.name))] = PoseOf(o.pose);
  s.target = msgs::View(m.target.name);
  s.target_pose = PoseOf(m.target.pose);
  for (const auto& g : msgs::View(m.grasps))
    s.grasps[std::string(msgs::View(g.eef))] = g.grasps._length;
  return s;
}

struct Marker {
  std::string eef;
  double stamp = 0.0;
  double received_sim = 0.0;  ///< simulation time seen by the test right after taking it
  bool visible = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class PerceptionWithSimulationTest : public ::testing::Test {
 protected:
  void Start(double pixel_noise = 0.0, bool self_occlusion = false, bool remember = true) {
    runtime_.emplace(component::RuntimeOptions{.domain_id = lease_.id()});
    component::ComponentOptions sim;
    sim.name = "simulation";
    sim.runtime = &*runtime_;
    sim.parameters["scene"] = kScene;
    sim.parameters["encoder_offset_std"] = 0.02;  // rad: a head error of a few cm at 0.5 m
    sim.parameters["encoder_noise_std"] = 0.0;
    sim.parameters["encoder_quantum"] = 0.0;
    sim.parameters["seed"] = std::int64_t{3};
    sim_ = static_cast<simulation::SimulationComponent*>(
        &runtime_->AddComponent(std::make_unique<simulation::SimulationComponent>(sim)));
    component::ComponentOptions per;
    per.name = "perception";
    per.runtime = &*runtime_;
    per.parameters["use_sim_time"] = true;
    per.parameters["scene"] = kScene;
    per.parameters["latency_s"] = kLatency;
    per.parameters["frame_rate_hz"] = kRate;
    per.parameters["pixel_noise_std"] = pixel_noise;
    per.parameters["orientation_noise_std"] = 0.0;
    per.parameters["self_occlusion"] = self_occlusion;
    per.parameters["remember_bodies"] = remember;
    perception_ = static_cast<PerceptionComponent*>(
        &runtime_->AddComponent(std::make_unique<PerceptionComponent>(per)));
    ASSERT_TRUE(runtime_->ConfigureAll())
        << sim_->error_message() << " | " << perception_->error_message();
    transport::Participant& p = runtime_->participant();
    scenes_.emplace(p, "perception/scene", Qos::Latched(1));
    markers_.emplace(p, "perception/hand_markers", Qos::Reliable(100));
    clock_.emplace(p, "clock", Qos::BestEffort(1));
    ASSERT_TRUE(runtime_->ActivateAll());
  }
  void TearDown() override {
    if (runtime_) runtime_->ShutdownAll();
  }

  /// Runs `fn` on the executor, serialized with the simulation's callbacks, and waits for it.
  void OnSim(const std::function<void(simulation::Simulator&)>& fn) {
    std::promise<void> done;
    sim_->Post([&] {
      fn(*sim_->simulator());
      done.set_value();
    });
    ASSERT_EQ(done.get_future().wait_for(5s), std::future_status::ready);
  }

  /// Waits for a scene whose stamp is >= after (simulation seconds).
  std::optional<SceneCopy> WaitScene(double after, std::chrono::milliseconds timeout = 10s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::optional<SceneCopy> got;
      scenes_->Take([&](const ambidex_msgs_Scene& m) {
        SceneCopy s = Copy(m);
        if (s.stamp >= after) got = s;
      });
      if (got) return got;
      std::this_thread::sleep_for(1ms);
    }
    return std::nullopt;
  }

  double SimTime() {
    clock_->Take([&](const ambidex_msgs_Clock& c) { sim_time_ = Seconds(c.sim_time); });
    return sim_time_;
  }

  /// Collects marker observations for `duration` of wall time.
  std::vector<Marker> CollectMarkers(std::chrono::milliseconds duration) {
    std::vector<Marker> out;
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      std::vector<Marker> got;
      markers_->Take([&](const ambidex_msgs_HandMarkerObservation& m) {
        Marker k;
        k.eef = msgs::View(m.eef);
        k.stamp = Seconds(m.header.stamp);
        k.visible = m.visible;
        k.position = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
        got.push_back(k);
      });
      const double now = SimTime();  // after the take: >= the time they were published
      for (Marker& k : got) {
        k.received_sim = now;
        out.push_back(k);
      }
      std::this_thread::sleep_for(1ms);
    }
    return out;
  }

  /// The true and believed joints of the simulator now, in the tree's order.
  void Joints(const model::KinematicTree& tree, Eigen::VectorXd& q_true,
              Eigen::VectorXd& q_believed) {
    std::vector<std::string> names;
    Eigen::VectorXd t, b;
    OnSim([&](simulation::Simulator& s) {
      names = s.joint_names();
      t = s.true_joint_state().position;
      b = s.joint_state().position;
    });
    std::vector<const char*> c;
    for (const std::string& n : names)
      c.push_back(n.c_str());
    q_true = q_believed = tree.NeutralConfiguration();
    model::JointMap map(tree);
    ASSERT_EQ(map.Fill(c, std::span<const double>(t.data(), t.size()), q_true),
              model::JointFillStatus::kOk);
    ASSERT_EQ(map.Fill(c, std::span<const double>(b.data(), b.size()), q_believed),
              model::JointFillStatus::kOk);
  }

  /// Turns the head (true joint, teleported) to `yaw` and returns the simulation time after.
  double TurnHead(double yaw) {
    double t = 0.0;
    OnSim([&](simulation::Simulator& s) {
      Eigen::VectorXd q = s.true_joint_state().position;
      q[static_cast<Eigen::Index>(s.JointIndex("neck_3_yaw"))] = yaw;
      s.SetJointPositions(q);
      t = s.time();
    });
    return t;
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  std::optional<component::Runtime> runtime_;
  simulation::SimulationComponent* sim_ = nullptr;
  PerceptionComponent* perception_ = nullptr;
  std::optional<transport::Subscriber<ambidex_msgs_Scene>> scenes_;
  std::optional<transport::Subscriber<ambidex_msgs_HandMarkerObservation>> markers_;
  std::optional<transport::Subscriber<ambidex_msgs_Clock>> clock_;
  double sim_time_ = 0.0;
};

TEST_F(PerceptionWithSimulationTest, PerceivedSceneIsTheTruthSeenThroughTheBelievedHead) {
  ASSERT_NO_FATAL_FAILURE(Start());
  const std::optional<SceneCopy> s = WaitScene(0.0);
  ASSERT_TRUE(s.has_value()) << "no perception/scene";
  const scene::Scene file = scene::LoadScene(kScene);
  EXPECT_EQ(s->frame, "base_link");
  EXPECT_EQ(s->target, "mashed_potatoes");
  EXPECT_EQ(s->grasps.at("left"), 10u);
  EXPECT_EQ(s->grasps.at("right"), 10u);
  for (const char* name : {"sideboard", "cereal_box", "jar", "cup"})
    EXPECT_EQ(s->obstacles.count(name), 1u) << name << " is in view and must be reported";

  // The library, fed with the simulator's true and believed joints (static robot, noise-free
  // encoders: the belief is truth + the calibration offsets), predicts the same poses.
  const auto tree = model::KinematicTree::FromUrdfFile(file.robot.string());
  Eigen::VectorXd q_true, q_believed;
  ASSERT_NO_FATAL_FAILURE(Joints(tree, q_true, q_believed));
  EXPECT_GT((q_true - q_believed).cwiseAbs().maxCoeff(), 0.01) << "no encoder offsets";
  StereoHeadParams hp;
  hp.pixel_noise_std = 0.0;
  StereoHead head(tree, hp);
  SceneLocalizer localizer(file, {.orientation_noise_std = 0.0});
  head.Update(q_true, q_believed);
  std::vector<PerceivedBody> expected;
  localizer.Localize(head, expected);
  ASSERT_FALSE(expected.empty());
  ASSERT_EQ(expected[0].name, "mashed_potatoes");
  const Eigen::Isometry3d& predicted = expected[0].pose_in_base;
  const Eigen::Isometry3d& truth = localizer.true_pose_in_base(BodyKind::kObject, 0);
  EXPECT_LT((s->target_pose.translation() - predicted.translation()).norm(), 1e-6);
  EXPECT_LT((s->target_pose.linear() - predicted.linear()).norm(), 1e-6);
  // ... which is the truth shifted by the head's belief error, not the truth itself.
  const double shift = (s->target_pose.translation() - truth.translation()).norm();
  std::printf("perceived target - truth: %.1f mm (head belief error, encoder offset std 0.02)\n",
              shift * 1e3);
  EXPECT_GT(shift, 0.005) << "the perceived target sits on the truth: the belief is not used";
  EXPECT_LT(shift, 0.2);
  for (const PerceivedBody& b : expected) {
    if (b.kind != BodyKind::kObstacle) continue;
    ASSERT_EQ(s->obstacles.count(b.name), 1u) << b.name;
    EXPECT_LT((s->obstacles.at(b.name).translation() - b.pose_in_base.translation()).norm(), 1e-6)
        << b.name;
  }
}

TEST_F(PerceptionWithSimulationTest, HandMarkersComeAtTheFrameRateWithTheLatency) {
  ASSERT_NO_FATAL_FAILURE(Start(/*pixel_noise=*/0.5));
  ASSERT_TRUE(WaitScene(0.0).has_value());  // running
  const std::vector<Marker> got = CollectMarkers(2500ms);
  std::map<std::string, std::vector<const Marker*>> by_eef;
  for (const Marker& m : got)
    by_eef[m.eef].push_back(&m);
  ASSERT_EQ(by_eef.size(), 2u) << "one stream per end effector with a marker";
  for (const auto& [eef, ms] : by_eef) {
    ASSERT_GE(ms.size(), 20u) << eef;
    // Rate in simulation time: one sample per frame.
    const double span = ms.back()->stamp - ms.front()->stamp;
    ASSERT_GT(span, 0.5) << eef;
    const double rate = static_cast<double>(ms.size() - 1) / span;
    EXPECT_NEAR(rate, kRate, 0.1 * kRate) << eef;
    std::vector<double> lag;
    for (std::size_t i = 0; i < ms.size(); ++i) {
      if (i > 0) {
        EXPECT_GT(ms[i]->stamp, ms[i - 1]->stamp) << eef;
      }
      // Never earlier than stamp + latency (one simulation step of slack for the test's view of
      // the clock, which is the newest tick it has read).
      EXPECT_GE(ms[i]->received_sim, ms[i]->stamp + kLatency - 0.011) << eef << " #" << i;
      lag.push_back(ms[i]->received_sim - ms[i]->stamp);
    }
    std::nth_element(lag.begin(), lag.begin() + lag.size() / 2, lag.end());
    std::printf("%s markers: %zu samples, %.2f Hz, median publish lag %.1f ms (latency %.0f ms)\n",
                eef.c_str(), ms.size(), rate, lag[lag.size() / 2] * 1e3, kLatency * 1e3);
    EXPECT_LT(lag[lag.size() / 2], kLatency + 0.035) << eef << ": released late";
  }
  // The left marker is in view (the start turns the upper arm in), the right one is not.
  const Marker* left = by_eef["left"].back();
  const Marker* right = by_eef["right"].back();
  EXPECT_TRUE(left->visible);
  EXPECT_FALSE(right->visible);
  EXPECT_EQ(right->position, Eigen::Vector3d::Zero());
  const scene::Scene file = scene::LoadScene(kScene);
  const auto tree = model::KinematicTree::FromUrdfFile(file.robot.string());
  const auto eefs = model::EndEffectorSet::Load(file.end_effectors.string(), tree);
  Eigen::VectorXd q_true, q_believed;
  ASSERT_NO_FATAL_FAILURE(Joints(tree, q_true, q_believed));
  StereoHeadParams hp;
  hp.pixel_noise_std = 0.0;
  StereoHead head(tree, hp);
  const model::HandMarker& mount = *eefs.Get("left").marker;
  HandMarkerTracker tracker(tree, {.markers = {{mount.link, mount.offset}}});
  head.Update(q_true, q_believed);
  std::vector<MarkerObservation> expected;
  tracker.Track(head, expected);
  ASSERT_TRUE(expected[0].visible);
  // 0.5 px at ~0.5 m depth: a few mm.
  EXPECT_LT((left->position - expected[0].position_in_base).norm(), 0.02);
  EXPECT_GT((left->position - tracker.TruePosition(head, 0)).norm(), 0.005)
      << "the marker is placed through the believed head";
}

// The execution pairs each marker frame with the target of the same image (equal stamps), so at
// the default scene rate (the frame rate) every frame that shows the target sends the scene, also
// the frames that come one clock tick less than a frame period after the last one.
TEST_F(PerceptionWithSimulationTest, EveryFrameThatShowsTheTargetSendsTheSceneWithItsStamp) {
  ASSERT_NO_FATAL_FAILURE(Start(/*pixel_noise=*/0.5));
  ASSERT_TRUE(WaitScene(0.0).has_value());  // running, the target in view
  transport::Subscriber<ambidex_msgs_Scene> all(runtime_->participant(), "perception/scene",
                                                Qos::Reliable(200));
  const std::vector<Marker> got = CollectMarkers(1500ms);
  std::vector<double> scene_stamps;
  all.Take([&](const ambidex_msgs_Scene& m) { scene_stamps.push_back(Seconds(m.header.stamp)); });
  ASSERT_GE(scene_stamps.size(), 20u);
  int frames = 0;
  for (const Marker& m : got) {
    if (m.eef != "left" || m.stamp < scene_stamps.front() || m.stamp > scene_stamps.back())
      continue;
    ++frames;
    EXPECT_TRUE(std::any_of(scene_stamps.begin(), scene_stamps.end(),
                            [&](double t) { return std::abs(t - m.stamp) < 1e-6; }))
        << "no scene with the stamp of the frame at " << m.stamp << " s";
  }
  EXPECT_GE(frames, 20);
}

TEST_F(PerceptionWithSimulationTest, BodiesThatLeaveTheViewAreNotReportedWithoutMemory) {
  ASSERT_NO_FATAL_FAILURE(Start(0.0, false, /*remember=*/false));
  const std::optional<SceneCopy> first = WaitScene(0.0);
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->obstacles.count("cup"), 1u);
  // Turned 0.2 rad left: the cup (on the right) leaves the view, the target stays.
  const double t1 = TurnHead(0.2);
  std::optional<SceneCopy> turned = WaitScene(t1 + 0.011);
  ASSERT_TRUE(turned.has_value()) << "no scene after the head turned";
  EXPECT_EQ(turned->target, "mashed_potatoes");
  EXPECT_EQ(turned->obstacles.count("cup"), 0u) << "the cup is out of view";
  EXPECT_EQ(turned->obstacles.count("jar"), 1u);
  EXPECT_GE(SimTime(), turned->stamp + kLatency - 0.011) << "published before its latency";
  // Turned far away: nothing of the scene is in view, so no scene is published any more.
  const double t2 = TurnHead(0.7);
  EXPECT_FALSE(WaitScene(t2 + 0.011, 1500ms).has_value());
  EXPECT_GT(perception_->frames_captured(), 10u);
}

TEST_F(PerceptionWithSimulationTest, BodiesThatLeaveTheViewAreReportedWhereTheyWereLastSeen) {
  ASSERT_NO_FATAL_FAILURE(Start());  // remember_bodies: true, the default
  const std::optional<SceneCopy> first = WaitScene(0.0);
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->obstacles.count("cup"), 1u);
  const double t1 = TurnHead(0.2);  // the cup leaves the view, the target stays
  std::optional<SceneCopy> turned = WaitScene(t1 + 0.011);
  ASSERT_TRUE(turned.has_value()) << "no scene after the head turned";
  ASSERT_EQ(turned->obstacles.count("cup"), 1u) << "the cup was seen: it stays in the scene";
  // Without noise, at the pose the last frame that showed it gave (the head's error is rigid
  // and the same in every frame, so the pose is where the cup was seen).
  EXPECT_TRUE(turned->obstacles.at("cup").isApprox(first->obstacles.at("cup"), 1e-6));
  EXPECT_EQ(turned->obstacles.size(), first->obstacles.size());
}

TEST_F(PerceptionWithSimulationTest, WithSelfOcclusionTheRaisedHandHidesTheTargetNotItsMarker) {
  // In this start the left hand is between the eyes and the target (SelfOcclusionTest).
  ASSERT_NO_FATAL_FAILURE(Start(/*pixel_noise=*/0.0, /*self_occlusion=*/true));
  const std::vector<Marker> got = CollectMarkers(1500ms);
  std::size_t left_visible = 0;
  for (const Marker& m : got)
    left_visible += m.eef == "left" && m.visible ? 1 : 0;
  EXPECT_GT(left_visible, 10u) << "the marker is hidden by its own hand";
  EXPECT_GT(perception_->frames_captured(), 20u);
  EXPECT_FALSE(WaitScene(0.0, 500ms).has_value()) << "a scene although the target is hidden";
  // The arm lowered (back to 0): the target comes out from behind the hand, the scene follows.
  double t = 0.0;
  OnSim([&](simulation::Simulator& sim) {
    Eigen::VectorXd q = sim.true_joint_state().position;
    for (const char* joint : {"shoulder_1_left", "upperarm_left", "elbow_left"})
      q[static_cast<Eigen::Index>(sim.JointIndex(joint))] = 0.0;
    sim.SetJointPositions(q);
    t = sim.time();
  });
  const std::optional<SceneCopy> s = WaitScene(t, 5s);
  ASSERT_TRUE(s.has_value()) << "no scene once the target is out from behind the hand";
  EXPECT_EQ(s->target, "mashed_potatoes");
}

// The test plays the simulation: it publishes the clock, the truth and the belief itself.
class PerceptionStreamsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runtime_.emplace(component::RuntimeOptions{.domain_id = lease_.id()});
    component::ComponentOptions per;
    per.name = "perception";
    per.runtime = &*runtime_;
    per.parameters["scene"] = kScene;
    per.parameters["latency_s"] = 0.0;
    per.parameters["frame_rate_hz"] = 100.0;
    perception_ = static_cast<PerceptionComponent*>(
        &runtime_->AddComponent(std::make_unique<PerceptionComponent>(per)));
    ASSERT_TRUE(runtime_->ConfigureAll()) << perception_->error_message();
    transport::Participant& p = runtime_->participant();
    truth_.emplace(p, "sim/true_joint_state", Qos::Reliable(10));
    belief_.emplace(p, "robot/joint_state", Qos::Reliable(10));
    markers_.emplace(p, "perception/hand_markers", Qos::Reliable(100));
    ASSERT_TRUE(truth_->WaitForReaders(1, 5s));
    ASSERT_TRUE(belief_->WaitForReaders(1, 5s));
    ASSERT_TRUE(runtime_->ActivateAll());
    const scene::Scene file = scene::LoadScene(kScene);
    const auto tree = model::KinematicTree::FromUrdfFile(file.robot.string());
    for (int d = 0; d < tree.num_dofs(); ++d)
      names_.push_back(tree.dof_joint(d).name);
    q_.assign(names_.size(), 0.0);
    for (const scene::JointValue& v : file.start)
      q_[static_cast<std::size_t>(tree.DofIndex(v.joint))] = v.value;
  }
  void TearDown() override {
    if (runtime_) runtime_->ShutdownAll();
  }
  void Publish(transport::Publisher<ambidex_msgs_JointState>& pub, const std::vector<double>& q) {
    msgs::Sample<ambidex_msgs_JointState> m;
    msgs::Assign(m->names, names_);
    msgs::Assign(m->position, q);
    pub.Publish(*m);
  }
  /// Marker samples received within `duration` while publishing `belief` every 10 ms.
  std::size_t MarkersWhile(const std::vector<double>& belief, std::chrono::milliseconds duration) {
    std::size_t n = 0;
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      Publish(*truth_, q_);
      Publish(*belief_, belief);
      std::this_thread::sleep_for(10ms);
      markers_->Take([&](const ambidex_msgs_HandMarkerObservation&) { ++n; });
    }
    return n;
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  std::optional<component::Runtime> runtime_;
  PerceptionComponent* perception_ = nullptr;
  std::optional<transport::Publisher<ambidex_msgs_JointState>> truth_, belief_;
  std::optional<transport::Subscriber<ambidex_msgs_HandMarkerObservation>> markers_;
  std::vector<std::string> names_;
  std::vector<double> q_;
};

TEST_F(PerceptionStreamsTest, NanJointStatesSkipFramesAndValidOnesResume) {
  std::vector<double> bad = q_;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(MarkersWhile(bad, 400ms), 0u) << "frames from a NaN belief were published";
  EXPECT_GT(perception_->frames_skipped(), 5u);
  EXPECT_EQ(perception_->frames_captured(), 0u);
  EXPECT_EQ(perception_->state(), component::State::kActive) << perception_->error_message();
  EXPECT_GT(MarkersWhile(q_, 400ms), 10u) << "valid joint states do not resume perception";
  EXPECT_GT(perception_->frames_captured(), 5u);
}

TEST(PerceptionParamsTest, BadParametersAreRejectedNamingTheParameter) {
  const auto message = [](std::map<std::string, component::ParamValue> params) -> std::string {
    component::ComponentOptions o;
    o.name = "perception";
    o.parameters = std::move(params);
    try {
      PerceptionComponent c(o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({{"frame_rate_hz", -30.0}}).find("frame_rate_hz"), std::string::npos);
  EXPECT_NE(message({{"latency_s", -0.1}}).find("latency_s"), std::string::npos);
  EXPECT_NE(message({{"scene_rate_hz", 0.0}}).find("scene_rate_hz"), std::string::npos);
  EXPECT_NE(message({{"pixel_noise_std", -1.0}}).find("pixel_noise_std"), std::string::npos);
  EXPECT_NE(message({{"frame_rate_hz", std::string("fast")}}).find("frame_rate_hz"),
            std::string::npos);
  EXPECT_EQ(message({{"frame_rate_hz", 15.0}}), "");

  // Configure-time checks: an empty scene, a bad camera link; the component enters the error
  // state with the parameter in its message.
  transport::DomainLease lease = transport::DomainLease::Acquire();
  component::Runtime runtime({.domain_id = lease.id()});
  const auto configure = [&](const std::string& name,
                             std::map<std::string, component::ParamValue> params) {
    component::ComponentOptions o;
    o.name = name;
    o.runtime = &runtime;
    o.parameters = std::move(params);
    auto& c = runtime.AddComponent(std::make_unique<PerceptionComponent>(o));
    EXPECT_FALSE(c.Configure()) << name;
    return c.error_message();
  };
  EXPECT_NE(configure("a", {}).find("'scene'"), std::string::npos);
  EXPECT_NE(configure("b", {{"scene", std::string("/nonexistent.yaml")}}).find("'scene'"),
            std::string::npos);
  const std::string link =
      configure("c", {{"scene", kScene}, {"left_camera_link", std::string("nose")}});
  EXPECT_NE(link.find("left_camera_link"), std::string::npos) << link;
  EXPECT_NE(link.find("nose"), std::string::npos) << link;
  runtime.ShutdownAll();
}

}  // namespace
}  // namespace ambidex::perception
