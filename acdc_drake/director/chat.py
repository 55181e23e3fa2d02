"""Director backed by an OpenAI-compatible chat API with images.

Covers Gemini's OpenAI-compatible endpoint, OpenAI, Ollama, vLLM and the
llama.cpp server.  Every answer must be JSON of a fixed shape; an answer
that stays invalid after the retries is one clear error, never a guess.
"""

from __future__ import annotations

import json
import os
import re

from acdc_drake.core.chat_api import ChatEndpoint, image_data_url
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.director.config import DirectorConfig
from acdc_drake.director.director import OfflineDirectorModel
from acdc_drake.director.shots import PACES, SHOT_LIST_SCHEMA, SHOT_TYPES, describe, validate_shot_list

SYSTEM = (
    "You are the director of an indoor drone video. You plan camera waypoints inside one building "
    "from what an exploration video of it shows. Answer only with JSON."
)


class ChatClient(ChatEndpoint):
    def ask_json(self, messages: list, validate, what: str):
        """The first JSON object of the answer, through `validate(dict)`
        (which returns the parsed value or raises ValueError)."""

        def parse(text: str):
            match = re.search(r"\{.*\}", text or "", flags=re.S)
            if not match:
                raise ValueError(f"no JSON object in {text!r:.200}")
            return validate(json.loads(match.group(0)))

        return self.ask(messages, parse, lambda last: (
            f"director: the chat model {self.model!r} at {self.base_url} gave no valid {what} after "
            f"{self.max_retries + 1} attempts ({last}); check director.chat_base_url/chat_model/chat_api_key "
            "or use director.backend: offline"
        ))


class ChatDirectorModel:
    def __init__(self, client: ChatClient):
        self.client = client

    @staticmethod
    def from_config(config: DirectorConfig) -> "ChatDirectorModel":
        base = config.chat_base_url or os.environ.get("ACDC_LLM_BASE_URL", "")
        model = config.chat_model or os.environ.get("ACDC_LLM_MODEL", "")
        key = config.chat_api_key or os.environ.get("ACDC_LLM_API_KEY", "")
        if not base or not model:
            raise AcdcInputError(
                "director.backend 'chat' needs director.chat_base_url and director.chat_model "
                "(or ACDC_LLM_BASE_URL / ACDC_LLM_MODEL), e.g. http://127.0.0.1:11434/v1 and llava"
            )
        return ChatDirectorModel(ChatClient(base, model, key, config.chat_timeout_s, config.chat_max_retries))

    def write_shot_list(self, prompt, environment, n=0, max_shots=10):
        """The same shot list the offline director writes, answered as JSON
        by `SHOT_LIST_SCHEMA` and checked by `validate_shot_list` against
        the rooms and objects the scan shows."""
        rooms = {r.name: list(r.objects) for r in environment.rooms}
        count = f"exactly {n}" if n > 0 else f"between 2 and {max_shots}"
        ask = (
            f"{environment.text()}\nThe user asks: {prompt!r}\n"
            f"Plan {count} shots. Each shot films rooms of this building (by the names above: "
            f"{', '.join(rooms)}), optionally one object the room shows. Shot types: {', '.join(SHOT_TYPES)}; "
            f"paces: {', '.join(PACES)}. Say \"order\": \"person\" when the user gave the order of the shots "
            "(list them in that order), \"free\" otherwise. List rooms or objects the user ruled out in "
            "\"excluded\" and anything you could not follow in \"warnings\". If the request names nothing "
            'the building has, answer {"error": "<why, naming what the building has>"}. Otherwise answer JSON '
            f"matching this schema: {json.dumps(SHOT_LIST_SCHEMA)}"
        )

        def validate(data):
            if isinstance(data.get("error"), str) and not data.get("shots"):
                raise AcdcInputError(f"prompt: the director cannot film this request: {data['error']}")
            shot_list = validate_shot_list(data, rooms)
            if n > 0 and len(shot_list.shots) != n:
                raise ValueError(f"expected {n} shots, got {len(shot_list.shots)}")
            if len(shot_list.shots) > max_shots:
                raise ValueError(f"at most {max_shots} shots, got {len(shot_list.shots)}")
            for shot in shot_list.shots:
                room = environment.room(shot.room)
                shot.description = describe(shot.shot_type, shot.subjects[0], room.objects if room else [])
            return shot_list

        messages = [{"role": "system", "content": SYSTEM}, {"role": "user", "content": ask}]
        return self.client.ask_json(messages, validate, "shot list")

    def choose_and_order(self, shot_list, candidates, environment=None):
        descriptions = shot_list.shots
        if any(c.image is None for cands in candidates for c in cands):
            # Without images the model cannot choose; fall back honestly.
            return OfflineDirectorModel().choose_and_order(shot_list, candidates, environment)
        content = [{"type": "text", "text": "Candidate frames for each waypoint description follow."}]
        for k, (d, cands) in enumerate(zip(descriptions, candidates)):
            content.append({"type": "text", "text": f"Waypoint {k}: {d.description}"})
            for i, c in enumerate(cands):
                content.append({"type": "text", "text": f"waypoint {k}, candidate {i}:"})
                content.append({"type": "image_url", "image_url": {"url": image_data_url(c.image)}})
        content.append({
            "type": "text",
            "text": "For each waypoint choose the candidate that best shows its description, and order the "
            "waypoints in the flow the user intends. Answer "
            '{"choices": [candidate index per waypoint], "order": [waypoint indices in visiting order]}.',
        })
        n = len(descriptions)
        if shot_list.order == "person":
            content.append({"type": "text", "text": "The user gave the order: keep order = "
                            f"{list(range(n))}."})

        def validate(data):
            choices, order = data["choices"], data["order"]
            if len(choices) != n or not all(isinstance(c, int) and 0 <= c < len(candidates[k]) for k, c in enumerate(choices)):
                raise ValueError(f'"choices" must hold {n} candidate indices')
            if not isinstance(order, list) or sorted(order) != list(range(n)):
                raise ValueError(f'"order" must be a permutation of 0..{n - 1}')
            if shot_list.order == "person" and list(order) != list(range(n)):
                raise ValueError("the user's order must be kept")
            return list(choices), list(order)

        messages = [{"role": "system", "content": SYSTEM}, {"role": "user", "content": content}]
        return self.client.ask_json(messages, validate, "frame choice and order")
