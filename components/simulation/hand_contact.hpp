#pragma once
/// @file
/// ARMAR-III's hand as the simulation's contact model: open and closed shapes per hand link
/// (SimulatorParams::hand_contact). The planner keeps the URDF collision geometry.
///
/// Why: the URDF hand is one rigid link whose finger box (the four fingers straight, Simox q = 0)
/// runs along the grasp axis from the palm (z = 0.104 m) to z = 0.192 m, through the TCP
/// (z = 0.13 m, Simox "TCP L/R"). The kitchen scene's grasps put the object's near face about
/// 1 cm ahead of the TCP, so that box overlaps the target by ~4 cm at every planned grasp. The
/// Simox hand clears the space ahead of the TCP with one joint: "Hand Palm 2" (the segment that
/// carries the four fingers, +-90 deg about the hand's -y axis). Swung to the thumb side (+90
/// deg, the fingers straight) the finger column lies across the palm, beside the thumb, and the
/// hand's front is the back of Palm 2, 5.4 cm behind the target's face at every kitchen grasp.
/// Swung the other way (away from the thumb, which would leave thumb and fingers on either side
/// of the grasp axis) the fingers point along the hand's +x, which is down at the side grasps:
/// at l_side_60_low they would reach 7 cm into the sideboard, so that pose is not usable.
///
/// Open (before a close and after an open): Palm 1 (the URDF palm box below Palm 2's pivot),
/// Palm 2 and the fingers swung by +90 deg about the pivot, the thumb spread along -x (Simox
/// q = 0, the URDF thumb box). Closed (after Simulator::Grasp): the URDF boxes, i.e. the planner's
/// hand: the finger column around the grasp axis encloses the held object (which touches
/// nothing while held), and the lift the planner checked with that hand stays contact-free.
///
/// Numbers (hand frame: z out of the hand, palm facing -x, metres), from
/// robots/armar3/simox/ArmarIII-{Left,Right}Hand.xml: Palm 1 at z = 0.036, Palm 2's pivot at
/// (-0.0087, +-0.0135, 0.06525), the finger bases 0.0404 above the pivot, the thumb at
/// (-0.0489, 0, 0.06525); box cross-sections (x 0.042 palm / 0.026 fingers, y 0.096 centred on
/// y = -+0.023, finger length 0.088) as tools/armar3/generate_urdf.py writes them in the URDF.
#include <string>
#include <vector>

#include "components/simulation/simulator_params.hpp"

namespace ambidex::simulation {

/// Which hand of ARMAR-III.
enum class Armar3Side { kLeft, kRight };

/// Angle of Simox's "Hand Palm 2" joint in the open hand [rad] (its upper limit).
inline constexpr double kArmar3OpenPalm2Angle = 1.5707963267948966;

/// The open and closed contact shapes of one ARMAR-III hand, for link `hand_left` / `hand_right`.
HandContactSpec Armar3HandContact(Armar3Side side);

/// Both hands (left, right).
std::vector<HandContactSpec> Armar3HandContact();

}  // namespace ambidex::simulation
