#pragma once
/// @file
/// The MotionBenchMaker problem set (scenes/mbm/panda_problems.json; conventions in
/// scenes/mbm/README.md): loading with errors that name the file, the problem and the field, and
/// the obstacle world of a problem as VAMP models it (`vamp_model`: cylinders become capsules, or
/// cuboids in the `box` scene), so figures compare with VAMP's on equal terms.
#include <memory>
#include <string>
#include <vector>

#include "framework/robotics/geometry/shape.hpp"
#include "framework/robotics/sphere_collision/sphere_world.hpp"

namespace ambidex::bench {

/// One obstacle, as VAMP models it, in the world frame (the robot's root link).
struct MbmObstacle {
  std::string name;
  geometry::PlacedShape shape;
};

/// One planning problem: an exact start and goal of the planning joints among obstacles.
struct MbmProblem {
  std::string scene;
  int index = 0;
  bool valid = true;
  std::vector<double> start;
  std::vector<double> goal;
  std::vector<MbmObstacle> obstacles;
};

/// Reads a problem file. @throws ambidex::InputError "file: problem N (scene #i): field 'x': why"
///   when the file is missing or not JSON, a field is missing or has the wrong type or size, a
///   configuration does not have the same size as the first problem's, or an obstacle type is
///   unknown.
std::vector<MbmProblem> LoadMbmProblems(const std::string& path);
/// As LoadMbmProblems() from a JSON text; `source` names it in messages.
std::vector<MbmProblem> ParseMbmProblems(const std::string& text, const std::string& source);

/// The obstacles of a problem as a sphere-model world.
std::shared_ptr<const sphere_collision::SphereWorld> WorldOf(const MbmProblem& problem);

}  // namespace ambidex::bench
