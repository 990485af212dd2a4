#pragma once
/// @file
/// The simulated hands: open/close commands per end effector, a configurable closing time, and
/// the grasp attachment in the Simulator when a hand has closed. DDS-free (the component maps the
/// HandCommand/HandState messages onto it), so its state machine is tested without a transport.
///
/// Why the TCP: Simulator::Grasp attaches the nearest graspable object whose surface lies within
/// a distance of a link's origin; the scene's grasps are TCP poses (the TCP a centimetre outside
/// the object), so the TCP link of the end-effector file is the point a closing hand grasps at.
///
/// The contact shape follows the hand: Close() calls Simulator::Grasp, which also switches the
/// hand body to its closed contact shapes, and an open calls Simulator::Release, which brings the
/// open shapes back (SimulatorParams::hand_contact; ARMAR-III's open hand: hand_contact.hpp).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "components/simulation/simulator.hpp"

namespace ambidex::simulation {

/// One hand: the end effector's name and the link whose origin grasps (its TCP).
struct HandSpec {
  std::string eef;
  std::string link;
};

/// Parameters of HandController.
struct HandParams {
  /// The farthest an object's surface may be from the TCP for a closing hand to grasp it [m].
  double max_distance = 0.05;
  /// Simulated time from a close command until the hand is closed (and holds the object) [s].
  double close_s = 0.5;

  /// @throws ambidex::InputError naming the first bad field.
  void Validate() const;
};

/// What a hand command does.
enum class HandAction { kOpen, kClose };

/// The outcome of HandController::Command.
enum class HandCommandStatus {
  kAccepted,    ///< the hand opens / starts closing (or already is in that state)
  kUnknownEef,  ///< no hand of that name: nothing changed
};

/// The state of one hand.
struct HandStatus {
  std::string eef;
  std::string link;
  bool closed = false;         ///< closed now (false while still closing)
  bool closing = false;        ///< a close is in progress; completes at close_at
  double close_at = 0.0;       ///< simulation time the close completes [s]
  std::string grasped_object;  ///< "" when nothing is held
  std::uint64_t last_command_id = 0;
};

/// Opens and closes the hands of one Simulator. Not thread-safe: the caller steps both.
class HandController final {
 public:
  /// @throws ambidex::InputError for bad params, an empty or duplicate eef name, or a link the
  ///   simulator does not have (naming it).
  HandController(std::vector<HandSpec> hands, HandParams params, const Simulator& sim);

  /// Applies a command at simulation time `now`. A close on a closed or closing hand and an open
  /// on an open hand only record the id. An open releases the held object at once and cancels a
  /// close in progress. With close_s = 0 a close grasps at once.
  /// @return kUnknownEef (and no change) when `eef` names no hand.
  HandCommandStatus Command(std::string_view eef, HandAction action, std::uint64_t id, double now,
                            Simulator& sim);

  /// Completes the closes due by `now` (grasping the nearest object within reach).
  /// @return true when a hand's state changed.
  bool Update(double now, Simulator& sim);

  /// The hands, in the order given.
  const std::vector<HandStatus>& hands() const { return hands_; }
  /// The hand called `eef`, or nullptr.
  const HandStatus* Find(std::string_view eef) const;
  const HandParams& params() const { return params_; }

 private:
  void Close(HandStatus& hand, Simulator& sim);
  HandStatus* FindMutable(std::string_view eef);

  std::vector<HandStatus> hands_;
  HandParams params_;
};

}  // namespace ambidex::simulation
