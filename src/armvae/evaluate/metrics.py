"""Metrics of docs/method.md §6 as pure numpy functions of factors, codes and trajectories.

Conventions: ``factors`` is (n, K) ground truth, ``codes`` is (n, D) latent means; matrices are
indexed [factor, latent]. Scores follow their papers' direction (docs/method.md §6's metric table).
"""

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sklearn
from scipy.optimize import linear_sum_assignment
from scipy.stats import rankdata
from sklearn.ensemble import ExtraTreesRegressor
from sklearn.metrics import mutual_info_score, r2_score

from ..data.kinematics import forward_kinematics


def gaussian_kl_to_standard(mean: np.ndarray, cov: np.ndarray) -> float:
    """KL(N(mean, cov) || N(0, I)) in closed form; inf if cov is singular."""
    sign, logdet = np.linalg.slogdet(cov)
    if sign <= 0:
        return float("inf")
    return float(0.5 * (np.trace(cov) + mean @ mean - len(mean) - logdet))


def kl_aggregate(codes: np.ndarray) -> float:
    """KL of the Gaussian fitted to the codes (empirical mean, full covariance) to N(0, I)."""
    codes = np.asarray(codes, dtype=np.float64)
    return gaussian_kl_to_standard(codes.mean(axis=0), np.cov(codes, rowvar=False, bias=True))


def abs_correlation(factors: np.ndarray, codes: np.ndarray, method: str = "pearson") -> np.ndarray:
    """|Pearson correlation| of every factor (rows) with every latent (columns), or with
    ``method="spearman"`` that of their ranks (blind to any monotone distortion).

    A constant latent (a collapsed dimension) correlates with nothing: its column is 0.
    """
    if method not in ("pearson", "spearman"):
        raise ValueError(f"unknown correlation {method!r}: expected 'pearson' or 'spearman'")
    f = np.asarray(factors, dtype=np.float64)
    z = np.asarray(codes, dtype=np.float64)
    if method == "spearman":
        f, z = rankdata(f, axis=0), rankdata(z, axis=0)
    f = (f - f.mean(0)) / f.std(0)
    z_std = z.std(0)
    z = np.divide(z - z.mean(0), z_std, out=np.zeros_like(z), where=z_std > 0)
    return np.abs(f.T @ z / len(f))


def mean_corr(corr: np.ndarray, matching: str = "assignment") -> float:
    """Mean matched |correlation| under the optimal one-to-one factor-latent assignment (MCC), or
    with ``matching="best"`` each factor's best latent, a latent serving several factors. The
    mean is over factors: with fewer latents than factors the unmatched factors count 0. (The
    probe reading needs the codes, not their |r| matrix: ``probe_corr``.)"""
    if matching == "best":
        return mean_corr_max(corr)
    if matching != "assignment":
        raise ValueError(f"unknown matching {matching!r}: expected 'assignment' or 'best'")
    rows, cols = linear_sum_assignment(corr, maximize=True)
    return float(corr[rows, cols].sum() / corr.shape[0])


def matched_order(corr: np.ndarray) -> np.ndarray:
    """The latents (columns of a factors x latents |r| matrix) in the order of the factors that
    ``mean_corr``'s optimal assignment matches them to, the unmatched ones after: drawn in this
    order, the matched pairs lie on the diagonal."""
    rows, cols = linear_sum_assignment(corr, maximize=True)
    matched = cols[np.argsort(rows)]
    rest = [j for j in range(corr.shape[1]) if j not in set(matched.tolist())]
    return np.concatenate([matched, rest]).astype(int)


def active_latents(codes: np.ndarray, threshold: float = 0.01) -> np.ndarray:
    """Which latents are active: their variance over the data, Var_x(mu), exceeds ``threshold``
    (the active-unit criterion of Burda et al. 2016). A latent the encoder leaves almost constant
    carries nothing the decoder can use, whatever its correlation with a factor."""
    return np.asarray(codes, dtype=np.float64).var(axis=0) > threshold


def mean_corr_active(corr: np.ndarray, active: np.ndarray, matching: str = "assignment") -> float:
    """``mean_corr`` with the inactive latents' correlations counted as 0: a model cannot score
    with latents it does not use."""
    return mean_corr(np.where(active[np.newaxis, :], corr, 0.0), matching)


