# Installation and the CMake package config (find_package(Ambidex) for plugin developers).
# Owned by the runtime (framework/); see docs/ARCHITECTURE.md.
