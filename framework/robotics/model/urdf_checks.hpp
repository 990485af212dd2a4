#pragma once
/// @file
/// The checks of a URDF that urdfdom does not make or reports without a place: done on the XML
/// (tinyxml2 keeps the line numbers) before urdfdom reads it, so that every error names the
/// file, the line and the element, and urdfdom's own messages (which name a line of urdfdom's
/// source, not of the file) are not needed.
#include <string>

namespace tinyxml2 {
class XMLElement;
}

namespace ambidex::model {

/// Every number a link or joint gives, before urdfdom parses it:
/// - each attribute urdfdom reads as numbers (`<origin xyz rpy>`, `<mass value>`, `<inertia>`,
///   `<box size>`, `<cylinder radius length>`, `<sphere radius>`, `<axis xyz>`, `<limit>`,
///   `<dynamics>`, `<safety_controller>`, `<calibration>`, `<mimic>`, `<mesh scale>`,
///   `<color rgba>`, also of the top-level materials) holds that many finite numbers (nan, inf
///   and text are refused); the required ones are present;
/// - physical meaning: a mass at least 0; inertia diagonal entries at least 0; box sizes,
///   cylinder radius and length and sphere radius above 0; the `<axis>` of a movable joint not
///   zero; limits lower <= upper; velocity, effort, damping and friction at least 0.
/// @throws InputError "<source>:<line>: link|joint|material '<name>': <element attr="value">:
///   <why>".
void CheckUrdfNumbers(const tinyxml2::XMLElement& robot, const std::string& source);

/// The tree: exactly one root link (no joint's child), and every link reachable from it.
/// Run after the structural checks of the links and joints (names, known links, one parent each).
/// @throws InputError naming the file, the root links and their lines, or a joint of a loop.
void CheckUrdfTree(const tinyxml2::XMLElement& robot, const std::string& source);

}  // namespace ambidex::model