def channel_mae(trajectories: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Mean absolute error per channel of (n, T, D) trajectories, accumulated in float64 (a
    float32 mean over two strided axes loses several per cent at 100,000 trajectories)."""
    return np.abs(trajectories - truth).mean(axis=(0, 1), dtype=np.float64)


def mean_corr_max(corr: np.ndarray) -> float:
    """Mean over factors of the best |correlation| any latent reaches (latents may repeat)."""
    return float(corr.max(axis=1).mean())


def prediction_corr(predictions: np.ndarray, factors: np.ndarray) -> np.ndarray:
    """|Pearson r| of each factor with its prediction, columns paired (n, K) with (n, K); 0 for
    a constant prediction, which predicts nothing."""
    return np.diag(abs_correlation(factors, predictions))


def linear_probe(
    train_codes: np.ndarray, train_factors: np.ndarray, test_codes: np.ndarray
) -> np.ndarray:
    """Each factor predicted from the test codes by a least-squares linear regression (with an
    intercept) fitted on the training codes: (n_test, K)."""
    design = np.column_stack([np.asarray(train_codes, dtype=np.float64), np.ones(len(train_codes))])
    weights, *_ = np.linalg.lstsq(design, np.asarray(train_factors, dtype=np.float64), rcond=None)
    test = np.asarray(test_codes, dtype=np.float64)
    return test @ weights[:-1] + weights[-1]


def probe_corr(
    train_codes: np.ndarray,
    train_factors: np.ndarray,
    test_codes: np.ndarray,
    test_factors: np.ndarray,
) -> np.ndarray:
    """The "predicted against ground truth" reading of a mean correlation: per factor, |Pearson
    r| on the test codes between the factor and its linear probe's prediction (``linear_probe``).
    Invariant to any invertible linear map of the codes; its mean over factors is ``probe_corr``
    and its square the share of a factor's variance the code explains linearly."""
    return prediction_corr(linear_probe(train_codes, train_factors, test_codes), test_factors)


def discretize(x: np.ndarray, bins: int) -> np.ndarray:
    """Each column into ``bins`` equal-width bins over its own range (as disentanglement_lib)."""
    out = np.zeros(x.shape, dtype=np.int64)
    for j, column in enumerate(np.asarray(x).T):
        edges = np.histogram_bin_edges(column, bins)
        out[:, j] = np.digitize(column, edges[1:-1])
    return out


def mig(factors: np.ndarray, codes: np.ndarray, bins: int = 20) -> float:
    """Mutual information gap: per factor, the gap between the two latents that inform it most,
    over the factor's entropy; averaged over factors (both sides histogram-binned)."""
    f, z = discretize(factors, bins), discretize(codes, bins)

    def information(a: np.ndarray, b: np.ndarray) -> float:
        # scikit-learn's mutual information of the bins' contingency table, counted here with
        # one bincount (its own label checks cost 30 times the computation)
        table = np.bincount(a * bins + b, minlength=bins * bins).reshape(bins, bins)
        return mutual_info_score(None, None, contingency=table)

    mi = np.array([[information(fk, zj) for zj in z.T] for fk in f.T])
    entropy = np.array([information(fk, fk) for fk in f.T])
    top = np.sort(mi, axis=1)[:, ::-1]
    return float(np.mean((top[:, 0] - top[:, 1]) / entropy))


def sap(corr: np.ndarray) -> float:
    """Separated attribute predictability, continuous form, of a factors x latents |correlation|
    matrix: per factor, the gap between the two largest squared correlations with a latent;
    averaged over factors."""
    top = np.sort(np.asarray(corr) ** 2, axis=1)[:, ::-1]
    return float(np.mean(top[:, 0] - top[:, 1]))


def _entropy_weights(p: np.ndarray, axis: int) -> np.ndarray:
    """1 - entropy (base = number of outcomes) of ``p`` normalised along ``axis``; 0 where ``p``
    is all zero there (a latent or factor with no importance is not disentangled)."""
    total = p.sum(axis=axis, keepdims=True)
    q = np.divide(p, total, out=np.zeros_like(p), where=total > 0)
    logs = np.log(np.where(q > 0, q, 1.0)) / np.log(p.shape[axis])
    return np.where(total.squeeze(axis) > 0, 1.0 + (q * logs).sum(axis=axis), 0.0)


@dataclass(frozen=True)
class TreeProbe:
    """An extra-trees regressor per factor, fitted on training codes: what DCI reads, and a
    non-linear probe of the codes besides the linear one."""

    importance: np.ndarray  # R[latent, factor]: the regressors' feature importances
    predictions: np.ndarray  # (n_test, K): each factor predicted from the test codes


def tree_probe(
    train_factors: np.ndarray,
    train_codes: np.ndarray,
    test_codes: np.ndarray,
    trees: int = 50,
    seed: int = 0,
) -> TreeProbe:
    """Fit one extra-trees regressor (depth 8) per factor and predict the test codes' factors.

    scikit-learn checks an estimator's parameters on every fit; these are fixed here, so the
    check, a part of every fit's time that changes nothing, is skipped."""
    importance = np.zeros((train_codes.shape[1], train_factors.shape[1]))
    predictions = np.zeros((len(test_codes), train_factors.shape[1]))
    with sklearn.config_context(skip_parameter_validation=True):
        for k in range(train_factors.shape[1]):
            model = ExtraTreesRegressor(n_estimators=trees, max_depth=8, random_state=seed)
            model.fit(train_codes, train_factors[:, k])
            importance[:, k] = model.feature_importances_
            predictions[:, k] = model.predict(test_codes)
    return TreeProbe(importance, predictions)


def dci(
    train_factors: np.ndarray,
    train_codes: np.ndarray,
    test_factors: np.ndarray,
    test_codes: np.ndarray,
    trees: int = 50,
    seed: int = 0,
) -> dict:
    """DCI (Eastwood & Williams 2018) with an extra-trees regressor per factor."""
    return dci_scores(tree_probe(train_factors, train_codes, test_codes, trees, seed), test_factors)


def dci_scores(probe: TreeProbe, test_factors: np.ndarray) -> dict:
    """DCI of fitted regressors. Disentanglement: 1 - entropy of each latent's importance over
    factors, weighted by the latent's share of the total importance. Completeness: 1 - entropy of
    each factor's importance over latents, averaged. Informativeness: mean R^2 of the regressors
    on held-out codes (1 is perfect)."""
    importance = probe.importance
    r2 = [
        r2_score(f, p) for f, p in zip(np.asarray(test_factors).T, probe.predictions.T, strict=True)
    ]
    total = importance.sum()  # 0 where no code informs any regressor (constant codes)
    weights = importance.sum(axis=1) / total if total > 0 else np.zeros(len(importance))
    return {
        "dci_disentanglement": float((_entropy_weights(importance, axis=1) * weights).sum()),
        "dci_completeness": float(_entropy_weights(importance, axis=0).mean()),
        "dci_informativeness": float(np.mean(r2)),
    }


def kinematic_error(
    trajectories: np.ndarray, channels: Sequence[str], link_lengths: Sequence[float]
) -> float:
    """Mean distance (metres) between the decoded end-effector position and forward kinematics of
    the decoded joint angles, over trajectories and timesteps; 0 for real data.

    ``trajectories`` (..., T, D) are in physical units; only the observed coordinates are compared
    (x and y in the 2d variant).
    """
    channels = list(channels)
    column = {name: trajectories[..., channels.index(name)] for name in channels}
    fk = dict(
        zip(
            "xyz",
            forward_kinematics(column["q1"], column["q2"], column["q3"], link_lengths),
            strict=True,
        )
    )
    gaps = [column[c] - fk[c] for c in "xyz" if c in column]
    return float(np.sqrt(sum(g.astype(np.float64) ** 2 for g in gaps)).mean())


def traversal_score(paths: np.ndarray) -> float:
    """Score s = std / max of one latent's traversal (docs/method.md §6).

    ``paths`` (V, T, C) are the end-effector paths decoded at the V traversal values, in metres:
    the spread across the values (std over V, averaged over timesteps and coordinates) divided by
    the largest absolute coordinate of any of the paths. A latent that moves nothing scores 0.
    """
    return float(paths.std(axis=0, dtype=np.float64).mean() / np.abs(paths).max())
