"""Training of the LiT projection heads on (render, caption) pairs.

1. For every training scene (kind, seed < HELD_OUT_SEED_START): sample free
   camera poses, render colour and label images, compose the true captions
   of each view from ground truth, and run the frozen image tower once
   (also on the mirrored image, with mirrored captions).  Per-scene results
   are cached on disk, keyed by scene content, view settings and tower.
2. Train both heads with a symmetric multi-positive InfoNCE loss on the
   cached features: in a batch of (image, caption) pairs, every caption that
   is true of an image counts as its positive ("the kitchen" is true of every
   kitchen view), not only the one sampled with it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.perception.captions import (
    CAPTION_KINDS,
    FrameFacts,
    VisibleObject,
    caption_set,
    frame_facts,
    instance_infos,
)
from acdc_drake.perception.config import EncoderTrainingConfig
from acdc_drake.perception.lit import (
    HEADS_FILE,
    TEXT_DIM,
    EfficientNetLiteTower,
    MiniLmTower,
    load_heads,
    make_heads,
    resolve_tower_dtype,
    save_heads,
    write_json,
)
from acdc_drake.core.paths import cache_dir

# Probability of sampling each kind of caption for an image in a batch.
KIND_WEIGHTS = {"room": 0.35, "object": 0.35, "attribute": 0.2, "pair": 0.1}
TOWER_HEIGHT, TOWER_WIDTH = 224, 288


@dataclass
class TrainingSet:
    features: np.ndarray  # (N, D) float32 image-tower features
    captions: list[list[tuple[str, str]]]  # per image: (text, kind)
    scene_ids: list[str]  # "kind:seed" per image
    view_ids: np.ndarray  # per image: one id per rendered view (an image and its mirror share it)


def _log(msg: str) -> None:
    print(f"[train-encoder] {msg}", flush=True)


def validate_training_config(cfg: EncoderTrainingConfig) -> None:
    from acdc_drake.scene import HELD_OUT_SEED_START, SCENE_KINDS

    for kind in cfg.scene_kinds:
        if kind not in SCENE_KINDS:
            raise AcdcInputError(f"scene_kinds: unknown scene {kind!r}; choose from {', '.join(SCENE_KINDS)}")
    bad = [s for s in cfg.scene_seeds if s >= HELD_OUT_SEED_START]
    if bad:
        raise AcdcInputError(
            f"scene_seeds: {bad} are held-out seeds (>= {HELD_OUT_SEED_START}) reserved for evaluation; "
            "train on smaller seeds"
        )
    if not cfg.scene_seeds or not cfg.scene_kinds:
        raise AcdcInputError("scene_kinds and scene_seeds must each name at least one entry")
    if cfg.views_per_scene < 1 or cfg.epochs < 1 or cfg.batch_size < 2:
        raise AcdcInputError("views_per_scene and epochs must be >= 1 and batch_size >= 2")
    if not 0.0 <= cfg.validation_fraction < 0.5:
        raise AcdcInputError("validation_fraction must lie in [0, 0.5)")


def _scene_views(kind: str, seed: int, cfg: EncoderTrainingConfig, tower: EfficientNetLiteTower, tower_id: str):
    """(features, frame facts) of one scene's views, cached on disk; the
    facts (not the captions) are cached so that caption templates can
    change without re-rendering."""
    from acdc_drake.scene import load_scene

    try:
        scene = load_scene(kind, seed)
    except AcdcInputError:
        raise
    except Exception as exc:  # noqa: BLE001 - a variation the generator cannot build
        _log(f"{kind} seed {seed}: skipped, the generator failed ({exc})")
        return None
    view_keys = {
        k: getattr(cfg, k)
        for k in (
            "views_per_scene",
            "render_width",
            "render_height",
            "height_min_m",
            "height_max_m",
            "min_clearance_m",
            "pitch_std_deg",
            "mirror_augment",
        )
    }
    key = hashlib.sha256(json.dumps([scene.content_hash(), view_keys, tower_id, 3], sort_keys=True).encode())
    path = cache_dir() / "encoder_training" / f"{kind}_{seed}_{key.hexdigest()[:16]}.npz"

    def cached():
        try:
            with np.load(path, allow_pickle=False) as data:
                return data["features"], [_facts_from_json(f) for f in json.loads(str(data["facts"]))]
        except Exception:
            return None  # absent or unreadable: render again

    from acdc_drake.core.outputs import loaded_or_computed, write_atomically

    # One process renders a scene's views; another wanting them waits and reads them.
    return loaded_or_computed(path, cached,
                              lambda: _render_scene_views(scene, kind, seed, cfg, tower, path, write_atomically))


def _render_scene_views(scene, kind: str, seed: int, cfg: EncoderTrainingConfig, tower, path, write_atomically):
    from acdc_drake.perception.views import render_views, sample_view_poses
    from acdc_drake.scene.traversability import load_or_compute_traversability

    t0 = time.time()
    tmap = load_or_compute_traversability(scene)
    rng = np.random.default_rng([cfg.seed, seed, hash_kind(kind)])
    poses = sample_view_poses(
        scene,
        tmap,
        cfg.views_per_scene,
        rng,
        cfg.height_min_m,
        cfg.height_max_m,
        cfg.min_clearance_m,
        cfg.pitch_std_deg,
        balance_rooms=True,
    )
    colors, labels, renderer = render_views(scene, poses, cfg.render_width, cfg.render_height)
    t1 = time.time()
    infos = instance_infos(scene, renderer.instances)
    facts = [frame_facts(lab, infos, p.room_type, scene.style) for lab, p in zip(labels, poses)]
    features = [tower.features(colors)]
    if cfg.mirror_augment:
        features.append(tower.features([np.ascontiguousarray(c[:, ::-1]) for c in colors]))
        facts += [f.mirrored() for f in facts]
    features = np.concatenate(features).astype(np.float32)
    _log(f"{kind} seed {seed}: {len(colors)} views rendered in {t1 - t0:.0f} s, features in {time.time() - t1:.0f} s")
    write_atomically(path, lambda tmp: np.savez(tmp, features=features.astype(np.float16),
                                                facts=json.dumps([dataclasses.asdict(f) for f in facts])),
                     suffix=".npz")
    return features.astype(np.float16), facts


def _facts_from_json(d: dict) -> FrameFacts:
    return FrameFacts(d["room_type"], [VisibleObject(**o) for o in d["objects"]], list(d["style"]))


def hash_kind(kind: str) -> int:
    return int(hashlib.sha256(kind.encode()).hexdigest()[:8], 16)


def build_training_set(cfg: EncoderTrainingConfig, tower: EfficientNetLiteTower, tower_id: str) -> TrainingSet:
    feats, caps, ids, views = [], [], [], []
    for kind in cfg.scene_kinds:
        for seed in cfg.scene_seeds:
            got = _scene_views(kind, seed, cfg, tower, tower_id)
            if got is None:
                continue
            f, facts = got
            c = [caption_set(x) for x in facts]
            feats.append(np.asarray(f, dtype=np.float32))
            caps += c
            ids += [f"{kind}:{seed}"] * len(c)
            first = sum(len(v) for v in views)
            views.append(first + np.arange(len(c)) % cfg.views_per_scene)
    if not feats:
        raise AcdcInputError("no training scene could be generated; check scene_kinds and scene_seeds")
    return TrainingSet(np.concatenate(feats), caps, ids, np.concatenate(views))


class CaptionIndex:
    """Unique captions, and for each image which of them are true."""

    def __init__(self, caption_sets: list[list[tuple[str, str]]]):
        self.texts: list[str] = []
        index: dict[str, int] = {}
        self.image_captions: list[dict[str, np.ndarray]] = []  # per image: kind -> caption ids
        for cs in caption_sets:
            per_kind: dict[str, list[int]] = {}
            for text, kind in cs:
                if text not in index:
                    index[text] = len(self.texts)
                    self.texts.append(text)
                per_kind.setdefault(kind, []).append(index[text])
            self.image_captions.append({k: np.array(v) for k, v in per_kind.items()})
        self.index = index
        self.truth = np.zeros((len(caption_sets), len(self.texts)), dtype=bool)
        for i, per_kind in enumerate(self.image_captions):
            for ids in per_kind.values():
                self.truth[i, ids] = True

    def sample(self, images: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One caption id per image, kind drawn by KIND_WEIGHTS among the
        kinds the image has."""
        out = np.empty(len(images), dtype=np.int64)
        for n, i in enumerate(images):
            per_kind = self.image_captions[i]
            kinds = [k for k in CAPTION_KINDS if k in per_kind]
            w = np.array([KIND_WEIGHTS[k] for k in kinds])
            k = kinds[rng.choice(len(kinds), p=w / w.sum())]
            ids = per_kind[k]
            out[n] = ids[rng.integers(0, len(ids))]
        return out


