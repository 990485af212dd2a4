#include "framework/robotics/collision/sphere_cover.hpp"

#include <algorithm>
#include <cmath>

namespace ambidex::collision {

std::vector<CoverSphere> CoverWithSpheres(const geometry::Shape& shape, double tolerance,
                                          std::size_t max_spheres) {
  using geometry::ShapeType;
  max_spheres = std::max<std::size_t>(1, max_spheres);
  std::vector<CoverSphere> out;
  const double r = shape.size.x();
  switch (shape.type) {
    case ShapeType::kSphere:
      out.push_back({Eigen::Vector3d::Zero(), r});
      break;
    case ShapeType::kCylinder: {
      // n equal slabs along z; a slab of height h is covered by the sphere at its centre with
      // radius sqrt(r^2 + (h/2)^2).
      const double l = shape.size.y();
      const double half_slab_max =
          r * std::sqrt(std::max(0.0, (1 + tolerance) * (1 + tolerance) - 1));
      std::size_t n =
          half_slab_max > 0 ? static_cast<std::size_t>(std::ceil(l / (2 * half_slab_max))) : 1;
      n = std::clamp<std::size_t>(n, 1, max_spheres);
      const double h = l / static_cast<double>(n);
      const double radius = std::hypot(r, 0.5 * h);
      for (std::size_t i = 0; i < n; ++i) {
        out.push_back(
            {Eigen::Vector3d(0, 0, -0.5 * l + (static_cast<double>(i) + 0.5) * h), radius});
      }
      break;
    }
    case ShapeType::kCapsule: {
      // Spheres centred on the segment, ends included, consecutive centres s apart.
      const double l = shape.size.y();
      const double half_gap_max =
          r * std::sqrt(std::max(0.0, (1 + tolerance) * (1 + tolerance) - 1));
      std::size_t gaps =
          half_gap_max > 0 ? static_cast<std::size_t>(std::ceil(l / (2 * half_gap_max))) : 1;
      if (l <= 0.0) gaps = 0;
      // A point within r of the segment is within s/2 (along it) of a centre, so within
      // sqrt(r^2 + (s/2)^2) of it; the caps' nearest segment points are end centres.
      gaps = std::min(gaps, max_spheres - 1);
      if (gaps == 0) {  // one sphere: at the centre, reaching the cap tips
        out.push_back({Eigen::Vector3d::Zero(), r + 0.5 * l});
        break;
      }
      const double s = gaps > 0 ? l / static_cast<double>(gaps) : 0.0;
      const double radius = std::hypot(r, 0.5 * s);
      for (std::size_t i = 0; i <= gaps; ++i) {
        out.push_back({Eigen::Vector3d(0, 0, -0.5 * l + static_cast<double>(i) * s), radius});
      }
      break;
    }
    case ShapeType::kBox: {
      const Eigen::Vector3d e = shape.size;
      std::size_t best[3] = {1, 1, 1};
      double best_radius = 0.5 * e.norm();
      for (std::size_t nx = 1; nx <= max_spheres; ++nx) {
        for (std::size_t ny = 1; nx * ny <= max_spheres; ++ny) {
          for (std::size_t nz = 1; nx * ny * nz <= max_spheres; ++nz) {
            const double radius = 0.5 * Eigen::Vector3d(e.x() / nx, e.y() / ny, e.z() / nz).norm();
            if (radius < best_radius - 1e-12) {
              best_radius = radius;
              best[0] = nx;
              best[1] = ny;
              best[2] = nz;
            }
          }
        }
      }
      const Eigen::Vector3d cell(e.x() / best[0], e.y() / best[1], e.z() / best[2]);
      for (std::size_t i = 0; i < best[0]; ++i) {
        for (std::size_t j = 0; j < best[1]; ++j) {
          for (std::size_t k = 0; k < best[2]; ++k) {
            const Eigen::Vector3d c =
                -0.5 * e +
                Eigen::Vector3d((i + 0.5) * cell.x(), (j + 0.5) * cell.y(), (k + 0.5) * cell.z());
            out.push_back({c, best_radius});
          }
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace ambidex::collision
