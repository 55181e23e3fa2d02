"""Benchmark of pose refinement.  With no flags it runs all three parts
and writes analysis/bench_refinement.json.

Part 1 (`--parts 1`): the paper's robustness study on our scenes.  For each
target pose T* in the cottage's living room (`--targets`: "open", far from
the room centre looking at it, and "overview", the room's levelled corner
pose), 7 initial poses within 1 m of it with arbitrary yaw are refined with
the reference-view oracle (cosine similarity of image embeddings to the
target view), over 3 refinement seeds, by the refinement defaults ("ours")
and by the paper's Algorithm 1 ("algorithm1": 64 candidates uniform in a
fixed 1 m / +-30 deg trust region, a Thompson duel per iteration, all
iterations) on the same starts and views.  Every run is a record in
`part1.runs` (final cosine, iteration of first cos >= 0.95, final position /
yaw error, comparisons made and why the loop stopped, wall time);
`part1.study[T*][arm]` summarises 21 runs with the targets: all reach cos
0.95, median iterations to 0.95 <= 35, median final error <= 0.2 m and <= 10
deg.  Writes a PNG per T* with the seed-0 curves and before/after
thumbnails.  `--landscape` adds a similarity probe around T* (cosine vs yaw
and on a position grid, for the study's embedding and baselines);
`--endgame-probe` scores all candidates of the late iterations.

Part 2 (`--parts 2`): our numpy preference GP against BoTorch's PairwiseGP
(PairwiseLogitLikelihood), with the same trust-region candidates and the
same incumbent-vs-Thompson-sample duel, on a 4-D pose utility and on
Hartmann-6 with logistic comparison noise calibrated to 20% wrong answers
near the optimum; regret per comparison, per-iteration overhead at fixed
hyperparameters, evidence-fit time, and overhead against the number of
comparisons.

Part 3 (`--parts 3`, bench_refinement_shots.py): the refined waypoints of
the three scenes' default scenarios: establishing shots' heights, the share
of the room's floor in view before and after (ground truth, evaluation
only), seconds per waypoint.

    OMP_NUM_THREADS=1 python analysis/bench_refinement.py
    python analysis/bench_refinement.py --parts 1 --targets open --refine-seeds 1 --out /tmp/quick.json
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import gc
import json
import os
import sys
import time
from pathlib import Path


def _set_threads(n: int) -> None:
    # Before numpy/torch load: the GP matrices are small, and threads only
    # contend on the shared 2-core machine.
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(n)


if __name__ == "__main__":
    _pre = argparse.ArgumentParser(add_help=False)
    _pre.add_argument("--threads", type=int, default=1)
    _set_threads(_pre.parse_known_args()[0].threads)

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.refinement.config import OracleConfig  # noqa: E402
from acdc_drake.refinement.dts import choose_challenger, dueling_thompson_refine  # noqa: E402
from acdc_drake.refinement.gp import KernelParams, PreferenceGP, ProductKernel  # noqa: E402
from acdc_drake.refinement.spaces import EuclideanSpace, YawPoseSpace, wrap_angle  # noqa: E402
from acdc_drake.refinement.trust_region import TrustRegionSampler  # noqa: E402

FIGURES = REPO / "analysis" / "figures" / "refinement"


@contextlib.contextmanager
def no_gc_pauses():
    """Timed sections run with the cyclic garbage collector off (as timeit
    does): with torch and BoTorch loaded, a collection pauses ~10 ms at
    random and would land on whichever side happened to be running."""
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


# ---------------------------------------------------------------------------
# Part 2: synthetic problems
# ---------------------------------------------------------------------------

HARTMANN_A = np.array(
    [[10, 3, 17, 3.5, 1.7, 8], [0.05, 10, 17, 0.1, 8, 14], [3, 3.5, 1.7, 10, 17, 8], [17, 8, 0.05, 10, 0.1, 14]]
)
HARTMANN_P = 1e-4 * np.array(
    [
        [1312, 1696, 5569, 124, 8283, 5886],
        [2329, 4135, 8307, 3736, 1004, 9991],
        [2348, 1451, 3522, 2883, 3047, 6650],
        [4047, 8828, 8732, 5743, 1091, 381],
    ]
)
HARTMANN_ALPHA = np.array([1.0, 1.2, 3.0, 3.2])
HARTMANN_OPT = np.array([0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573])


def hartmann6(x: np.ndarray) -> float:
    x = np.asarray(x).reshape(6)
    return float(HARTMANN_ALPHA @ np.exp(-(HARTMANN_A * (x - HARTMANN_P) ** 2).sum(axis=1)))


POSE_TARGET = np.array([2.0, 1.0, 1.3, 0.7])
POSE_DISTRACTOR = np.array([2.8, 0.4, 1.0, -2.0])


def pose_utility(p: np.ndarray) -> float:
    """A 4-D view utility: a peak at the target pose (Gaussian in position
    times a raised cosine in yaw that never drops to zero, so position is
    informative even when facing away) plus a weaker local optimum."""

    def bump(c, sigma_m):
        d2 = float(np.sum((p[:3] - c[:3]) ** 2))
        return np.exp(-d2 / (2 * sigma_m**2)) * (0.25 + 0.75 * (0.5 + 0.5 * np.cos(p[3] - c[3])))

    return float(bump(POSE_TARGET, 1.0) + 0.4 * bump(POSE_DISTRACTOR, 0.4))


def make_problem(name: str):
    if name == "pose4d":
        space = YawPoseSpace()
        sampler_kw = dict(radius=1.0, rot_radius=np.radians(30.0), lower=[-np.inf, -np.inf, 0.4], upper=[np.inf, np.inf, 2.3])
        params = KernelParams(0.4, 0.35, 4.0, 1e-6)
        f, f_opt, x_opt = pose_utility, pose_utility(POSE_TARGET), POSE_TARGET

        def initial(rng):
            u = rng.standard_normal(3)
            u /= np.linalg.norm(u)
            p = POSE_TARGET[:3] + rng.uniform(0.3, 1.0) * u
            p[2] = np.clip(p[2], 0.4, 2.3)
            return np.array([*p, rng.uniform(-np.pi, np.pi)])

        def features(X):  # BoTorch gets the same embedding our kernel uses
            X = np.atleast_2d(X)
            return np.column_stack([X[:, :3], np.cos(X[:, 3]), np.sin(X[:, 3])])

        lengthscales = [params.trans_lengthscale] * 3 + [params.rot_lengthscale] * 2
    elif name == "hartmann6":
        space = EuclideanSpace(6)
        sampler_kw = dict(radius=0.2, rot_radius=0.0, lower=np.zeros(6), upper=np.ones(6))
        params = KernelParams(0.2, 1.0, 4.0, 1e-6)
        f, f_opt, x_opt = hartmann6, hartmann6(HARTMANN_OPT), HARTMANN_OPT

        def initial(rng):
            return rng.uniform(0.0, 1.0, 6)

        def features(X):
            return np.atleast_2d(X)

        lengthscales = [params.trans_lengthscale] * 6
    else:
        raise ValueError(name)
    return dict(
        name=name, space=space, sampler_kw=sampler_kw, params=params, f=f, f_opt=f_opt,
        x_opt=x_opt, initial=initial, features=features, lengthscales=lengthscales,
    )


def calibrate_noise(problem, wrong_rate: float = 0.2, pairs: int = 4000, seed: int = 123) -> float:
    """Temperature tau of P(b beats a) = sigmoid((f(b) - f(a)) / tau) such
    that comparisons of the optimum against trust-region candidates around
    it are answered wrongly `wrong_rate` of the time."""
    rng = np.random.default_rng(seed)
    sampler = TrustRegionSampler(problem["space"], **problem["sampler_kw"])
    x_opt = problem["x_opt"]
    cands = sampler.sample(x_opt, pairs, rng)
    gaps = np.abs(np.array([problem["f"](c) for c in cands]) - problem["f"](x_opt))
    lo, hi = 1e-6, 1e3
    for _ in range(100):
        tau = np.sqrt(lo * hi)
        rate = np.mean(1.0 / (1.0 + np.exp(gaps / tau)))
        lo, hi = (tau, hi) if rate < wrong_rate else (lo, tau)
    return float(tau)


class NoisyJudge:
    """b beats a with probability sigmoid((f(b) - f(a)) / tau); seeded."""

    def __init__(self, f, tau: float, seed: int):
        self.f, self.tau = f, tau
        self.rng = np.random.default_rng([seed, 1])

    def __call__(self, a, b) -> bool:
        z = (self.f(b) - self.f(a)) / self.tau
        return bool(self.rng.uniform() < 1.0 / (1.0 + np.exp(-z)))


class BotorchDuel:
    """BoTorch PairwiseGP (logit likelihood) driven through the same loop."""

    def __init__(self, problem, params: KernelParams | None, seed: int):
        from botorch.models.likelihoods.pairwise import PairwiseLogitLikelihood

        self.problem = problem
        self.params = params
        self.likelihood = PairwiseLogitLikelihood()
        # Same standard-normal stream as ours (common random numbers): with
        # the same model both pick the same challengers until rounding
        # differences flip an argmax.
        self.draw_rng = np.random.default_rng([seed, 2])
        self.points: list[np.ndarray] = []
        self.comparisons: list[tuple[int, int]] = []
        self.model = None

    def _index(self, x) -> int:
        for k, p in enumerate(self.points):
            if np.max(np.abs(p - x)) <= 1e-9:
                return k
        self.points.append(np.array(x, dtype=float))
        return len(self.points) - 1

    def _covar(self):
        from gpytorch.kernels import RBFKernel, ScaleKernel

        import torch

        d = len(self.problem["lengthscales"])
        k = ScaleKernel(RBFKernel(ard_num_dims=d)).to(torch.float64)
        k.base_kernel.lengthscale = torch.tensor(self.problem["lengthscales"], dtype=torch.float64)
        k.outputscale = torch.tensor(self.params.outputscale, dtype=torch.float64)
        for prm in k.parameters():
            prm.requires_grad_(False)  # held fixed
        return k

    def tensors(self):
        import torch

        X = torch.tensor(self.problem["features"](np.array(self.points)), dtype=torch.float64)
        C = torch.tensor(self.comparisons, dtype=torch.long)
        return X, C

    def add_comparison(self, winner, loser) -> None:
        self.comparisons.append((self._index(winner), self._index(loser)))

    def update(self) -> None:
        from botorch.models import PairwiseGP

        X, C = self.tensors()
        if self.model is None:
            self.model = PairwiseGP(X, C, likelihood=self.likelihood, covar_module=self._covar())
        else:
            self.model.set_train_data(X, C, update_model=True)

    def choose(self, incumbent, candidates) -> int:
        import torch

        Xs = torch.tensor(self.problem["features"](np.vstack([incumbent[None], candidates])), dtype=torch.float64)
        z = torch.from_numpy(self.draw_rng.standard_normal(len(Xs)))
        with torch.no_grad():
            if self.model is None:
                mean, cov = torch.zeros(len(Xs), dtype=torch.float64), self._covar()(Xs).to_dense()
            else:
                self.model.eval()
                mvn = self.model.posterior(Xs).distribution
                mean, cov = mvn.mean, mvn.covariance_matrix
            cov = 0.5 * (cov + cov.T)
            jitter = 1e-6 * max(1e-12, float(torch.diagonal(cov).mean()))  # as ours
            L, info = torch.linalg.cholesky_ex(cov + jitter * torch.eye(len(Xs), dtype=torch.float64))
            if info != 0:
                L = torch.linalg.cholesky(cov + 1e-6 * torch.eye(len(Xs), dtype=torch.float64))
            draw = mean + L @ z
        a = draw[1:] - draw[0]
        return int(torch.argmax(a))


def run_ours(problem, seed: int, iterations: int, tau: float):
    rng = np.random.default_rng([seed, 0])
    init = problem["initial"](np.random.default_rng([seed, 9]))
    gp = PreferenceGP(ProductKernel(problem["space"], problem["params"]))
    sampler = TrustRegionSampler(problem["space"], **problem["sampler_kw"])
    trace = dueling_thompson_refine(
        init, NoisyJudge(problem["f"], tau, seed), gp, sampler, iterations, 64, rng,
        draw_rng=np.random.default_rng([seed, 2]),
    )
    regret = [problem["f_opt"] - problem["f"](x) for x in trace.incumbents[1:]]
    return regret, trace.overhead_ms, trace.overhead_cpu_ms


def run_botorch(problem, seed: int, iterations: int, tau: float):
    rng = np.random.default_rng([seed, 0])
    init = problem["initial"](np.random.default_rng([seed, 9]))
    duel = BotorchDuel(problem, problem["params"], seed)
    sampler = TrustRegionSampler(problem["space"], **problem["sampler_kw"])
    judge = NoisyJudge(problem["f"], tau, seed)
    incumbent = init.copy()
    regret, overhead, overhead_cpu = [], [], []
    for _ in range(iterations):
        cands = sampler.sample(incumbent, 64, rng)
        t1, c1 = time.perf_counter(), time.process_time()
        challenger = cands[duel.choose(incumbent, cands)]
        t2, c2 = time.perf_counter(), time.process_time()
        won = judge(incumbent, challenger)
        t3, c3 = time.perf_counter(), time.process_time()
        if won:
            duel.add_comparison(challenger, incumbent)
        else:
            duel.add_comparison(incumbent, challenger)
        duel.update()
        t4, c4 = time.perf_counter(), time.process_time()
        overhead.append(1e3 * ((t2 - t1) + (t4 - t3)))
        overhead_cpu.append(1e3 * ((c2 - c1) + (c4 - c3)))
        if won:
            incumbent = challenger.copy()
        regret.append(problem["f_opt"] - problem["f"](incumbent))
    return regret, overhead, overhead_cpu


def comparison_chain(problem, n: int, tau: float, seed: int):
    """n comparisons of a DTS-like chain (incumbent vs trust-region
    challenger, noisy answers), without a model in the loop."""
    rng = np.random.default_rng([seed, 5])
    sampler = TrustRegionSampler(problem["space"], **problem["sampler_kw"])
    judge = NoisyJudge(problem["f"], tau, seed)
    inc = problem["initial"](rng)
    pairs = []
    for _ in range(n):
        ch = sampler.sample(inc, 1, rng)[0]
        if judge(inc, ch):
            pairs.append((ch, inc))
            inc = ch
        else:
            pairs.append((inc, ch))
    return pairs, inc


class Timer:
    """Wall-clock and process CPU time of a block, in ms."""

    def __enter__(self):
        gc.collect()
        gc.disable()
        self.t, self.c = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall_ms = 1e3 * (time.perf_counter() - self.t)
        self.cpu_ms = 1e3 * (time.process_time() - self.c)
        gc.enable()


def overhead_by_comparisons(problem, counts, tau: float, repeats: int = 7):
    """ms for one iteration (add the n-th comparison, Laplace update, joint
    draw over incumbent + 64 candidates) with n-1 comparisons already in."""
    import torch

    out = {}
    for n in counts:
        pairs, inc = comparison_chain(problem, n, tau, seed=n)
        cands = TrustRegionSampler(problem["space"], **problem["sampler_kw"]).sample(inc, 64, np.random.default_rng(n))
        ours_gp = PreferenceGP(ProductKernel(problem["space"], problem["params"]))
        bo = BotorchDuel(problem, problem["params"], seed=n)
        for w, l in pairs[:-1]:
            ours_gp.add_comparison(w, l)
            bo.add_comparison(w, l)
        ours_gp.update()
        bo.update()
        t_ours, t_bo = [], []
        for r in range(repeats):
            g = copy.deepcopy(ours_gp)
            rng = np.random.default_rng(r)
            with Timer() as t:
                g.add_comparison(*pairs[-1])
                g.update()
                choose_challenger(g, inc, cands, rng)
            t_ours.append(t)
            b = copy.deepcopy(bo)
            with Timer() as t:
                b.add_comparison(*pairs[-1])
                b.update()
                b.choose(inc, cands)
            t_bo.append(t)
        out[str(n)] = {
            "ours": float(np.median([t.wall_ms for t in t_ours])),
            "botorch": float(np.median([t.wall_ms for t in t_bo])),
            "ours_cpu": float(np.median([t.cpu_ms for t in t_ours])),
            "botorch_cpu": float(np.median([t.cpu_ms for t in t_bo])),
        }
        e = out[str(n)]
        print(f"  overhead at {n} comparisons: ours {e['ours']:.2f} ms (cpu {e['ours_cpu']:.2f}), "
              f"botorch {e['botorch']:.2f} ms (cpu {e['botorch_cpu']:.2f})", flush=True)
    del torch
    return out


def fit_times(problem, n: int, tau: float, seeds):
    """Evidence fit on n comparisons: ours (L-BFGS-B on the Laplace evidence
    with analytic gradients) against BoTorch's fit_gpytorch_mll on
    PairwiseLaplaceMarginalLogLikelihood (its default covariance and priors)."""
    import torch
    from botorch.fit import fit_gpytorch_mll
    from botorch.models import PairwiseGP
    from botorch.models.likelihoods.pairwise import PairwiseLogitLikelihood
    from botorch.models.pairwise_gp import PairwiseLaplaceMarginalLogLikelihood

    ours, theirs = [], []
    for seed in seeds:
        pairs, _ = comparison_chain(problem, n, tau, seed=1000 + seed)
        gp = PreferenceGP(ProductKernel(problem["space"], problem["params"]))
        bo = BotorchDuel(problem, problem["params"], seed)
        for w, l in pairs:
            gp.add_comparison(w, l)
            bo.add_comparison(w, l)
        gp.update()
        with Timer() as t:
            gp.fit_hyperparameters()
        ours.append(t)
        X, C = bo.tensors()
        with Timer() as t:
            model = PairwiseGP(X, C, likelihood=PairwiseLogitLikelihood())
            mll = PairwiseLaplaceMarginalLogLikelihood(model.likelihood, model)
            fit_gpytorch_mll(mll)
        theirs.append(t)
        print(f"  fit at {n} comparisons (seed {seed}): ours {ours[-1].wall_ms:.1f} ms (cpu {ours[-1].cpu_ms:.1f}), "
              f"botorch {theirs[-1].wall_ms:.1f} ms (cpu {theirs[-1].cpu_ms:.1f})", flush=True)
    del torch
    return {
        "ours": float(np.median([t.wall_ms for t in ours])),
        "botorch": float(np.median([t.wall_ms for t in theirs])),
        "ours_cpu": float(np.median([t.cpu_ms for t in ours])),
        "botorch_cpu": float(np.median([t.cpu_ms for t in theirs])),
        "seeds": len(seeds),
    }


def part2(args) -> dict:
    import torch
    import warnings

    torch.set_num_threads(args.threads)
    warnings.filterwarnings("ignore")  # BoTorch's input-scaling advisories
    result = {"threads": args.threads, "seeds": args.seeds, "comparisons": args.iterations, "problems": {}}
    for name in ("pose4d", "hartmann6"):
        problem = make_problem(name)
        tau = calibrate_noise(problem)
        print(f"[part 2] {name}: noise temperature {tau:.4g} (20% wrong near the optimum)", flush=True)
        R_ours, R_bo, O_ours, O_bo, C_ours, C_bo = [], [], [], [], [], []
        for seed in range(args.seeds):
            with no_gc_pauses():
                r1, o1, c1 = run_ours(problem, seed, args.iterations, tau)
            with no_gc_pauses():
                r2, o2, c2 = run_botorch(problem, seed, args.iterations, tau)
            R_ours.append(r1), R_bo.append(r2), O_ours.append(o1), O_bo.append(o2)
            C_ours.append(c1), C_bo.append(c2)
            print(f"  seed {seed}: final regret ours {r1[-1]:.4f} botorch {r2[-1]:.4f}; "
                  f"overhead at last iter ours {o1[-1]:.2f} ms botorch {o2[-1]:.2f} ms", flush=True)
        R_ours, R_bo, O_ours, O_bo, C_ours, C_bo = map(np.array, (R_ours, R_bo, O_ours, O_bo, C_ours, C_bo))
        # Overhead "at 100 comparisons": iterations 91-100 of every seed.
        tail = slice(max(0, args.iterations - 10), args.iterations)
        entry = {
            "noise_temperature": tau,
            "regret_median": {"ours": np.median(R_ours, axis=0).tolist(), "botorch": np.median(R_bo, axis=0).tolist()},
            "final_regret_median": {"ours": float(np.median(R_ours[:, -1])), "botorch": float(np.median(R_bo[:, -1]))},
            "final_regret_per_seed": {"ours": R_ours[:, -1].tolist(), "botorch": R_bo[:, -1].tolist()},
            "overhead_ms_per_iter": {
                "ours_median_all": float(np.median(O_ours)),
                "botorch_median_all": float(np.median(O_bo)),
                "ours_median_last10": float(np.median(O_ours[:, tail])),
                "botorch_median_last10": float(np.median(O_bo[:, tail])),
            },
            "overhead_cpu_ms_per_iter": {
                "ours_median_all": float(np.median(C_ours)),
                "botorch_median_all": float(np.median(C_bo)),
                "ours_median_last10": float(np.median(C_ours[:, tail])),
                "botorch_median_last10": float(np.median(C_bo[:, tail])),
            },
            "regret_mean_final": {"ours": float(np.mean(R_ours[:, -1])), "botorch": float(np.mean(R_bo[:, -1]))},
        }
        result["problems"][name] = entry
        print(f"  {name}: final regret median ours {entry['final_regret_median']['ours']:.4f} "
              f"botorch {entry['final_regret_median']['botorch']:.4f}; overhead last 10 iters median "
              f"ours {entry['overhead_ms_per_iter']['ours_median_last10']:.2f} ms "
              f"botorch {entry['overhead_ms_per_iter']['botorch_median_last10']:.2f} ms", flush=True)
    pose = make_problem("pose4d")
    tau = result["problems"]["pose4d"]["noise_temperature"]
    print("[part 2] overhead by number of comparisons (pose4d)", flush=True)
    result["overhead_ms_by_comparisons"] = overhead_by_comparisons(pose, args.by_comparisons, tau)
    print("[part 2] evidence fit times (pose4d)", flush=True)
    result["fit_ms"] = {
        "100": fit_times(pose, 100, tau, range(args.fit_seeds)),
        "200": fit_times(pose, 200, tau, range(max(1, args.fit_seeds // 2))),
    }
    _plot_regret(result)
    o = result["problems"]["pose4d"]["overhead_ms_per_iter"]
    oc = result["problems"]["pose4d"]["overhead_cpu_ms_per_iter"]
    fit = result["fit_ms"]["100"]
    result["targets"] = {
        "final_regret_no_worse": {
            k: v["final_regret_median"]["ours"] <= v["final_regret_median"]["botorch"] for k, v in result["problems"].items()
        },
        "overhead_at_most_one_fifth": o["ours_median_last10"] <= 0.2 * o["botorch_median_last10"],
        "overhead_under_5ms_at_100": o["ours_median_last10"] < 5.0,
        "fit_10x_faster": fit["ours"] * 10.0 <= fit["botorch"],
        "cpu_time": {
            "overhead_at_most_one_fifth": oc["ours_median_last10"] <= 0.2 * oc["botorch_median_last10"],
            "overhead_under_5ms_at_100": oc["ours_median_last10"] < 5.0,
            "fit_10x_faster": fit["ours_cpu"] * 10.0 <= fit["botorch_cpu"],
        },
    }
    return result


def _plot_regret(result) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    FIGURES.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, (name, entry) in zip(axes, result["problems"].items()):
        for who, style in (("ours", "-"), ("botorch", "--")):
            r = entry["regret_median"][who]
            ax.plot(np.arange(1, len(r) + 1), r, style, label=who)
        ax.set_yscale("log")
        ax.set_xlabel("comparison")
        ax.set_ylabel("regret (median over seeds)")
        ax.set_title(name)
        ax.legend()
    fig.tight_layout()
    fig.savefig(FIGURES / "regret_vs_botorch.png", dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------------------
# Part 1: robustness study with the reference-view oracle
# ---------------------------------------------------------------------------


def pick_target_pose(scene, tmap, room_name: str, height_m: float = 1.3, min_clearance_m: float = 1.0):
    """T*: a level camera in `room_name` with wide clearance (so poses within
    1 m of it are mostly free), as far from the room centre as that allows,
    looking at the centre of the room."""
    room = next((r for r in scene.rooms if r.name == room_name), None)
    if room is None:
        raise SystemExit(f"scene {scene.name} has no room {room_name!r}: {[r.name for r in scene.rooms]}")
    k = int(np.floor((room.floor_z + height_m - tmap.origin[2]) / tmap.resolution))
    idx = np.argwhere(tmap.distance_m[:, :, k] >= min_clearance_m)
    pts = tmap.center_of(np.column_stack([idx, np.full(len(idx), k)]))
    inside = np.array([room.contains(p, margin=-0.3) for p in pts])
    pts = pts[inside]
    if len(pts) == 0:
        raise SystemExit(f"room {room_name!r} has no free point at {height_m} m with {min_clearance_m} m clearance "
                         "for T*; pick another --room")
    c = room.center
    p = pts[int(np.argmax(np.linalg.norm(pts[:, :2] - c[:2], axis=1)))]
    return np.array([p[0], p[1], room.floor_z + height_m, np.arctan2(c[1] - p[1], c[0] - p[0])])


def sample_initial_poses(target, tmap, count: int, rng, config) -> list[np.ndarray]:
    """Poses uniform in the 1 m ball around T* (z clamped, at least the
    safety margin from obstacles along the straight line from T*) with
    arbitrary yaw."""
    out = []
    while len(out) < count:
        u = rng.standard_normal(3)
        p = target[:3] + rng.uniform(0, 1) ** (1 / 3) * u / np.linalg.norm(u)
        p[2] = np.clip(p[2], config.z_min_m, config.z_max_m)
        if np.linalg.norm(p - target[:3]) > 1.0:
            continue
        # Reachable from T* in a straight line (not behind a wall, where the
        # target view could only be found through a doorway).
        segment = target[:3] + np.linspace(0, 1, 25)[:, None] * (p - target[:3])
        if np.all(tmap.is_free(segment)) and np.all(tmap.clearance(segment) >= config.safety_margin_m):
            out.append(np.array([*p, rng.uniform(-np.pi, np.pi)]))
    return out


class RecordingOracle:
    """The reference-view oracle, remembering each judged pose's similarity."""

    def __init__(self, base):
        self.base = base
        self.similarity: dict[bytes, float] = {}

    def prefer(self, a, b, description=""):
        for v in (a, b):
            self.similarity[v.pose.tobytes()] = self.base.similarity(v)
        return self.base.prefer(a, b, description)


