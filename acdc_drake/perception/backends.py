"""The encoder backends: `make_encoder` picks one, and the optional online
ones, OpenCLIP and Hugging Face CLIP/SigLIP, are defined here.

Both download their weights on first use (users with internet); the
offline default is `acdc_drake.perception.lit.LitEncoder`.  Images are
resized and normalised here with OpenCV/numpy, so that neither backend
needs torchvision's transforms at inference time.
"""

from __future__ import annotations

import hashlib
import os
from typing import Sequence

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.perception.config import PerceptionConfig
from acdc_drake.perception.encoder import (
    BACKENDS,
    ImageTextEncoder,
    check_images,
    check_texts,
    normalize_rows,
    set_torch_threads,
)

CLIP_MEAN = (0.48145466, 0.4578275, 0.40821073)
CLIP_STD = (0.26862954, 0.26130258, 0.27577711)


def preprocess_square(images: Sequence[np.ndarray], size: int, mean, std) -> np.ndarray:
    """(N, 3, size, size) float32: resize the shorter side to `size`, centre
    crop, normalise (CLIP's standard preprocessing)."""
    import cv2

    out = np.empty((len(images), size, size, 3), dtype=np.float32)
    for i, im in enumerate(images):
        h, w = im.shape[:2]
        s = size / min(h, w)
        nh, nw = max(size, round(h * s)), max(size, round(w * s))
        interp = cv2.INTER_AREA if s < 1 else cv2.INTER_CUBIC
        r = cv2.resize(im, (nw, nh), interpolation=interp)
        y0, x0 = (nh - size) // 2, (nw - size) // 2
        out[i] = r[y0 : y0 + size, x0 : x0 + size].astype(np.float32) / 255.0
    out = (out - np.asarray(mean, np.float32)) / np.asarray(std, np.float32)
    return out.transpose(0, 3, 1, 2)


def _weights_digest(model) -> str:
    """A cheap fingerprint of a torch model's weights (for cache keys)."""
    h = hashlib.sha256()
    for name, p in sorted(model.state_dict().items()):
        h.update(name.encode())
        flat = p.detach().reshape(-1)
        h.update(flat[: min(64, flat.numel())].float().numpy().tobytes())
    return h.hexdigest()[:16]


class _TorchDualEncoder:
    """A torch model with an image and a text tower; a subclass says how
    its image tower is called."""

    def __init__(self, model, tokenizer, image_size: int, mean, std, name: str, batch_size: int = 32):
        self._model = model.eval()
        self._tokenizer = tokenizer
        self.image_size, self.mean, self.std = int(image_size), tuple(mean), tuple(std)
        self.name = name
        self.batch_size = batch_size

    def identity(self) -> str:
        return self._id

    def _encode_images(self, x):
        """Features of a normalised (N, 3, S, S) torch image batch."""
        raise NotImplementedError

    def embed_images(self, images) -> np.ndarray:
        import torch

        images = check_images(images)
        out = []
        with torch.inference_mode():
            for s in range(0, len(images), self.batch_size):
                x = torch.from_numpy(preprocess_square(images[s : s + self.batch_size], self.image_size, self.mean, self.std))
                out.append(self._encode_images(x).float().numpy())
        return normalize_rows(np.concatenate(out))


class OpenClipEncoder(_TorchDualEncoder):
    """Any OpenCLIP model (`open_clip.create_model_and_transforms(name,
    pretrained=tag)`)."""

    def __init__(self, model, tokenizer, image_size: int, mean, std, name: str, batch_size: int = 32):
        super().__init__(model, tokenizer, image_size, mean, std, name, batch_size)
        self.dim = int(self._embed_text_tokens(self._tokenizer(["a"])).shape[1])
        self._id = f"open_clip:{name}:{_weights_digest(self._model)}:{self.image_size}"

    @staticmethod
    def from_config(config: PerceptionConfig) -> "OpenClipEncoder":
        try:
            import open_clip
        except Exception as exc:  # noqa: BLE001 - import errors of optional deps vary
            raise AcdcInputError(
                f"perception.encoder 'open_clip' needs the open_clip_torch package with a torchvision that "
                f"matches torch ({exc}); install both or use encoder 'lit'"
            )
        set_torch_threads(config.num_threads)
        try:
            model, _, _ = open_clip.create_model_and_transforms(
                config.open_clip_model, pretrained=config.open_clip_pretrained or None
            )
        except Exception as exc:  # noqa: BLE001
            raise AcdcInputError(
                f"perception.open_clip_model/open_clip_pretrained: could not load {config.open_clip_model!r} "
                f"with {config.open_clip_pretrained!r} ({exc}); see open_clip.list_pretrained()"
            )
        tokenizer = open_clip.get_tokenizer(config.open_clip_model)
        size = model.visual.image_size
        size = size[0] if isinstance(size, (tuple, list)) else size
        mean = getattr(model.visual, "image_mean", None) or CLIP_MEAN
        std = getattr(model.visual, "image_std", None) or CLIP_STD
        name = f"{config.open_clip_model}/{config.open_clip_pretrained}"
        return OpenClipEncoder(model, tokenizer, size, mean, std, name, config.batch_size)

    def _embed_text_tokens(self, tokens) -> np.ndarray:
        import torch

        with torch.inference_mode():
            return normalize_rows(self._model.encode_text(tokens).float().numpy())

    def _encode_images(self, x):
        return self._model.encode_image(x)

    def embed_texts(self, texts) -> np.ndarray:
        texts = check_texts(texts)
        return self._embed_text_tokens(self._tokenizer(texts))


