#pragma once
/// @file
/// The mean of several perceptions of one scene: every body's pose averaged over the frames that
/// saw it. Why: a stereo localization carries several millimetres of noise per frame, so a plan
/// made on one frame can find a grasp blocked or a gap closed that the true scene leaves open; a
/// re-plan after such a failure averages the frames of a still head instead (the task's retry).
///
/// Bodies are matched by name (obstacles with obstacles, objects with objects). A position is
/// the arithmetic mean; a rotation the normalized mean of the frames' quaternions, each first
/// put in the hemisphere of the newest frame's, which for the small spreads of one localization
/// is the rotation closest to all of them.
#include <span>

#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scene {

/// The newest frame (the last one) with each body's pose replaced by the mean of that body's
/// poses over all frames that have it; everything else (shapes, grasps, target, start, robot)
/// is the newest frame's. Bodies only older frames have are dropped.
/// @pre !frames.empty(), no null frame.
Scene AverageBodyPoses(std::span<const Scene* const> frames);

}  // namespace ambidex::scene
