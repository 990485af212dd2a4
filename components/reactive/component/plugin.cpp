// The reactive plugin's entry point: registers reactive::Reactive for graphs.
#include "components/reactive/component/reactive_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(reactive, ambidex::reactive::ReactiveComponent);