class HfClipEncoder(_TorchDualEncoder):
    """A Hugging Face `CLIPModel` or `SiglipModel` with its tokenizer."""

    def __init__(self, model, tokenizer, image_size: int, mean, std, name: str, batch_size: int = 32):
        super().__init__(model, tokenizer, image_size, mean, std, name, batch_size)
        # SigLIP was trained on texts padded to a fixed length.
        self._is_siglip = "siglip" in type(model).__name__.lower()
        self.dim = int(self.embed_texts(["a"]).shape[1])
        self._id = f"hf:{type(model).__name__}:{name}:{_weights_digest(self._model)}:{self.image_size}"

    @staticmethod
    def from_config(config: PerceptionConfig) -> "HfClipEncoder":
        try:
            from transformers import AutoImageProcessor, AutoModel, AutoTokenizer
        except Exception as exc:  # noqa: BLE001
            raise AcdcInputError(f"perception.encoder 'hf' needs the transformers package ({exc})")
        set_torch_threads(config.num_threads)
        try:
            model = AutoModel.from_pretrained(config.hf_model)
            tokenizer = AutoTokenizer.from_pretrained(config.hf_model)
        except Exception as exc:  # noqa: BLE001
            raise AcdcInputError(
                f"perception.hf_model: could not load {config.hf_model!r} ({exc}); give a CLIP/SigLIP model id "
                "(needs internet once) or a local checkpoint directory"
            )
        if not hasattr(model, "get_image_features") or not hasattr(model, "get_text_features"):
            raise AcdcInputError(f"perception.hf_model: {config.hf_model!r} is not a CLIP/SigLIP-style dual encoder")
        mean, std = CLIP_MEAN, CLIP_STD
        try:
            proc = AutoImageProcessor.from_pretrained(config.hf_model)
            mean, std = proc.image_mean, proc.image_std
        except Exception:  # noqa: BLE001 - fall back to CLIP's statistics
            pass
        size = model.config.vision_config.image_size
        return HfClipEncoder(model, tokenizer, size, mean, std, config.hf_model, config.batch_size)

    @staticmethod
    def _as_tensor(output):
        # transformers 5 returns model outputs whose pooler_output is the
        # projected embedding; older releases return the tensor itself.
        return output if hasattr(output, "shape") else output.pooler_output

    def _encode_images(self, x):
        return self._as_tensor(self._model.get_image_features(pixel_values=x))

    def embed_texts(self, texts) -> np.ndarray:
        import torch

        texts = check_texts(texts)
        max_len = getattr(self._model.config.text_config, "max_position_embeddings", 64)
        padding = "max_length" if self._is_siglip else True
        tokens = self._tokenizer(texts, padding=padding, truncation=True, max_length=max_len, return_tensors="pt")
        kwargs = {"input_ids": tokens["input_ids"]}
        if "attention_mask" in tokens and not self._is_siglip:
            kwargs["attention_mask"] = tokens["attention_mask"]
        with torch.inference_mode():
            return normalize_rows(self._as_tensor(self._model.get_text_features(**kwargs)).float().numpy())


def make_encoder(config: PerceptionConfig | None = None) -> ImageTextEncoder:
    """The backend that `config.encoder` names."""
    config = config or PerceptionConfig()
    if config.encoder == "lit":
        # Both towers ship on disk; never let a library ask a model hub.
        os.environ.setdefault("HF_HUB_OFFLINE", "1")
        from acdc_drake.perception.lit import LitEncoder

        return LitEncoder.from_config(config)
    if config.encoder == "open_clip":
        from acdc_drake.perception.backends import OpenClipEncoder

        return OpenClipEncoder.from_config(config)
    if config.encoder == "hf":
        from acdc_drake.perception.backends import HfClipEncoder

        return HfClipEncoder.from_config(config)
    raise AcdcInputError(f"perception.encoder: unknown backend {config.encoder!r}; choose one of {', '.join(BACKENDS)}")
