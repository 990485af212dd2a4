// The recording plugin's entry point: registers recording::Playback for graphs.
#include "framework/recording/component/playback_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(recording, ambidex::recording::PlaybackComponent);
