#include "tests/unit/execution/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "framework/common/check.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution::testing {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

Armar3Model::Armar3Model()
    : tree(model::KinematicTree::FromUrdfFile(kArmar3Dir + "/armar3.urdf")),
      eefs(model::EndEffectorSet::Load(kArmar3Dir + "/armar3.eef.yaml", tree)) {}

model::Chain MakeChain(const Armar3Model& robot, const std::string& eef, bool hip) {
  return robot.eefs.MakeChain(robot.tree, eef, hip);
}

void ScatterToSim(const simulation::Simulator& sim, const model::Chain& chain,
                  const VectorXd& q_chain, VectorXd& q_sim) {
  for (int i = 0; i < chain.size(); ++i)
    q_sim[static_cast<Eigen::Index>(sim.JointIndex(chain.joint_names()[i]))] = q_chain[i];
}

std::unique_ptr<simulation::Simulator> MakeSceneSimulator(const scene::Scene& scene,
                                                          simulation::SimulatorParams params) {
  params.robot_pose = scene.robot_pose;
  auto sim = std::make_unique<simulation::Simulator>(scene.robot.string(), std::move(params));
  VectorXd q = VectorXd::Zero(static_cast<Eigen::Index>(sim->num_joints()));
  for (const scene::JointValue& v : scene.start)
    q[static_cast<Eigen::Index>(sim->JointIndex(v.joint))] = v.value;
  sim->SetJointPositions(q);
  for (const scene::Obstacle& o : scene.obstacles)
    sim->AddSceneBody({o.name, o.shape.shape, o.shape.pose, false, 0.0});
  for (const scene::Object& o : scene.objects)
    sim->AddSceneBody({o.name, o.shape.shape, o.shape.pose, true, 0.5});
  sim->Step(0.01);
  return sim;
}

namespace {

perception::HandMarkerTrackerParams MarkersOf(const Armar3Model& robot) {
  perception::HandMarkerTrackerParams params;
  params.markers.clear();
  for (const model::EndEffector& e : robot.eefs.end_effectors()) {
    if (e.marker) params.markers.push_back({e.marker->link, e.marker->offset});
  }
  return params;
}

}  // namespace

ClosedLoop::ClosedLoop(const Armar3Model& robot, simulation::Simulator& sim,
                       const model::Chain& chain, const std::string& eef, PathExecutorParams params,
                       VectorXd encoder_offsets, const scene::Scene* truth)
    : robot_(robot),
      sim_(sim),
      chain_(chain),
      tcp_link_(robot.eefs.Get(eef).tcp_link),
      executor_(robot.tree, chain, robot.eefs.Get(eef).marker, std::move(params)),
      offsets_(std::move(encoder_offsets)),
      truth_(truth) {
  const int dofs = robot.tree.num_dofs();
  if (offsets_.size() == 0) offsets_ = VectorXd::Zero(dofs);
  AMBIDEX_DEMAND(offsets_.size() == dofs);
  for (int d = 0; d < dofs; ++d)
    sim_of_dof_.push_back(static_cast<int>(sim.JointIndex(robot.tree.dof_joint(d).name)));
  if (truth_ != nullptr) {
    localizer_.emplace(*truth_);
    tracker_.emplace(robot.tree, MarkersOf(robot));
    const model::EndEffector& e = robot.eefs.Get(eef);
    int index = 0;
    for (const model::EndEffector& other : robot.eefs.end_effectors()) {
      if (!other.marker) continue;
      if (other.name == e.name) marker_index_ = index;
      ++index;
    }
  }
}

VectorXd ClosedLoop::Believed() const {
  VectorXd q(robot_.tree.num_dofs());
  const VectorXd& reading = sim_.joint_state().position;
  for (int d = 0; d < q.size(); ++d)
    q[d] = reading[sim_of_dof_[d]] + offsets_[d];
  return q;
}

VectorXd ClosedLoop::True() const {
  VectorXd q(robot_.tree.num_dofs());
  const VectorXd& truth = sim_.true_joint_state().position;
  for (int d = 0; d < q.size(); ++d)
    q[d] = truth[sim_of_dof_[d]];
  return q;
}

std::vector<perception::PerceivedBody> ClosedLoop::PerceiveScene(std::uint64_t seed) {
  AMBIDEX_DEMAND(localizer_.has_value());
  perception::StereoHeadParams params;
  params.seed = seed;
  perception::StereoHead head(robot_.tree, params);
  head.Update(True(), Believed());
  std::vector<perception::PerceivedBody> bodies;
  localizer_->Localize(head, bodies);
  return bodies;
}

