from dataclasses import dataclass


@dataclass
class DirectorConfig:
    """Language-model director: environment summary, waypoint descriptions,
    frame choice and ordering (paper Sec. III-A)."""

    # "offline": a rule-based director over a fixed vocabulary of rooms and
    # objects, scored against the scan with the image-text encoder (works on
    # these machines).  "chat": an OpenAI-compatible chat API with images
    # (Gemini's OpenAI endpoint, OpenAI, Ollama, vLLM, llama.cpp server).
    backend: str = "offline"
    # Number of waypoint descriptions to write; 0 lets the director choose
    # (one per subject the prompt names, or one per room for a tour).
    num_waypoints: int = 0
    # Most waypoints a tour gets when num_waypoints is 0.
    max_waypoints: int = 10
    # A follow-up turn: instead of writing a shot list from the prompt, take
    # the shot list of an earlier run (`follow_up_plan`, its plan.json) and
    # change it as `follow_up` says ("slower, and skip the washroom").
    # `acdc run --follow_up TEXT --from DIR` sets both.
    follow_up: str = ""
    follow_up_plan: str = ""
    # A room counts as seen when at least this many scan frames show it.
    min_room_frames: int = 3
    # Where the footage cuts across an excluded room (execution.
    # cut_excluded_rooms): inside it and this far around it, since from its
    # doorway the camera still sees it.  Half a metre covers a doorway's
    # depth and the map's doorway cells, whose place a voxel may misjudge.
    cut_margin_m: float = 0.5
    # Chat backend: base URL (…/v1), model and API key; empty values fall
    # back to ACDC_LLM_BASE_URL, ACDC_LLM_MODEL, ACDC_LLM_API_KEY.
    chat_base_url: str = ""
    chat_model: str = ""
    chat_api_key: str = ""
    chat_timeout_s: float = 60.0
    chat_max_retries: int = 2
