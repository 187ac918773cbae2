"""Real-model backends through transformers and torch (GroundingDINO, SAM, Places365, CLIP); optional extra `hf`."""
