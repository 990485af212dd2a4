#pragma once
/// @file
/// Clearance from the bodies a grasp must not touch: every obstacle and every object but the
/// target grows by a distance, so that a path checked against the grown bodies keeps at least
/// that distance from the real ones.
///
/// Why grow the bodies and not the checker's margin: the margin is one number for the whole
/// world, and the target must stay reachable (the hand touches it, the forearm passes close to
/// it). Execution deviates from the plan by a few millimetres (perception error of the scene,
/// tracking, visual correction moving the hand relative to the perceived obstacles), so a path
/// planned 1 cm from the sideboard touched it. Growing a box by d in every half extent, a
/// cylinder's radius and half length, a sphere's or capsule's radius by d holds every point
/// within d of the body: conservative, exact for round shapes.
#include "framework/robotics/geometry/shape.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::planning {

/// `shape` grown by `distance` (>= 0) on every side.
geometry::Shape Grown(const geometry::Shape& shape, double distance);

/// Grows every obstacle and every object but the target of `scene` by `distance` (>= 0).
void GrowNonTargets(scene::Scene& scene, double distance);

}  // namespace ambidex::planning
