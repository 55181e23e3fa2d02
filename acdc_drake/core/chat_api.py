"""One OpenAI-compatible chat-completions endpoint (`POST {base}/chat/completions`).

Shared by the chat director and the VLM preference oracle; covers Gemini's
OpenAI-compatible endpoint, OpenAI, Ollama, vLLM and the llama.cpp server.
Transport errors and unparsable answers are retried with exponential
back-off; a request the server refuses outright (400/401/403/404) is not,
since retrying cannot fix a bad request, key or model name.
"""

from __future__ import annotations

import base64
import json
import time
import urllib.error
import urllib.request
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from acdc_drake.core.errors import AcdcInputError, redact, register_secret

T = TypeVar("T")

_NOT_RETRIED_HTTP = (400, 401, 403, 404)


class ChatEndpoint:
    def __init__(
        self,
        base_url: str,
        model: str,
        api_key: str = "",
        timeout_s: float = 60.0,
        max_retries: int = 2,
        retry_backoff_s: float = 0.5,
    ):
        self.base_url = base_url.rstrip("/")
        self.model = model
        self.api_key = api_key
        register_secret(api_key)  # never printed, even if a server echoes it
        self.timeout_s = float(timeout_s)
        self.max_retries = int(max_retries)
        self.retry_backoff_s = float(retry_backoff_s)

    def post(self, messages: list) -> str:
        """The first choice's message content (temperature 0)."""
        body = {"model": self.model, "temperature": 0, "messages": messages}
        headers = {"Content-Type": "application/json"}
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        req = urllib.request.Request(
            self.base_url + "/chat/completions", data=json.dumps(body).encode(), headers=headers, method="POST"
        )
        with urllib.request.urlopen(req, timeout=self.timeout_s) as resp:
            return json.loads(resp.read().decode("utf-8"))["choices"][0]["message"]["content"]

    def ask(self, messages: list, parse: Callable[[str], T], failure: Callable[[str], str]) -> T:
        """`parse(text)` returns the answer or raises ValueError/KeyError/
        IndexError/TypeError; after the last attempt `failure(reason)` is the
        message of the AcdcInputError raised."""
        last = ""
        for attempt in range(self.max_retries + 1):
            try:
                return parse(self.post(messages))
            except urllib.error.HTTPError as e:
                last = f"HTTP {e.code} {e.reason}"
                if e.code in _NOT_RETRIED_HTTP:
                    break
            except (urllib.error.URLError, TimeoutError, OSError) as e:
                last = f"no answer ({e})"
            except (ValueError, KeyError, IndexError, TypeError) as e:
                last = f"invalid answer: {e}"
            if attempt < self.max_retries:
                time.sleep(self.retry_backoff_s * 2**attempt)
        raise AcdcInputError(redact(failure(last)))


def image_data_url(color: np.ndarray) -> str:
    """PNG data URL of an RGB uint8 image."""
    import cv2

    ok, buf = cv2.imencode(".png", np.ascontiguousarray(color[:, :, ::-1]))
    if not ok:
        raise AcdcInputError("could not encode a rendered view as PNG for the VLM oracle")
    return "data:image/png;base64," + base64.b64encode(buf.tobytes()).decode("ascii")
