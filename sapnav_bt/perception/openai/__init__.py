"""VLM backend for any OpenAI-compatible chat endpoint (vLLM, SGLang, Ollama, OpenAI).

:class:`OpenAIVLM` answers the room, region, sufficiency and verification queries and parses
instructions; :class:`ChatClient` is the standard-library HTTP client underneath (retries,
timeouts, JSON-schema output, the API key read from an environment variable only).
See ``docs/vlm-server.md``.
"""

from .backend import OpenAIVLM, load_prompt
from .client import AnswerRejectedError, ChatClient, OpenAIConfig, Usage
from .images import crop_candidate, encode_image, highlight_candidate, stitch_views

__all__ = [
    "AnswerRejectedError",
    "ChatClient",
    "OpenAIConfig",
    "OpenAIVLM",
    "Usage",
    "crop_candidate",
    "encode_image",
    "highlight_candidate",
    "load_prompt",
    "stitch_views",
]
