#include "components/simulation/hand_controller.hpp"

#include <cmath>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::simulation {

void HandParams::Validate() const {
  AMBIDEX_THROW_UNLESS(std::isfinite(max_distance) && max_distance >= 0.0, InputError,
                       "hand params: max_distance must be >= 0 (got {})", max_distance);
  AMBIDEX_THROW_UNLESS(std::isfinite(close_s) && close_s >= 0.0, InputError,
                       "hand params: close_s must be >= 0 (got {})", close_s);
}

HandController::HandController(std::vector<HandSpec> hands, HandParams params, const Simulator& sim)
    : params_(params) {
  params_.Validate();
  for (HandSpec& spec : hands) {
    AMBIDEX_THROW_UNLESS(!spec.eef.empty(), InputError, "hand: the end-effector name is empty");
    AMBIDEX_THROW_UNLESS(Find(spec.eef) == nullptr, InputError, "hand '{}': duplicate name",
                         spec.eef);
    sim.TrueLinkPose(spec.link);  // throws naming the link and the URDF when it does not exist
    HandStatus h;
    h.eef = std::move(spec.eef);
    h.link = std::move(spec.link);
    hands_.push_back(std::move(h));
  }
}

const HandStatus* HandController::Find(std::string_view eef) const {
  for (const HandStatus& h : hands_) {
    if (h.eef == eef) return &h;
  }
  return nullptr;
}

HandStatus* HandController::FindMutable(std::string_view eef) {
  for (HandStatus& h : hands_) {
    if (h.eef == eef) return &h;
  }
  return nullptr;
}

HandCommandStatus HandController::Command(std::string_view eef, HandAction action, std::uint64_t id,
                                          double now, Simulator& sim) {
  HandStatus* hand = FindMutable(eef);
  if (hand == nullptr) return HandCommandStatus::kUnknownEef;
  hand->last_command_id = id;
  switch (action) {
    case HandAction::kOpen:
      hand->closing = false;
      if (hand->closed) {
        sim.Release(hand->link);
        hand->closed = false;
        hand->grasped_object.clear();
      }
      break;
    case HandAction::kClose:
      if (hand->closed || hand->closing) break;
      hand->closing = true;
      hand->close_at = now + params_.close_s;
      if (params_.close_s <= 0.0) Close(*hand, sim);
      break;
  }
  return HandCommandStatus::kAccepted;
}

bool HandController::Update(double now, Simulator& sim) {
  bool changed = false;
  for (HandStatus& hand : hands_) {
    // Half a microsecond of slack: simulation time is a sum of 1 ms steps.
    if (hand.closing && now + 5e-7 >= hand.close_at) {
      Close(hand, sim);
      changed = true;
    }
  }
  return changed;
}

void HandController::Close(HandStatus& hand, Simulator& sim) {
  hand.closing = false;
  hand.closed = true;
  hand.grasped_object = sim.Grasp(hand.link, params_.max_distance);
}

}  // namespace ambidex::simulation