RunResult ClosedLoop::Run(const std::vector<VectorXd>& path,
                          std::optional<Isometry3d> planned_target, bool visual_correction,
                          const LoopConfig& config) {
  RunResult result;
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> jitter(config.dt_min, config.dt_max);
  std::optional<perception::StereoHead> head;
  const bool perceive = truth_ != nullptr && config.camera_rate_hz > 0.0;
  if (perceive) {
    perception::StereoHeadParams params;
    params.seed = config.seed * 7919 + 13;
    head.emplace(robot_.tree, params);
  }
  if (!executor_.StartPath(path, planned_target, visual_correction)) {
    result.state = executor_.status().state;
    result.reason = executor_.status().reason;
    return result;
  }
  const int n = chain_.size();
  VectorXd q_chain(n), v(n), command = VectorXd::Zero(static_cast<Eigen::Index>(sim_.num_joints()));
  std::vector<Isometry3d> poses(static_cast<size_t>(robot_.tree.num_links()));
  std::vector<perception::MarkerObservation> markers;
  std::vector<perception::PerceivedBody> bodies;
  ExecutorInputs inputs;
  double frame_time = -std::numeric_limits<double>::infinity();
  MarkerSample marker;
  const double t0 = sim_.time();
  double last = t0 - config.dt_min;
  double next_frame = t0;
  bool stall_done = config.stall_start_s < 0.0;

  auto record = [&](bool stalled) {
    LoopSample s;
    s.time = sim_.time() - t0;
    s.true_tcp = sim_.TrueLinkPose(tcp_link_).translation();
    s.cspace_deviation = executor_.status().path_deviation;
    s.stalled = stalled;
    result.samples.push_back(s);
  };

  while (sim_.time() - t0 < config.max_time_s) {
    const double now = sim_.time();
    const double dt = now - last;
    last = now;
    const VectorXd believed = Believed();
    chain_.Gather(believed, q_chain);
    robot_.tree.ForwardKinematics(believed, poses);
    inputs.root_in_base = poses[chain_.root_link()];
    inputs.joint_state_age_s = now - sim_.joint_state().time;

    if (perceive && now >= next_frame - 1e-9) {
      while (next_frame <= now + 1e-9)
        next_frame += 1.0 / config.camera_rate_hz;
      head->Update(True(), believed);
      ++result.camera_frames;
      tracker_->Track(*head, markers);
      localizer_->Localize(*head, bodies);
      std::optional<Vector3d> target_in_frame;  // the target of this image, when it shows it
      for (const perception::PerceivedBody& b : bodies) {
        if (b.kind == perception::BodyKind::kObject &&
            b.index == static_cast<int>(truth_->target_index)) {
          inputs.target_in_base = b.pose_in_base;
          target_in_frame = b.pose_in_base.translation();
        }
      }
      if (marker_index_ >= 0 && markers[marker_index_].visible) {
        ++result.marker_frames;
        marker.visible = true;
        marker.position_in_base = markers[marker_index_].position_in_base;
        marker.target_in_frame = target_in_frame;
        const int right = robot_.tree.LinkIndex(head->params().right_camera_link);
        marker.viewpoint_in_base =
            0.5 * (head->believed_left_camera().translation() +
                   head->believed_poses()[static_cast<size_t>(right)].translation());
        frame_time = now;
        result.last_marker_frame_s = now - t0;
      }
    }
    if (perceive && std::isfinite(frame_time)) {
      marker.age_s = now - frame_time;
      inputs.marker = marker;
    }

    const ExecutorStatus& status = executor_.Update(dt, q_chain, inputs, v);
    if (getenv("AMBIDEX_LOOP_DEBUG") && result.samples.size() % 100 == 0)
      std::printf("t %.2f %s progress %.3f dev %.4f |dq| %.4f |e| %.4f contact %.1f N\n", now - t0,
                  ToString(status.state), status.progress, status.path_deviation,
                  status.cspace_delta.norm(), status.visual_error.norm(), sim_.contact_force());
    if (status.state != ExecutionState::kRunning && status.state != ExecutionState::kPaused) break;
    command.setZero();
    ScatterToSim(sim_, chain_, v * config.velocity_scale, command);
    sim_.CommandJointVelocities(command);
    record(false);

    if (!stall_done && now - t0 >= config.stall_start_s) {
      stall_done = true;  // the loop hangs; the servo runs the last command (no new one)
      const double end = sim_.time() + config.stall_duration_s;
      while (sim_.time() < end - 1e-9) {
        sim_.Step(std::min(0.01, end - sim_.time()));
        record(true);
      }
      continue;
    }
    sim_.Step(config.dt_min == config.dt_max ? config.dt_min : jitter(rng));
  }
  // Let the arm come to rest with a zero command, then measure.
  command.setZero();
  for (int i = 0; i < 30; ++i) {
    sim_.CommandJointVelocities(command);
    sim_.Step(0.01);
  }
  result.state = executor_.status().state;
  result.reason = executor_.status().reason;
  result.corrections = executor_.status().corrections;
  result.settle_frames = executor_.status().settle_frames;
  result.settle_standard_error = executor_.status().settle_standard_error;
  result.calibrated = executor_.status().calibrated_orientation;
  result.calibration_frames = executor_.status().calibration_frames;
  result.calibration_rejected = executor_.status().calibration_rejected;
  result.calibration_std_ratio = executor_.status().calibration_std_ratio;
  result.time = last - t0;
  result.true_tcp = sim_.TrueLinkPose(tcp_link_);
  result.final_filtered_error = executor_.status().visual_error;
  if (perceive && executor_.has_marker()) {
    // Noise-free decomposition of what the correction could and could not see (closed_loop.hpp).
    std::vector<Isometry3d> believed(poses.size()), truth(poses.size());
    const VectorXd qb = Believed();
    robot_.tree.ForwardKinematics(qb, believed);
    robot_.tree.ForwardKinematics(True(), truth);
    const Isometry3d head_error = head->believed_left_camera() * head->true_left_camera().inverse();
    const Eigen::Matrix3d rb = believed[chain_.tip_link()].linear();
    const Eigen::Matrix3d rt = truth[chain_.tip_link()].linear();
    const Vector3d o = executor_.marker_in_tcp();
    result.hybrid_bias = (rb - head_error.linear() * rt) * o;
    result.calibrated_bias = result.hybrid_bias;
    if (executor_.calibration() != nullptr) {
      MarkerCalibration calibration = *executor_.calibration();  // TcpOrientation is not const
      Eigen::Matrix3d rc;
      chain_.Gather(qb, q_chain);
      if (calibration.TcpOrientation(q_chain, believed[chain_.root_link()], rc))
        result.calibrated_bias = (rc - head_error.linear() * rt) * o;
    }
    const Vector3d marker_vision =
        head_error * (truth[chain_.tip_link()] * o);  // the marker seen without noise
    const Vector3d target_vision =
        head_error * (truth_->robot_pose.inverse() * truth_->target().shape.pose).translation();
    chain_.Gather(qb, q_chain);
    const VectorXd q_path = q_chain - executor_.status().cspace_delta;
    const Vector3d tcp_path = (believed[chain_.root_link()] * chain_.TipPose(q_path)).translation();
    if (planned_target) {
      const Vector3d r_virtual = planned_target->translation() - tcp_path;
      const Vector3d r_vision = target_vision - (marker_vision - rb * o);
      result.final_noise_free_error = r_virtual - r_vision;
      const Vector3d tcp_end =
          (believed[chain_.root_link()] * chain_.TipPose(path.back())).translation();
      result.relation_residual = r_vision - (planned_target->translation() - tcp_end);
      result.end_tolerance_offset = tcp_path - tcp_end;
    }
  }
  return result;
}

