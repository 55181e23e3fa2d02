"""Benchmark of the preference GP: our numpy GP against BoTorch's PairwiseGP.

Both use the same trust-region candidates and the same incumbent-vs-
Thompson-sample duel (PairwiseLogitLikelihood on BoTorch's side), on a 4-D
pose utility and on Hartmann-6, with logistic comparison noise calibrated
to 20% wrong answers near the optimum.  Reports regret per comparison,
per-iteration overhead at fixed hyperparameters (wall and CPU time),
evidence-fit time, and overhead against the number of comparisons; writes
analysis/figures/refinement/regret_vs_botorch.png.

    OMP_NUM_THREADS=1 python analysis/bench_refinement_gp.py
    python analysis/bench_refinement_gp.py --seeds 2 --out /tmp/gp.json
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import gc
import json
import sys
import time
from pathlib import Path


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_threads import pin_threads_from_argv

    pin_threads_from_argv()

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.refinement.dts import choose_challenger, dueling_thompson_refine  # noqa: E402
from acdc_drake.refinement.gp import KernelParams, PreferenceGP, ProductKernel  # noqa: E402
from acdc_drake.refinement.spaces import EuclideanSpace, YawPoseSpace  # noqa: E402
from acdc_drake.refinement.trust_region import TrustRegionSampler  # noqa: E402
from provenance import finish, start  # noqa: E402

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


def compare_with_botorch(args) -> dict:
    import torch
    import warnings

    torch.set_num_threads(args.threads)
    warnings.filterwarnings("ignore")  # BoTorch's input-scaling advisories
    result = {"threads": args.threads, "seeds": args.seeds, "comparisons": args.iterations, "problems": {}}
    for name in ("pose4d", "hartmann6"):
        problem = make_problem(name)
        tau = calibrate_noise(problem)
        print(f"{name}: noise temperature {tau:.4g} (20% wrong near the optimum)", flush=True)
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
    print("overhead by number of comparisons (pose4d)", flush=True)
    result["overhead_ms_by_comparisons"] = overhead_by_comparisons(pose, args.by_comparisons, tau)
    print("evidence fit times (pose4d)", flush=True)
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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "analysis" / "bench_refinement_gp.json"), help="JSON file for the results")
    ap.add_argument("--threads", type=int, default=1, help="BLAS/torch threads for both GPs")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--iterations", type=int, default=100)
    ap.add_argument("--fit-seeds", type=int, default=4)
    ap.add_argument("--by-comparisons", type=int, nargs="+", default=[25, 50, 100, 200, 400])
    args = ap.parse_args(argv)
    prov = start()
    out = compare_with_botorch(args)
    out["provenance"] = finish(prov)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    summary = {
        "final_regret_median": {k: v["final_regret_median"] for k, v in out["problems"].items()},
        "overhead_ms_per_iter": {k: v["overhead_ms_per_iter"] for k, v in out["problems"].items()},
        "overhead_cpu_ms_per_iter": {k: v["overhead_cpu_ms_per_iter"] for k, v in out["problems"].items()},
        **{k: out[k] for k in ("fit_ms", "overhead_ms_by_comparisons", "targets")},
    }
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