def multi_positive_infonce(image_emb, text_emb, positives, log_inv_temperature):
    """Symmetric InfoNCE where `positives[i, j]` marks every true
    (image i, text j) pair of the batch; targets spread evenly over them."""
    import torch

    logits = log_inv_temperature.exp().clamp(max=100.0) * image_emb @ text_emb.T
    p = positives.float()
    i2t = -(p / p.sum(1, keepdim=True) * torch.log_softmax(logits, dim=1)).sum(1).mean()
    t2i = -(p / p.sum(0, keepdim=True) * torch.log_softmax(logits, dim=0)).sum(0).mean()
    return 0.5 * (i2t + t2i)


def _recall_at_3(image_emb: np.ndarray, text_emb: np.ndarray, truth: np.ndarray) -> float:
    """Mean over texts of: one of the 3 most similar images is a true one."""
    if len(text_emb) == 0:
        return float("nan")
    sims = text_emb @ image_emb.T
    top = np.argsort(-sims, axis=1)[:, :3]
    return float(np.mean([truth[top[j], j].any() for j in range(len(text_emb))]))


def evaluate_heads(heads, features, text_features, index: CaptionIndex, images: np.ndarray) -> dict:
    """Recall@3 of room-only and one-object captions over `images`."""
    import torch

    with torch.inference_mode():
        img = heads.image(torch.from_numpy(features[images])).numpy()
        txt = heads.text(torch.from_numpy(text_features)).numpy()
    truth = index.truth[images]
    out = {}
    for kind in ("room", "object"):
        ids = sorted({int(c) for i in images for c in index.image_captions[i].get(kind, [])})
        # Only captions of the simplest forms ("the kitchen", "a sofa").
        ids = [c for c in ids if index.texts[c].startswith("the ") or kind == "object" and index.texts[c].startswith("a")]
        ids = [c for c in ids if truth[:, c].any()]
        out[f"recall_at_3_{kind}_captions"] = _recall_at_3(img, txt[ids], truth[:, ids])
        out[f"{kind}_captions_evaluated"] = len(ids)
    return out