void WritePerceivedScene(const scene::Scene& truth, const model::KinematicTree& tree,
                         const std::vector<perception::PerceivedBody>& bodies,
                         const VectorXd& start, const std::string& out_file) {
  YAML::Node doc = YAML::LoadFile(truth.file.string());
  doc["robot"] = std::filesystem::absolute(truth.robot).string();
  doc["end_effectors"] = std::filesystem::absolute(truth.end_effectors).string();
  auto pose_node = [&](const Isometry3d& pose_in_base) {
    const Isometry3d world = truth.robot_pose * pose_in_base;
    const Vector3d ypr = world.linear().eulerAngles(2, 1, 0);
    YAML::Node pose;
    pose.SetStyle(YAML::EmitterStyle::Flow);
    for (int i = 0; i < 3; ++i)
      pose["xyz"].push_back(world.translation()[i]);
    pose["rpy"].push_back(ypr[2]);
    pose["rpy"].push_back(ypr[1]);
    pose["rpy"].push_back(ypr[0]);
    return pose;
  };
  for (const perception::PerceivedBody& b : bodies) {
    const char* key = b.kind == perception::BodyKind::kObject ? "objects" : "obstacles";
    for (YAML::Node entry : doc[key]) {
      if (entry["name"].as<std::string>() == b.name) entry["pose"] = pose_node(b.pose_in_base);
    }
  }
  YAML::Node start_node(YAML::NodeType::Map);
  for (int d = 0; d < tree.num_dofs(); ++d)
    start_node[tree.dof_joint(d).name] = start[d];
  doc["start"] = start_node;
  std::ofstream out(out_file);
  out << doc << "\n";
  AMBIDEX_DEMAND(out.good());
}

double DistanceToPolyline(const Vector3d& point, const std::vector<Vector3d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Vector3d d = points[i + 1] - points[i];
    const double len2 = d.squaredNorm();
    const double r = len2 > 0.0 ? std::clamp((point - points[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (points[i] + r * d - point).norm());
  }
  if (points.size() == 1) best = (points[0] - point).norm();
  return best;
}

std::vector<Vector3d> WorkspacePath(const model::KinematicTree& tree, const model::Chain& chain,
                                    const std::vector<VectorXd>& path, const VectorXd& q_true,
                                    const Isometry3d& robot_pose) {
  std::vector<Vector3d> out;
  std::vector<Isometry3d> poses(static_cast<size_t>(tree.num_links()));
  VectorXd q = q_true;
  constexpr int kSamples = 100;
  for (size_t s = 0; s + 1 < path.size(); ++s) {
    for (int k = 0; k <= kSamples; ++k) {
      const double r = static_cast<double>(k) / kSamples;
      chain.Scatter((1.0 - r) * path[s] + r * path[s + 1], q);
      tree.ForwardKinematics(q, poses);
      out.push_back((robot_pose * poses[chain.tip_link()]).translation());
    }
  }
  return out;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t m = values.size() / 2;
  return values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

double Max(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

}  // namespace ambidex::execution::testing
