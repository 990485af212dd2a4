#pragma once
/// @file
/// Conservative sphere models of primitives: a few spheres whose union contains the shape. The
/// checker uses them as a mid phase between a shape's bounding sphere and the exact test: if no
/// covering sphere of shape A comes within the margin of shape B (a closed-form point distance),
/// A and B cannot touch. Long cylinders and boxes (upper arm, forearm, torso) are then separated
/// from nearby bodies without GJK; only pairs within about a tenth of a radius of contact go to it.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::collision {

/// One covering sphere in the shape's frame.
struct CoverSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Spheres whose union contains `shape` (in its own frame).
///  - sphere: itself;
///  - cylinder / capsule: spheres on the axis, as few as keep the radius within (1 + tolerance) of
///    the shape's (a flat disc gets one sphere of its rim radius);
///  - box: a grid of equal cells, the grid with at most `max_spheres` cells whose cell
///    half-diagonal is smallest.
/// @param max_spheres upper bound on the count (>= 1).
std::vector<CoverSphere> CoverWithSpheres(const geometry::Shape& shape, double tolerance = 0.15,
                                          std::size_t max_spheres = 8);

}  // namespace ambidex::collision
