"""NavEnv adapters for external simulators and robots (Habitat, ...); optional imports."""
