"""Simulated perception: the one agent-facing place allowed to read simulator ground truth (Observation.privileged), answering with a documented, seeded noise model."""
