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

/// Reads a problem file.
/// @param joints the number of joints a configuration has (the robot's planning chain); 0: as
///   many as the first problem's start.
/// @throws ambidex::InputError "file: problem N (scene #i): field 'x': why" when the file is
///   missing, a field is missing or has the wrong type or size (a start of another size than
///   `joints` names the start), a configuration does not have the same size as the start, the
///   index does not fit an int, or an obstacle type is unknown; "file:line:col: problem N: field
///   'x': why" when the file is not JSON or a number overflows a double.
std::vector<MbmProblem> LoadMbmProblems(const std::string& path, std::size_t joints = 0);
/// As LoadMbmProblems() from a JSON text; `source` names it in messages.
std::vector<MbmProblem> ParseMbmProblems(const std::string& text, const std::string& source,
                                         std::size_t joints = 0);

/// The obstacles of a problem as a sphere-model world.
std::shared_ptr<const sphere_collision::SphereWorld> WorldOf(const MbmProblem& problem);

}  // namespace ambidex::bench
