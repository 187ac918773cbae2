"""VLM backend for any OpenAI-compatible chat endpoint (vLLM, SGLang, Ollama, OpenAI)."""
