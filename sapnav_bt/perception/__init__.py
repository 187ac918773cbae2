"""Perception protocols and answer models; backends live in sim/ (simulated), openai/ (OpenAI-compatible VLM) and hf/ (transformers / torch)."""
