// The execution plugin's entry point: registers execution::Execution for graphs.
#include "components/execution/component/execution_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(execution, ambidex::execution::ExecutionComponent);