def train_heads(cfg: EncoderTrainingConfig, out_dir: Path, tower_dtype: str = "bfloat16", num_threads: int = 2) -> dict:
    """Build the data, train the heads, write heads + config + metrics into
    `out_dir`; returns the metrics."""
    import torch

    validate_training_config(cfg)
    tower_dtype = resolve_tower_dtype(tower_dtype)
    if num_threads > 0:
        torch.set_num_threads(num_threads)
    t_start = time.time()
    tower = EfficientNetLiteTower(TOWER_HEIGHT, TOWER_WIDTH, tower_dtype, batch_size=32)
    tower_id = f"efficientnet-lite0:{TOWER_HEIGHT}x{TOWER_WIDTH}:{tower_dtype}"
    data = build_training_set(cfg, tower, tower_id)
    t_data = time.time() - t_start
    index = CaptionIndex(data.captions)
    _log(f"{len(data.features)} images, {len(index.texts)} distinct captions; data in {t_data:.0f} s")
    text_features = MiniLmTower().features(index.texts)

    rng = np.random.default_rng(cfg.seed)
    torch.manual_seed(cfg.seed)
    # Split by rendered view, so that no mirror of a validation image is trained on.
    unique_views = np.unique(data.view_ids)
    n_val = int(round(cfg.validation_fraction * len(unique_views)))
    val_views = rng.permutation(unique_views)[:n_val]
    is_val = np.isin(data.view_ids, val_views)
    val, train = np.nonzero(is_val)[0], np.nonzero(~is_val)[0]

    heads = make_heads(data.features.shape[1], TEXT_DIM, cfg.hidden_dim, cfg.embed_dim, cfg.initial_temperature)
    # Standardise inputs with training statistics (stored in the heads).
    f_train = data.features[train]
    heads.image.mean.copy_(torch.from_numpy(f_train.mean(0)))
    heads.image.inv_std.copy_(torch.from_numpy(1.0 / (f_train.std(0) + 1e-3)))
    used_text = text_features[np.unique(np.nonzero(index.truth[train])[1])]
    heads.text.mean.copy_(torch.from_numpy(used_text.mean(0)))
    heads.text.inv_std.copy_(torch.from_numpy(1.0 / (used_text.std(0) + 1e-3)))

    features_t = torch.from_numpy(data.features)
    text_t = torch.from_numpy(text_features)
    truth_t = torch.from_numpy(index.truth)
    params = [p for p in heads.parameters() if p.requires_grad]
    opt = torch.optim.AdamW(params, lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    steps_per_epoch = max(1, len(train) // cfg.batch_size)
    total = cfg.epochs * steps_per_epoch
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=cfg.learning_rate, total_steps=total, pct_start=0.1)
    dropout = torch.nn.Dropout(0.1)
    history = []
    heads.train()
    for epoch in range(cfg.epochs):
        perm = train[rng.permutation(len(train))]
        losses = []
        for s in range(steps_per_epoch):
            batch = perm[s * cfg.batch_size : (s + 1) * cfg.batch_size]
            caps = index.sample(batch, rng)
            positives = truth_t[torch.from_numpy(batch)][:, torch.from_numpy(caps)]
            img = heads.image(dropout(features_t[batch]))
            txt = heads.text(text_t[caps])
            loss = multi_positive_infonce(img, txt, positives, heads.log_inv_temperature)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            losses.append(float(loss.detach()))
        history.append(float(np.mean(losses)))
        if epoch % 10 == 0 or epoch == cfg.epochs - 1:
            _log(f"epoch {epoch + 1}/{cfg.epochs} loss {history[-1]:.3f}")
    heads.eval()

    out_dir = Path(out_dir)
    meta = {
        "format": 1,
        "image_dim": int(data.features.shape[1]),
        "text_dim": TEXT_DIM,
        "hidden_dim": cfg.hidden_dim,
        "embed_dim": cfg.embed_dim,
        "image_height": TOWER_HEIGHT,
        "image_width": TOWER_WIDTH,
        "image_tower": "efficientnet-lite0 (ImageNet, frozen); pooled mean, max, left/centre/right thirds",
        "text_tower": "all-MiniLM-L6-v2 (frozen, normalised)",
        "tower_dtype": tower_dtype,
    }
    path = save_heads(heads, out_dir / HEADS_FILE, meta)
    # Metrics of the saved (float16) heads, as they will be used.
    saved, _ = load_heads(path)
    metrics = {
        "train_images": int(len(train)),
        "validation_images": int(len(val)),
        "distinct_captions": len(index.texts),
        "training_scenes": sorted(set(data.scene_ids)),
        "final_train_loss": history[-1],
        "loss_per_epoch": history,
        "temperature": float(1.0 / math.exp(float(saved.log_inv_temperature.detach()))),
        "data_seconds": round(t_data, 1),
        "total_seconds": round(time.time() - t_start, 1),
        "heads_bytes": path.stat().st_size,
    }
    metrics.update({f"train_{k}": v for k, v in evaluate_heads(saved, data.features, text_features, index, train[:2000]).items()})
    if len(val):
        metrics.update({f"validation_{k}": v for k, v in evaluate_heads(saved, data.features, text_features, index, val).items()})
    write_json(out_dir / "training_config.json", dataclasses.asdict(cfg) | {"tower_dtype": tower_dtype})
    write_json(out_dir / "metrics.json", metrics)
    _log(f"wrote {path} ({metrics['heads_bytes'] / 1e6:.1f} MB) in {metrics['total_seconds']:.0f} s")
    return metrics
