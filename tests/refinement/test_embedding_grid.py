"""Spatially resolved (grid-pooled) reference-view embedding."""

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError


def test_pool_grids_unit_norm_and_mean_cell_cosine():
    torch = pytest.importorskip("torch")
    from acdc_drake.refinement.embedding import pool_grids

    g = torch.Generator().manual_seed(0)
    a = torch.rand(1, 16, 7, 7, generator=g)
    b = torch.rand(1, 16, 7, 7, generator=g)
    ea, eb = pool_grids(a, (1, 2)), pool_grids(b, (1, 2))
    assert ea.shape == (1, 16 * 5)
    assert float(ea.norm()) == pytest.approx(1.0, abs=1e-6)

    def cell_cos(x, y, k):
        cx = torch.nn.functional.adaptive_avg_pool2d(x, k).flatten(2)[0]
        cy = torch.nn.functional.adaptive_avg_pool2d(y, k).flatten(2)[0]
        return float(torch.nn.functional.cosine_similarity(cx, cy, dim=0).mean())

    expected = 0.5 * (cell_cos(a, b, 1) + cell_cos(a, b, 2))
    assert float(ea[0] @ eb[0]) == pytest.approx(expected, abs=1e-6)


def test_grid_one_is_the_global_pool():
    torch = pytest.importorskip("torch")
    from acdc_drake.refinement.embedding import pool_grids

    fmap = torch.rand(2, 8, 7, 7, generator=torch.Generator().manual_seed(1))
    glob = torch.nn.functional.normalize(fmap.mean(dim=(2, 3)), dim=1)
    assert torch.allclose(pool_grids(fmap, (1,)), glob, atol=1e-6)


@pytest.mark.parametrize("grids", [[], [0], [8], [2, 2]])
def test_bad_grids_are_input_errors(grids):
    from acdc_drake.refinement.embedding import check_grids

    with pytest.raises(AcdcInputError, match="reference_embedding_grids"):
        check_grids(grids)


@pytest.fixture(scope="module")
def embedder():
    pytest.importorskip("efficientnet_lite_pytorch")
    from acdc_drake.refinement.embedding import EfficientNetImageEmbedder

    return EfficientNetImageEmbedder(num_threads=1, grids=(1, 2, 4))


def test_grid_embedding_sees_where_things_are(embedder):
    # A bright block on the left vs the same block on the right: the global
    # pool hardly tells them apart (same content), the grid does.
    img = np.full((240, 320, 3), 60, np.uint8)
    left, right = img.copy(), img.copy()
    left[60:180, 20:140] = (230, 200, 40)
    right[60:180, 180:300] = (230, 200, 40)
    grid = embedder.embed_images([left, right, left])
    glob = embedder.embed_with([left, right], (1,), embedder.stages)
    assert grid.shape == (3, 1280 * 21) and embedder.dim == 1280 * 21
    assert np.allclose(np.linalg.norm(grid, axis=1), 1.0, atol=1e-5)
    assert grid[0] @ grid[2] == pytest.approx(1.0, abs=1e-5)
    assert grid[0] @ grid[1] < glob[0] @ glob[1] - 0.05
    assert "grid1+2+4" in embedder.identity() and "4x4" in embedder.describe()


def test_config_default_grids_are_valid():
    from acdc_drake.refinement.config import OracleConfig
    from acdc_drake.refinement.embedding import check_grids

    assert check_grids(OracleConfig().reference_embedding_grids) == (1, 2, 4)


@pytest.mark.parametrize("stages", [[], ["stage0"], ["head", "head"], ["conv"]])
def test_bad_stages_are_input_errors(stages):
    from acdc_drake.refinement.embedding import check_stages

    with pytest.raises(AcdcInputError, match="reference_embedding_stages"):
        check_stages(stages)


def test_config_default_stages_are_valid():
    from acdc_drake.refinement.config import OracleConfig
    from acdc_drake.refinement.embedding import check_stages

    assert set(check_stages(OracleConfig().reference_embedding_stages)) == set(OracleConfig().reference_embedding_stages)


def test_multi_stage_embedding_is_the_mean_of_per_stage_cosines(embedder):
    rng = np.random.default_rng(3)
    a = rng.integers(0, 255, (240, 320, 3), dtype=np.uint8)
    b = np.ascontiguousarray(a[:, ::-1])  # mirrored: same content, other places
    both = embedder.embed_with([a, b], (1, 2), ("stage2", "stage5", "head"))
    dims = {"stage2": 24, "stage5": 112, "head": 1280}
    assert both.shape == (2, sum(dims.values()) * 5)
    assert np.allclose(np.linalg.norm(both, axis=1), 1.0, atol=1e-5)
    per_stage = [embedder.embed_with([a, b], (1, 2), (s,)) for s in dims]
    expected = np.mean([e[0] @ e[1] for e in per_stage])
    assert float(both[0] @ both[1]) == pytest.approx(expected, abs=1e-5)
    # The head computed on the way through the stages is the network's own
    # last feature map (the head-only path calls extract_features).
    head_only = embedder.embed_with([a], (1, 2), ("head",))[0]
    assert head_only @ embedder.embed_with([a], (1, 2), ("stage1", "head"))[0, -1280 * 5:] * np.sqrt(2) == pytest.approx(1.0, abs=1e-5)
    # Stages are kept in network order whatever order they are named in.
    assert np.allclose(embedder.embed_with([a], (1,), ("head", "stage2")), embedder.embed_with([a], (1,), ("stage2", "head")))