LANDSCAPE_YAW_DEG = list(range(0, 360, 5))
LANDSCAPE_GRID_STEP_M = 0.25
# The embeddings the landscape compares (stages, grids): the study's own is
# added as "study".
LANDSCAPE_BASELINES = {
    "stage2_head_grid124": (("stage2", "head"), (1, 2, 4)),  # the study's embedding until the fourth session
    "head_grid124": (("head",), (1, 2, 4)),  # the second session's reference embedding
    "head_global": (("head",), (1,)),  # the globally pooled 1280-d vector
    "stage2_grid124": (("stage2",), (1, 2, 4)),  # the early stage alone
}
TRUST_ROT_WINDOW_DEG = 30


def yaw_landscape_summary(yaw_deg, cos, window_deg: int = TRUST_ROT_WINDOW_DEG) -> dict:
    """What a trust-region climber meets on a yaw sweep at T*'s position:
    where the maximum is, which yaws are local maxima over +-window (a
    search that only moves by window-sized yaw steps stops there), and
    whether the similarity falls monotonically within the window around T*."""
    yaw_deg, cos = np.asarray(yaw_deg), np.asarray(cos)
    step = int(yaw_deg[1] - yaw_deg[0])
    w = window_deg // step
    n = len(cos)
    traps = [int(yaw_deg[i]) for i in range(1, n) if all(cos[i] >= cos[(i + k) % n] for k in range(-w, w + 1))]
    right = all(cos[k] > cos[k + 1] for k in range(w))
    left = all(cos[-k % n] > cos[-(k + 1) % n] for k in range(w))
    rel = lambda d: int(d if d <= 180 else d - 360)  # noqa: E731
    # Greedy +-window climb from every start yaw: share of starts that end
    # within 10 deg of T* (yaw only, position held at T*).
    def climb(i):
        while True:
            j = max(((i + k) % n for k in range(-w, w + 1)), key=lambda t: cos[t])
            if cos[j] <= cos[i]:
                return i
            i = j
    ends = [climb(i) for i in range(n)]
    return {
        "yaw_of_max_deg": rel(int(yaw_deg[int(np.argmax(cos))])),
        "max_at_target": bool(int(np.argmax(cos)) == 0),
        "local_maxima_over_trust_window_deg": [rel(t) for t in traps],
        "monotone_within_trust_window": bool(right and left),
        "yaw_climb_reaches_target_share": float(np.mean([abs(rel(int(yaw_deg[e]))) <= 10 for e in ends])),
        "cos_at_yaw_offsets": {str(d): float(cos[(d // step) % n]) for d in (-90, -30, -15, -5, 5, 15, 30, 90, 180)},
        "yaw_halfwidth_cos_ge_0_95_deg": int(step * next((k for k in range(1, n // 2) if cos[k] < 0.95 or cos[-k] < 0.95), n // 2) - step),
    }


def probe_landscape(target, views, embedder, tmap) -> dict:
    """Cosine similarity to the target view (a) at T*'s position against
    yaw, 0..355 deg in 5 deg steps, and (b) at T*'s height and yaw on a
    horizontal grid of positions within 1 m of T* (0.25 m steps, free cells
    only), for the study's embedding and the baselines, all from the same
    renders: is the global maximum at T*, is the similarity smooth within the
    paper's 30 deg trust region, and where does a search facing away get stuck?"""
    embeddings = {"study": (embedder.stages, embedder.grids), **LANDSCAPE_BASELINES}

    def embed_all(poses):
        imgs = [views.render(p).color for p in poses]
        return {name: embedder.embed_with(imgs, g, st) for name, (st, g) in embeddings.items()}

    ref = embed_all([target])
    yaw_poses = [target + np.array([0, 0, 0, np.radians(d)]) for d in LANDSCAPE_YAW_DEG]
    steps = np.arange(-1.0, 1.0 + 1e-9, LANDSCAPE_GRID_STEP_M)
    offsets = [(dx, dy) for dx in steps for dy in steps if dx * dx + dy * dy <= 1.0 + 1e-9]
    grid_poses = [target + np.array([dx, dy, 0.0, 0.0]) for dx, dy in offsets]
    free = tmap.is_free(np.array([p[:3] for p in grid_poses]))
    grid_poses = [p for p, ok in zip(grid_poses, free) if ok]
    offsets = [o for o, ok in zip(offsets, free) if ok]
    e_yaw, e_grid = embed_all(yaw_poses), embed_all(grid_poses)
    out = {"yaw_offset_deg": LANDSCAPE_YAW_DEG, "grid_offsets_m": [list(map(float, o)) for o in offsets],
           "embeddings": {name: {"stages": list(st), "grids": list(g)} for name, (st, g) in embeddings.items()},
           "cos_vs_yaw": {}, "cos_on_grid": {}, "summary": {}}
    for name in embeddings:
        cy = e_yaw[name] @ ref[name][0]
        cg = e_grid[name] @ ref[name][0]
        out["cos_vs_yaw"][name] = cy.astype(float).tolist()
        out["cos_on_grid"][name] = cg.astype(float).tolist()
        best = int(np.argmax(cg))
        r = np.hypot(*np.array(offsets).T)
        out["summary"][name] = {
            **yaw_landscape_summary(LANDSCAPE_YAW_DEG, cy),
            "grid_best_offset_m": list(map(float, offsets[best])),
            "grid_max_at_target": bool(r[best] < 1e-9),
            "grid_max_cos_off_target": float(np.max(cg[r > 1e-9])),
            "grid_radius_cos_ge_0_95_m": float(np.max(r[cg >= 0.95])),
        }
    return out


def _suffix(args) -> str:
    d = OracleConfig()
    same = (args.embedding_grids == ",".join(map(str, d.reference_embedding_grids))
            and args.embedding_stages == ",".join(d.reference_embedding_stages))
    room = "" if args.room == "living_room" else f"_{args.room}"  # other rooms must not overwrite the study's figures
    emb = "" if same else "_" + args.embedding_stages.replace(",", "-") + "_grid" + args.embedding_grids.replace(",", "-")
    # Any other setting changed from the study's gets its own figure name too.
    from acdc_drake.refinement.config import RefinementConfig

    c = RefinementConfig()
    changed = [
        ("offset", args.max_offset, args.max_offset >= 0 and args.max_offset != c.max_offset_m),
        ("ss", args.supersample, args.supersample and args.supersample != c.render_supersample),
        ("ls", args.trans_lengthscale, args.trans_lengthscale and args.trans_lengthscale != c.kernel.trans_lengthscale_m),
        ("rls", args.rot_lengthscale_deg, bool(args.rot_lengthscale_deg)),
        ("os", args.outputscale, args.outputscale and args.outputscale != c.kernel.outputscale),
        ("rot", args.trust_rot_deg, args.trust_rot_deg and args.trust_rot_deg != c.trust_rot_deg),
        ("tr", args.trust_radius, args.trust_radius and args.trust_radius != c.trust_radius_m),
        ("shrink", args.trust_shrink, args.trust_shrink and args.trust_shrink != c.trust_shrink_per_win),
        ("trmin", args.trust_radius_min, args.trust_radius_min and args.trust_radius_min != c.trust_radius_min_m),
        ("rotmin", args.trust_rot_min_deg, args.trust_rot_min_deg and args.trust_rot_min_deg != c.trust_rot_min_deg),
        ("cands", args.candidates, args.candidates and args.candidates != c.candidates),
        ("stop", args.stop_after, args.stop_after >= 0 and args.stop_after != c.stop_after_unchanged),
        ("local", args.local_every, args.local_every >= 0 and args.local_every != c.local.every),
        ("lr", args.local_radius, args.local_radius and args.local_radius != c.local.radius_m),
        ("lrot", args.local_rot_deg, args.local_rot_deg and args.local_rot_deg != c.local.rot_deg),
        ("lc", args.local_candidates, args.local_candidates and args.local_candidates != c.local.candidates),
        ("lmin", args.local_min_radius, args.local_min_radius and args.local_min_radius != c.local.min_radius_m),
        ("lrotmin", args.local_min_rot_deg, args.local_min_rot_deg and args.local_min_rot_deg != c.local.min_rot_deg),
        ("w", args.width, args.width and args.width != c.render_width),
        ("fit", args.fit_every, bool(args.fit_every)),
        ("seed", args.seed, bool(args.seed)),
    ]
    if args.local_schedule:
        changed.append(("sched_" + args.local_schedule, 0.0, True))
    if args.local_scales:
        changed.append(("lscales", float(len(args.local_scales.split(","))), True))
    return room + emb + "".join(f"_{name}{value:g}" for name, value, on in changed if on)


def _plot_landscape(land, args, target_rule: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    FIGURES.mkdir(parents=True, exist_ok=True)
    names = list(land["cos_vs_yaw"])
    fig, axs = plt.subplots(1, 1 + len(names), figsize=(5 + 3.6 * len(names), 3.6),
                            gridspec_kw={"width_ratios": [1.6] + [1] * len(names)})
    yaw = np.array(land["yaw_offset_deg"])
    rel = np.where(yaw > 180, yaw - 360, yaw)
    order = np.argsort(rel)
    label = {n: f"{n}: {'+'.join(e['stages'])} grids {'+'.join(map(str, e['grids']))}" for n, e in land["embeddings"].items()}
    for name in names:
        axs[0].plot(rel[order], np.array(land["cos_vs_yaw"][name])[order], marker=".", ms=3, label=label[name])
    axs[0].axvspan(-TRUST_ROT_WINDOW_DEG, TRUST_ROT_WINDOW_DEG, color="0.9", zorder=0)
    axs[0].axhline(0.95, color="k", ls=":", lw=1)
    axs[0].set_xlabel("yaw offset from T* (deg), position at T*")
    axs[0].set_ylabel("cosine similarity to the target view")
    axs[0].legend(fontsize=7, loc="upper left")
    axs[0].grid(alpha=0.3)
    off = np.array(land["grid_offsets_m"])
    for a, name in zip(axs[1:], names):
        sc = a.scatter(off[:, 0], off[:, 1], c=land["cos_on_grid"][name], s=140, marker="s", cmap="viridis", vmin=0.5, vmax=1.0)
        a.plot(0, 0, "r+", ms=12)
        a.set_aspect("equal")
        a.set_title(f"{name}, yaw of T*", fontsize=9)
        a.set_xlabel("x offset (m)")
    axs[1].set_ylabel("y offset (m)")
    fig.colorbar(sc, ax=axs[1:], shrink=0.8, label="cosine to target")
    fig.suptitle(f"similarity landscape around T*, {args.scene}/{args.room}", fontsize=10)
    suffix = ("" if target_rule == "open" else f"_{target_rule}") + _suffix(args)
    fig.savefig(FIGURES / f"landscape_reference_view{suffix}.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


ENDGAME_COS = (0.85, 0.95)


def probe_endgame(trace, curve, views, oracle) -> dict:
    """How well the Thompson draw chose in the end game: for every iteration
    whose incumbent scored in ENDGAME_COS, score all its candidates (extra
    renders, after the run, so the refinement itself is unchanged) and count
    the iterations that had a candidate better than the incumbent, and those
    whose challenger was one.  A uniformly random pick would have chosen a
    better candidate at `random_pick_better_rate`."""
    lo, hi = ENDGAME_COS
    rows = []
    for i, cands in enumerate(trace.candidates):
        if not lo <= curve[i] < hi:
            continue
        cos = np.array([oracle.similarity(views.render(c)) for c in cands])
        better = cos > curve[i]
        m = trace.challenger_index[i]
        rows.append({
            "better": int(better.sum()),
            "any_ge_0_95": bool((cos >= 0.95).any()),
            "chosen_better": bool(better[m]),
            "share_better": float(better.mean()),
            "chosen_yaw_offset_deg": float(np.degrees(abs(wrap_angle(cands[m, 3] - trace.incumbents[i][3])))),
            "chosen_step_m": float(np.linalg.norm(cands[m, :3] - trace.incumbents[i][:3])),
        })
    n = len(rows)
    return {
        "cos_range": list(ENDGAME_COS),
        "iterations": n,
        "with_better_candidate": sum(r["better"] > 0 for r in rows),
        "with_candidate_ge_0_95": sum(r["any_ge_0_95"] for r in rows),
        "challenger_better": sum(r["chosen_better"] for r in rows),
        "better_candidates_mean": float(np.mean([r["better"] for r in rows])) if n else None,
        "random_pick_better_rate": float(np.mean([r["share_better"] for r in rows])) if n else None,
        "chosen_yaw_offset_deg_median": float(np.median([r["chosen_yaw_offset_deg"] for r in rows])) if n else None,
        "chosen_step_m_median": float(np.median([r["chosen_step_m"] for r in rows])) if n else None,
    }


def summarize_endgame(runs) -> dict:
    """The end-game probe summed over the study's runs."""
    probes = [r["endgame"] for r in runs]
    total = sum(p["iterations"] for p in probes)
    keys = ("iterations", "with_better_candidate", "with_candidate_ge_0_95", "challenger_better")
    out = {k: int(sum(p[k] for p in probes)) for k in keys}
    if total:
        # Per-run means weighted by their iterations: the means over all probed iterations.
        pooled = lambda key: float(sum(p["iterations"] * p[key] for p in probes if p["iterations"]) / total)  # noqa: E731
        out["challenger_better_rate"] = out["challenger_better"] / total
        out["random_pick_better_rate"] = pooled("random_pick_better_rate")
        out["better_candidates_mean"] = pooled("better_candidates_mean")
    return out


STUDY_TARGETS = {
    "all_reach_cos_0_95": "every run reaches cos 0.95",
    "median_iters_to_0_95_le_35": "median iterations to cos 0.95 <= 35",
    "median_final_pos_err_le_0_2m": "median final position error <= 0.2 m",
    "median_final_yaw_err_le_10deg": "median final yaw error <= 10 deg",
}


def summarize_study(runs) -> dict:
    """The study's metrics and targets for one set of runs (a run that never
    reaches 0.95 counts as infinitely many iterations in the median)."""
    iters = [r["iters_to_0_95"] for r in runs]
    med_iters = float(np.median([np.inf if i is None else i for i in iters]))
    out = {
        "runs": len(runs),
        "reach_cos_0_95": int(sum(i is not None for i in iters)),
        "final_cos_ge_0_95": int(sum(r["final_cos"] >= 0.95 for r in runs)),
        "iters_to_0_95": iters,
        "final_cos": [r["final_cos"] for r in runs],
        "median_iters_to_0_95": med_iters,
        "median_final_pos_err_m": float(np.median([r["final_pos_err_m"] for r in runs])),
        "median_final_yaw_err_deg": float(np.median([r["final_yaw_err_deg"] for r in runs])),
        "median_comparisons": float(np.median([r["comparisons"] for r in runs])),
        "median_wall_s": float(np.median([r["wall_s"] for r in runs])),
        "stop_reasons": {k: sum(r["stop_reason"] == k for r in runs) for k in sorted({r["stop_reason"] for r in runs})},
    }
    out["targets"] = {
        "all_reach_cos_0_95": out["reach_cos_0_95"] == len(runs),
        "median_iters_to_0_95_le_35": med_iters <= 35,
        "median_final_pos_err_le_0_2m": out["median_final_pos_err_m"] <= 0.2,
        "median_final_yaw_err_le_10deg": out["median_final_yaw_err_deg"] <= 10.0,
    }
    return out


def study_config(args, algorithm: str):
    """The refinement config of one arm of the study: "ours" is the
    defaults (with the flags' overrides); "algorithm1" is the paper's loop
    (uniform candidates in a fixed +-30 deg / 1 m trust region, 64
    candidates, all iterations) on the same views, bound and kernel."""
    from acdc_drake.refinement.config import RefinementConfig

    config = RefinementConfig(iterations=args.iterations, progress=False, seed=args.seed)
    if args.supersample:
        config.render_supersample = args.supersample
    if args.max_offset >= 0:
        config.max_offset_m = args.max_offset
    config.evidence_fit.every = args.fit_every
    if args.trans_lengthscale:
        config.kernel.trans_lengthscale_m = args.trans_lengthscale
    if args.rot_lengthscale_deg:
        config.kernel.rot_lengthscale_rad = float(np.radians(args.rot_lengthscale_deg))
    if args.outputscale:
        config.kernel.outputscale = args.outputscale
    if algorithm == "algorithm1":
        config.algorithm = "algorithm1"
        config.trust_rot_deg = 30.0
        config.trust_radius_m = 1.0
        config.candidates = 64
        config.trust_shrink_per_win = 1.0
        return config
    for flag, name in (("trust_rot_deg", "trust_rot_deg"), ("trust_radius", "trust_radius_m"),
                       ("trust_shrink", "trust_shrink_per_win"), ("trust_radius_min", "trust_radius_min_m"),
                       ("trust_rot_min_deg", "trust_rot_min_deg"), ("candidates", "candidates")):
        if getattr(args, flag):
            setattr(config, name, getattr(args, flag))
    if args.stop_after >= 0:
        config.stop_after_unchanged = args.stop_after
    loc = config.local
    if args.local_every >= 0:
        loc.every = args.local_every
    for flag, name in (("local_radius", "radius_m"), ("local_rot_deg", "rot_deg"), ("local_candidates", "candidates"),
                       ("local_min_radius", "min_radius_m"), ("local_min_rot_deg", "min_rot_deg")):
        if getattr(args, flag):
            setattr(loc, name, getattr(args, flag))
    if args.local_scales:
        loc.scales = [float(v) for v in args.local_scales.split(",")]
    if args.local_schedule:
        loc.schedule = args.local_schedule
    return config


def describe_config(config) -> dict:
    return {
        "algorithm": config.algorithm,
        "iterations": config.iterations,
        "candidates": config.candidates,
        "trust_region": {"radius_m": config.trust_radius_m, "rot_deg": config.trust_rot_deg,
                         "shrink_per_win": config.trust_shrink_per_win},
        "local": None if config.algorithm == "algorithm1" or not config.local.every else dict(vars(config.local)),
        "stop_after_unchanged": None if config.algorithm == "algorithm1" else config.stop_after_unchanged,
        "max_offset_m": config.max_offset_m,
        "render_supersample": config.render_supersample,
        "evidence_fit_every": config.evidence_fit.every,
        "kernel": {"trans_lengthscale_m": config.kernel.trans_lengthscale_m,
                   "rot_lengthscale_deg": float(np.degrees(config.kernel.rot_lengthscale_rad)),
                   "outputscale": config.kernel.outputscale},
    }


def part1(args) -> dict:
    import torch

    from acdc_drake.refinement.embedding import EfficientNetImageEmbedder
    from acdc_drake.refinement.oracles import ReferenceViewOracle
    from acdc_drake.refinement.refiner import make_views, refine_pose
    from acdc_drake.scene import load_scene
    from acdc_drake.scene.renderer import SceneRenderer
    from acdc_drake.scene.traversability import load_or_compute_traversability

    torch.set_num_threads(args.torch_threads)
    scene = load_scene(args.scene)
    tmap = load_or_compute_traversability(scene)
    arms = ["ours"] + ([] if args.no_algorithm1 else ["algorithm1"])
    configs = {a: study_config(args, a) for a in arms}
    space = YawPoseSpace()
    # Both arms compare the same views (the defaults' render size and supersampling).
    width = args.width or configs["ours"].render_width
    height = args.height or configs["ours"].render_height
    views = make_views(configs["ours"], lambda intrinsics: SceneRenderer(scene, intrinsics), width, height, 90.0,
                       space, with_depth=False)
    grids = tuple(int(g) for g in args.embedding_grids.split(","))
    stages = tuple(args.embedding_stages.split(","))
    embedder = EfficientNetImageEmbedder(grids=grids, stages=stages)
    result = {
        "scene": args.scene,
        "scene_content_hash": scene.content_hash(),
        "room": args.room,
        "embedding": embedder.describe(),
        "embedding_grids": list(embedder.grids),
        "embedding_stages": list(embedder.stages),
        "render_size": [width, height],
        "starts_per_target": args.runs,
        "refinement_seeds": args.refine_seeds,
        "configs": {a: describe_config(c) for a, c in configs.items()},
        "study": {},
        "runs": [],
    }
    for target_rule in args.targets.split(","):
        if target_rule == "overview":
            # The room's overview pose (corner, looking at the centre), levelled.
            from acdc_drake.scene.camera import pose_from_transform
            from acdc_drake.scene.views import room_overview_pose

            room = next(r for r in scene.rooms if r.name == args.room)
            x, y, z, yaw, _, _ = pose_from_transform(room_overview_pose(room, tmap, height_m=1.3))
            target = np.array([x, y, z, yaw])
        elif target_rule == "open":
            target = pick_target_pose(scene, tmap, args.room)
        else:
            raise SystemExit(f"--targets: unknown target {target_rule!r}; choose open, overview")
        target_img = views.render(target).color
        base = ReferenceViewOracle(embedder, target_img)
        rng = np.random.default_rng(args.seed)
        initials = sample_initial_poses(target, tmap, args.runs, rng, configs["ours"])
        print(f"[part 1] {args.scene}/{args.room} {target_rule} T* = {np.round(target, 3).tolist()}, "
              f"{args.runs} starts x {args.refine_seeds} seeds, at most {args.iterations} iterations at "
              f"{width}x{height}", flush=True)
        entry = {"target_pose": target.tolist(),
                 "initial_yaw_err_deg": [float(np.degrees(abs(wrap_angle(p[3] - target[3])))) for p in initials]}
        if args.landscape:
            entry["landscape"] = probe_landscape(target, views, embedder, tmap)
            _plot_landscape(entry["landscape"], args, target_rule)
        for arm in arms:
            config = configs[arm]
            runs = []
            seeds = args.refine_seeds if arm == "ours" or args.algorithm1_seeds <= 0 else args.algorithm1_seeds
            for refine_seed in range(seeds):
                for k, init in enumerate(initials):
                    oracle = RecordingOracle(base)
                    # refine_seed 0 is the earlier studies' stream
                    stream = [args.seed, k] if refine_seed == 0 else [args.seed, k, refine_seed]
                    res = refine_pose(init, "", views, oracle, config, tmap, np.random.default_rng(stream),
                                      label=f"run {k}")
                    curve = [oracle.similarity[p.tobytes()] for p in res.trace.incumbents]
                    hit = next((i for i, c in enumerate(curve) if c >= 0.95), None)
                    final = res.refined
                    run = {
                        "target": target_rule, "algorithm": arm, "refine_seed": refine_seed, "start": k,
                        "initial_pose": init.tolist(), "final_pose": final.tolist(),
                        "initial_cos": curve[0], "final_cos": curve[-1], "iters_to_0_95": hit,
                        "initial_pos_err_m": float(np.linalg.norm(init[:3] - target[:3])),
                        "initial_yaw_err_deg": float(np.degrees(abs(wrap_angle(init[3] - target[3])))),
                        "final_pos_err_m": float(np.linalg.norm(final[:3] - target[:3])),
                        "final_yaw_err_deg": float(np.degrees(abs(wrap_angle(final[3] - target[3])))),
                        "comparisons": len(res.trace.duels),
                        "stop_reason": res.trace.stop_reason,
                        "challenger_wins": int(sum(d.challenger_won for d in res.trace.duels)),
                        "wins_by_mode": {m: int(sum(d.challenger_won for d, mm in zip(res.trace.duels, res.trace.modes)
                                                    if mm == m)) for m in sorted(set(res.trace.modes))},
                        "renders": res.renders,
                        "wall_s": res.wall_s,
                        "overhead_ms_median": float(np.median(res.trace.overhead_ms)),
                        "cos_curve": curve,
                    }
                    if refine_seed == 0 and args.endgame_probe:
                        run["endgame"] = probe_endgame(res.trace, curve, views, base)
                    if refine_seed == 0 and arm == "ours":
                        run["_images"] = (views.render(init).color, views.render(final).color)
                    runs.append(run)
                    print(f"  {target_rule} {arm} seed {refine_seed} run {k}: cos {run['initial_cos']:.3f} -> "
                          f"{run['final_cos']:.3f}, iters to 0.95 {hit}, {run['comparisons']} comparisons "
                          f"({run['stop_reason']}), pos err {run['initial_pos_err_m']:.2f} -> "
                          f"{run['final_pos_err_m']:.3f} m, yaw err {run['initial_yaw_err_deg']:.0f} -> "
                          f"{run['final_yaw_err_deg']:.1f} deg, {run['wall_s']:.1f} s", flush=True)
            entry[arm] = summarize_study(runs)
            entry[arm]["per_refinement_seed"] = {
                str(s): summarize_study([r for r in runs if r["refine_seed"] == s]) for s in range(seeds)
            }
            if args.endgame_probe:
                entry[arm]["endgame_probe"] = summarize_endgame([r for r in runs if "endgame" in r])
            e = entry[arm]
            print(f"[part 1] {target_rule} {arm}: {e['reach_cos_0_95']}/{e['runs']} reach 0.95, median iters "
                  f"{e['median_iters_to_0_95']}, pos {e['median_final_pos_err_m']:.3f} m, yaw "
                  f"{e['median_final_yaw_err_deg']:.2f} deg, median {e['median_comparisons']:.0f} comparisons, "
                  f"{e['median_wall_s']:.1f} s per run", flush=True)
            if arm == "ours":
                _plot_robustness([r for r in runs if "_images" in r], target_img, args, target_rule)
            result["runs"] += [{k: v for k, v in r.items() if not k.startswith("_")} for r in runs]
        result["study"][target_rule] = entry
    result["targets"] = {
        t: {arm: result["study"][t][arm]["targets"] for arm in arms} for t in result["study"]
    }
    result["target_meaning"] = STUDY_TARGETS
    return result


def _plot_robustness(runs, target_img, args, target_rule: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.gridspec import GridSpec

    FIGURES.mkdir(parents=True, exist_ok=True)
    n = len(runs)
    fig = plt.figure(figsize=(13, 1.25 * n + 1.5))
    gs = GridSpec(n, 4, figure=fig, width_ratios=[3.2, 1, 1, 1], wspace=0.05, hspace=0.1)
    ax = fig.add_subplot(gs[:, 0])
    colors = plt.cm.tab10(np.arange(n) % 10)
    for k, r in enumerate(runs):
        ax.plot(r["cos_curve"], color=colors[k], label=f"run {k}")
    ax.axhline(0.95, color="k", ls=":", lw=1)
    ax.set_xlabel("iteration (comparisons)")
    ax.set_ylabel("cosine similarity to the target view")
    ax.set_title(f"reference-view refinement, {args.scene}/{args.room} ({target_rule} target)")
    ax.legend(loc="lower right", fontsize=8)
    for k, r in enumerate(runs):
        before, after = r["_images"]
        for col, (img, name) in enumerate(((before, "before"), (after, "after"), (target_img, "target"))):
            a = fig.add_subplot(gs[k, col + 1])
            a.imshow(img)
            a.set_xticks([]), a.set_yticks([])
            for side in a.spines.values():
                side.set_color(colors[k]), side.set_linewidth(2)
            if k == 0:
                a.set_title(name, fontsize=9)
            if col == 0:
                a.set_ylabel(f"{r['initial_cos']:.2f}", fontsize=8)
            if col == 1:
                a.set_ylabel(f"{r['final_cos']:.2f}", fontsize=8)
    suffix = "" if target_rule == "open" else f"_{target_rule}"
    suffix += _suffix(args)
    fig.savefig(FIGURES / f"robustness_reference_view{suffix}.png", dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(REPO / "analysis" / "bench_refinement.json"), help="JSON file for the results")
    ap.add_argument("--parts", default="1,2,3", help="comma-separated parts to run (1, 2, 3)")
    ap.add_argument("--keep-other-parts", action="store_true",
                    help="update only the parts run in an existing --out file and keep its other parts")
    ap.add_argument("--shot-scenarios", default="default,restaurant,luxury",
                    help="part 3: scenarios of scenarios/default.yaml whose waypoints are refined")
    ap.add_argument("--threads", type=int, default=1, help="BLAS/torch threads for both GPs")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--iterations", type=int, default=100)
    ap.add_argument("--fit-seeds", type=int, default=4)
    ap.add_argument("--by-comparisons", type=int, nargs="+", default=[25, 50, 100, 200, 400])
    ap.add_argument("--scene", default="cottage")
    ap.add_argument("--room", default="living_room")
    ap.add_argument("--targets", default="open,overview",
                    help="part 1: comma-separated T* rules: far from the room centre with 1 m clearance, looking "
                    "at the centre (open), and the room's levelled overview pose from a corner (overview)")
    ap.add_argument("--no-algorithm1", action="store_true", help="part 1: skip the paper's Algorithm 1 arm")
    ap.add_argument("--algorithm1-seeds", type=int, default=0,
                    help="part 1: refinement seeds of the Algorithm 1 arm (0: as --refine-seeds)")
    ap.add_argument("--fit-every", type=int, default=0, help="part 1: refit kernel hyperparameters every N comparisons (0: fixed)")
    ap.add_argument("--trans-lengthscale", type=float, default=0.0, help="part 1: kernel translation lengthscale (m; 0: config default)")
    ap.add_argument("--rot-lengthscale-deg", type=float, default=0.0, help="part 1: kernel yaw lengthscale (deg; 0: config default)")
    ap.add_argument("--outputscale", type=float, default=0.0, help="part 1: kernel outputscale (0: config default)")
    ap.add_argument("--supersample", type=int, default=0, help="part 1: render supersampling factor (0: config default)")
    ap.add_argument("--max-offset", type=float, default=-1.0,
                    help="part 1: refinement.max_offset_m, candidates' bound around the start (0: unbounded; "
                    "negative: config default)")
    ap.add_argument("--trust-rot-deg", type=float, default=0.0, help="part 1: yaw half-width of the trust region (deg; 0: config default)")
    ap.add_argument("--trust-radius", type=float, default=0.0, help="part 1: translation radius of the trust region (m; 0: config default)")
    ap.add_argument("--trust-shrink", type=float, default=0.0,
                    help="part 1: refinement.trust_shrink_per_win, the trust region's contraction after each won "
                    "duel (1: fixed; 0: config default)")
    ap.add_argument("--trust-radius-min", type=float, default=0.0,
                    help="part 1: smallest translation radius under contraction (m; 0: config default)")
    ap.add_argument("--trust-rot-min-deg", type=float, default=0.0,
                    help="part 1: smallest yaw half-width under contraction (deg; 0: config default)")
    ap.add_argument("--candidates", type=int, default=0, help="part 1: global candidates per iteration (0: config default)")
    ap.add_argument("--stop-after", type=int, default=-1,
                    help="part 1: refinement.stop_after_unchanged (0: never stop early; negative: config default)")
    ap.add_argument("--local-every", type=int, default=-1,
                    help="part 1: refinement.local.every (0: no local iterations; negative: config default)")
    ap.add_argument("--local-radius", type=float, default=0.0, help="part 1: refinement.local.radius_m (0: default)")
    ap.add_argument("--local-rot-deg", type=float, default=0.0, help="part 1: refinement.local.rot_deg (0: default)")
    ap.add_argument("--local-candidates", type=int, default=0, help="part 1: refinement.local.candidates (0: default)")
    ap.add_argument("--local-min-radius", type=float, default=0.0, help="part 1: refinement.local.min_radius_m (0: default)")
    ap.add_argument("--local-min-rot-deg", type=float, default=0.0, help="part 1: refinement.local.min_rot_deg (0: default)")
    ap.add_argument("--local-schedule", default="", help="part 1: refinement.local.schedule (empty: default)")
    ap.add_argument("--local-scales", default="", help="part 1: refinement.local.scales, comma-separated (empty: default)")
    ap.add_argument("--seed", type=int, default=0, help="part 1: initial poses and refinement seed")
    ap.add_argument("--torch-threads", type=int, default=1, help="part 1: threads for the image embedding")
    ap.add_argument("--embedding-grids", default=",".join(map(str, OracleConfig().reference_embedding_grids)),
                    help="part 1: pooling grids of the EfficientNet-Lite0 feature map for the reference-view "
                    "embedding (1: the globally pooled 1280-d vector; default %(default)s)")
    ap.add_argument("--embedding-stages", default=",".join(OracleConfig().reference_embedding_stages),
                    help="part 1: EfficientNet-Lite0 feature maps pooled for the reference-view embedding "
                    "(stage1..stage7, head; default %(default)s)")
    ap.add_argument("--landscape", action="store_true", help="part 1: probe the similarity landscape around each T*")
    ap.add_argument("--endgame-probe", action="store_true",
                    help="part 1: after each refinement-seed-0 run, score every candidate of the iterations whose "
                    "incumbent scored 0.85-0.95 (extra renders): did the draw pick a better one?")
    ap.add_argument("--runs", type=int, default=7, help="part 1: initial poses per T*")
    ap.add_argument("--refine-seeds", type=int, default=3,
                    help="part 1: repeat each study with refinement seeds 0..N-1 (same starts)")
    ap.add_argument("--width", type=int, default=0, help="part 1: view width (0: refinement.render_width)")
    ap.add_argument("--height", type=int, default=0, help="part 1: view height (0: refinement.render_height)")
    args = ap.parse_args(argv)
    parts = {p.strip() for p in args.parts.split(",")}
    out = {}
    t0 = time.perf_counter()
    if "1" in parts:
        out["part1"] = part1(args)
    if "2" in parts:
        out["part2"] = part2(args)
    if "3" in parts:
        from bench_refinement_shots import part3

        out["part3"] = part3(args, log=lambda m: print(m, flush=True))
    out["wall_s"] = time.perf_counter() - t0
    # Timings on a shared machine depend on what else runs: record it.
    out["load_average_1_5_15_min"] = list(os.getloadavg())
    out["cpu_count"] = os.cpu_count()
    if args.keep_other_parts and Path(args.out).exists():
        # Each part records its own wall time and load; the others stay as they were.
        old = json.loads(Path(args.out).read_text())
        for p in parts:
            old[f"part{p}"] = out[f"part{p}"]
            old[f"part{p}"]["wall_s"] = out["wall_s"]
            old[f"part{p}"]["load_average_1_5_15_min"] = out["load_average_1_5_15_min"]
        out = old
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    summary = {}
    if "1" in parts:
        summary["part1"] = {t: {arm: {k: v for k, v in e.items() if k not in ("per_refinement_seed", "final_cos")}
                                for arm, e in entry.items() if isinstance(e, dict) and "runs" in e}
                            for t, entry in out["part1"]["study"].items()}
    if "2" in parts:
        p2 = out["part2"]
        summary["part2"] = {
            "final_regret_median": {k: v["final_regret_median"] for k, v in p2["problems"].items()},
            "overhead_ms_per_iter": {k: v["overhead_ms_per_iter"] for k, v in p2["problems"].items()},
            "overhead_cpu_ms_per_iter": {k: v["overhead_cpu_ms_per_iter"] for k, v in p2["problems"].items()},
            **{k: p2[k] for k in ("fit_ms", "overhead_ms_by_comparisons", "targets")},
        }
    if "3" in parts:
        summary["part3"] = out["part3"]["summary"]
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
