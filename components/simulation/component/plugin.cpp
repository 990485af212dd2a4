// The simulation plugin's entry point: registers simulation::Simulation for graphs.
#include "components/simulation/component/simulation_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(simulation, ambidex::simulation::SimulationComponent);
