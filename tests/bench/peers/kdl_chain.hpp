#pragma once
/// @file
/// An Ambidex model::Chain as an orocos-kdl KDL::Chain, for the benchmarks that run KDL as a peer
/// (tests/bench/model: FK and Jacobian; tests/bench/peers: IK). Built the way kdl_parser builds a
/// chain from a URDF (kdl_parser is not packaged in Debian without ROS): one segment per link of
/// the path, its joint at the URDF joint origin with the axis expressed in the parent frame, and
/// the joint origin as the segment's tip frame; fixed joints become KDL::Joint::None. The movable
/// joints appear in path order, which is the chain-local order of model::Chain.
/// Header-only; include it only in targets that link orocos-kdl (AMBIDEX_HAVE_KDL).
#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::bench_peers {

/// The path root -> tip of `chain` as a KDL chain (see the file comment).
inline KDL::Chain ToKdl(const model::KinematicTree& tree, const model::Chain& chain) {
  KDL::Chain out;
  for (int l : chain.path_links()) {
    const auto& j = tree.joint(tree.link(l).parent_joint);
    const Eigen::Matrix3d r = j.origin.linear();
    const Eigen::Vector3d p = j.origin.translation();
    KDL::Frame origin(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                    r(2, 1), r(2, 2)),
                      KDL::Vector(p.x(), p.y(), p.z()));
    if (j.movable()) {
      const Eigen::Vector3d a = r * j.axis;
      out.addSegment(KDL::Segment(
          tree.link(l).name,
          KDL::Joint(j.name, origin.p, KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis),
          origin));
    } else {
      out.addSegment(KDL::Segment(tree.link(l).name, KDL::Joint(j.name, KDL::Joint::None), origin));
    }
  }
  return out;
}

/// A KDL frame as an Eigen isometry.
inline Eigen::Isometry3d ToEigen(const KDL::Frame& f) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      out.linear()(r, c) = f.M(r, c);
    out.translation()[r] = f.p[r];
  }
  return out;
}

/// An Eigen isometry as a KDL frame.
inline KDL::Frame ToKdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                  r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

}  // namespace ambidex::bench_peers
