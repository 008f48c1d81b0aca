"""The objective of a candidate coder ``(R, L)``: its constants in floats and the score to maximise.

Layer: ``model`` (floats), above :mod:`model.control.conditions`,
:mod:`model.control.transforms` and :mod:`model.design.problem`.  The search
(:mod:`model.design.search`) maximises :func:`objective_value`; the certificate
(:mod:`model.design.certificate`) re-ranks its candidates with the independent
:func:`model.control.conditions.scheme_constants`.

Objectives
----------
``nu_d``
    maximise the ``nu_d`` bound at the given ``N`` (and ``nu_f``, general schemes):
    ``log(1/θ)/log(θ_a/θ) - log(θ_0/θ)/log(θ_a/θ) nu_f``;
``N``
    minimise the quantization level ``N`` that meets given ``(nu_d, nu_f)``; the
    search minimises the real critical level ``N*`` (the condition holds exactly for
    ``N > N*``) and the result is the least integer (odd with zoom-out) proven to work;
``nu_f``
    maximise the ``nu_f`` bound at given ``N`` and ``nu_d`` (general schemes):
    ``(intercept - nu_d) / (-slope)``, at most ``min(0.5, 1 - nu_d)``.

Each scheme's constraint is part of the objective: ``eq:R_ALC_cond``
(``||R X R^-1|| < 1``) for the contractive schemes, ``eq:N_cond`` always; an
infeasible ``R`` gets a penalty that measures the violation (continuous at the
boundary), so a local search walks into the feasible set.  For the general schemes
``rho = varrho(X)`` (the paper's choice) and ``M_0``, ``M`` are the sups of
``eq:normcond_all`` (from the eigendecomposition of ``X``, like
:func:`model.control.conditions.norm_sup`).

The smooth surrogate of the ``lbfgsb-smooth`` search replaces ``|x|`` by
``sqrt(x^2 + delta^2)`` and the max over rows (and over ``l`` in the sups) by a
log-sum-exp with temperature ``tau``; :func:`_smooth_gradient` is its analytic gradient
for the contractive schemes.

References
----------
``eq:normcond_all``, ``eq:theta_def_all``, ``thm:state_conv`` (``eq:N_cond``,
``eq:DoS_cond``), ``sec:Choice_of_R``, ``eq:R_ALC_cond``, ``coro:simle_case``
(``eq:N_cond_coro``, ``eq:DoS_cond_coro``).

Examples
--------
>>> from verify.systems.files import load_system
>>> from model.design.problem import design_problem
>>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71)
>>> round(paper_value(p), 4)
0.1064
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from model.control.conditions import NormSup, SchemeConstants, scheme_constants
from model.control.transforms import Transform, closed_loop_matrices, inf_norm, user_transform
from model.design.problem import DesignProblem
from verify.runtime.errors import BudgetExhausted, DesignError

__all__ = [
    "objective_value",
    "paper_constants",
    "paper_value",
]

_SUP_RTOL = 1e-13
_MAX_SUP_TERMS = 400
_INFEASIBLE = -100.0


def _smooth_max(v: np.ndarray, tau: float) -> float:
    s = tau * max(float(np.mean(np.abs(v))), 1e-300)
    m = float(np.max(v))
    return m + s * math.log(float(np.sum(np.exp((v - m) / s))))


def _norm_smooth(M: np.ndarray, tau: float, delta: float) -> float:
    r = np.sqrt(np.abs(M) ** 2 + delta ** 2).sum(axis=1)
    return _smooth_max(r, tau)


class _Spectral:
    """Eigendecomposition of ``X`` for the sups ``sup_l ||R X^l Y|| / rho^l`` (floats)."""

    def __init__(self, X: np.ndarray):
        mu, V = np.linalg.eig(X)
        if not np.all(np.isfinite(mu)):
            raise DesignError("X has non-finite eigenvalues")
        self.rho = float(np.max(np.abs(mu)))
        if not self.rho > 0:
            raise DesignError("varrho(X) = 0: choose rho explicitly")
        W = np.linalg.inv(V)
        # unit-norm columns: |V| <= 1, so a huge V^-1 means no well-conditioned eigenbasis
        if not np.all(np.isfinite(W)) or np.abs(W).max() > 1e12:
            raise DesignError("X has no well-conditioned eigenvector basis")
        self.V, self.W = V, W
        mus = mu / self.rho
        a = np.abs(mus)
        self.dom = [i for i in range(len(mu)) if a[i] > 1 - 1e-9]
        sub = [a[i] for i in range(len(mu)) if i not in self.dom]
        r2 = max(sub) if sub else 0.0
        m = 1 if r2 == 0 else int(math.ceil(math.log(_SUP_RTOL) / math.log(r2)))
        self.m = max(1, min(m, _MAX_SUP_TERMS))
        self.powers = mus[None, :] ** np.arange(self.m)[:, None]
        self.pair = (len(self.dom) == 2 and abs(mus[self.dom[0]].imag) > 1e-12)

    def sup(self, R: np.ndarray, Y: np.ndarray, smooth: tuple[float, float] | None) -> float:
        RV = R @ self.V
        WY = self.W @ Y
        T = np.einsum("ik,lk,kj->lij", RV, self.powers, WY)
        if smooth is None:
            terms = np.abs(T).sum(axis=2).max(axis=1)
        else:  # _norm_smooth of every T[l] at once
            tau, delta = smooth
            rows = np.sqrt(np.abs(T) ** 2 + delta ** 2).sum(axis=2)
            scale = tau * np.maximum(rows.mean(axis=1), 1e-300)
            top = rows.max(axis=1)
            terms = top + scale * np.log(np.exp((rows - top[:, None]) / scale[:, None]).sum(axis=1))
        if len(self.dom) == 1:
            i = self.dom[0]
            limit = inf_norm(np.outer(RV[:, i], WY[i]))
        elif self.pair and WY.shape[1] <= 12:
            # sup over the phase of ||2 Re(e^{i psi} G)||, G = u w^T: max_s |sum_k s_k 2 w_k| max|u|
            i = self.dom[0]
            k = WY.shape[1]
            # one output (k = 1): a single empty sign vector, S = [2 w_0]
            signs = np.array(list(itertools.product((1.0, -1.0), repeat=k - 1)),
                             dtype=float).reshape(2 ** (k - 1), k - 1)
            S = 2 * WY[i, 0] + signs @ (2 * WY[i, 1:])
            limit = float(np.max(np.abs(RV[:, i]))) * float(np.max(np.abs(S)))
        else:
            limit = sum(inf_norm(np.outer(RV[:, i], WY[i])) for i in self.dom)
        if smooth is None:
            return max(float(terms.max()), limit)
        return _smooth_max(np.append(terms, limit), smooth[0])


class _Evaluator:
    """The constants of a candidate ``(R, L)`` as a :class:`SchemeConstants` (floats, fast)."""

    def __init__(self, problem: DesignProblem):
        self.p = problem
        self._fixed = None if problem.free_L else self._matrices(problem.gains.L)

    def _matrices(self, L: np.ndarray):
        g = self.p.gains
        if self.p.origin:
            cl = closed_loop_matrices(g.A, g.B, g.C, g.K, L)
            X, Xa, Lx, Cx = cl["A_cl"], cl["A_op"], cl["L_cl"], cl["C_cl"]
        else:
            X, Xa, Lx, Cx = g.A - L @ g.C, g.A, L, g.C
        spectral = None
        if self.p.general:
            spectral = _Spectral(X)
        return X, Xa, Lx, Cx, spectral

    def constants(self, R: np.ndarray, L: np.ndarray | None = None,
                  smooth: tuple[float, float] | None = None) -> SchemeConstants | None:
        """None when ``R`` is (numerically) singular or ``X`` is not usable."""
        if not np.all(np.isfinite(R)):
            return None
        try:
            mats = self._fixed if self._fixed is not None else self._matrices(L)
        except (DesignError, np.linalg.LinAlgError):
            return None
        X, Xa, Lx, Cx, spectral = mats
        try:
            Ri = np.linalg.inv(R)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(Ri)) or np.abs(Ri).max() * np.abs(R).max() > 1e13:
            return None
        nrm = inf_norm if smooth is None else (lambda M: _norm_smooth(M, *smooth))
        theta_a = nrm(R @ Xa @ Ri)
        cr = nrm(Cx @ Ri)
        rl = nrm(R @ Lx)
        rxr = nrm(R @ X @ Ri)
        norms = {"CR_inv": cr, "RL": rl, "RXR_inv": rxr}
        T = Transform(R=R, R_inv=Ri, kind="user", target="design")
        common = dict(scheme=self.p.scheme, label=self.p.label, theta_a=theta_a, CR_inv_norm=cr,
                      transform=T, norms=norms)
        if not self.p.general:
            return SchemeConstants(M0=1.0, rho=rxr, M=rl, **common)
        rho = spectral.rho
        if not rho < 1:
            return None
        M0 = spectral.sup(R, Ri, smooth)
        M = spectral.sup(R, Lx, smooth)
        sup = lambda v: NormSup(value=v, ell=None, limit=v, terms=spectral.m, tail_bound=0.0,
                                method="design")
        return SchemeConstants(M0=M0, rho=rho, M=M, M0_sup=sup(M0), M_sup=sup(M), **common)


def _smooth_norm_grad(M: np.ndarray, tau: float, delta: float) -> tuple[float, np.ndarray]:
    """:func:`_norm_smooth` of a real matrix and its gradient with respect to ``M``."""
    A = np.sqrt(M * M + delta ** 2)
    r = A.sum(axis=1)
    S = tau * max(float(np.mean(r)), 1e-300)
    m = float(np.max(r))
    e = np.exp((r - m) / S)
    Z = float(e.sum())
    w = e / Z
    value = m + S * math.log(Z)
    # d/dr_i: softmax weight, plus the temperature's dependence on mean(r)
    c = (tau / r.size) * (math.log(Z) - float(np.dot(w, (r - m) / S)))
    return value, (w + c)[:, None] * (M / A)


def _smooth_gradient(ev: "_Evaluator", R: np.ndarray, L: np.ndarray,
                     smooth: tuple[float, float]) -> tuple[float, np.ndarray, np.ndarray] | None:
    """Objective of the smooth surrogate and its gradient in ``(R, L)`` (contractive schemes).

    ``nu_d`` and ``N`` objectives of ``estimate-contractive`` / ``origin-contractive``
    only (None otherwise: the caller falls back to finite differences).  With ``M =
    R X R^-1``: ``dM = dR X R^-1 - M dR R^-1``, so a gradient ``G`` of a norm in ``M``
    pulls back to ``G R^-T X^T - M^T G R^-T``; ``d(R L) = dR L + R dL``;
    ``d(C R^-1) = -C R^-1 dR R^-1``; ``d(A - LC) = -dL C``.
    """
    p = ev.p
    if p.general or p.objective == "nu_f" or np.iscomplexobj(R):
        return None
    try:
        X, Xa, Lx, Cx, _spectral = ev._fixed if ev._fixed is not None else ev._matrices(L)
        Ri = np.linalg.inv(R)
    except (DesignError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(Ri)):
        return None
    tau, delta = smooth
    M1, M2, M3, M4 = R @ Xa @ Ri, Cx @ Ri, R @ Lx, R @ X @ Ri
    theta_a, G1 = _smooth_norm_grad(M1, tau, delta)
    cr, G2 = _smooth_norm_grad(M2, tau, delta)
    rl, G3 = _smooth_norm_grad(M3, tau, delta)
    rr, G4 = _smooth_norm_grad(M4, tau, delta)
    if p.objective == "nu_d":
        N = float(p.N)
        theta = rr + rl * cr / N
        if rr >= 1:  # the penalties of objective_value
            v, ga, gt = -(rr - 1) - 1.0, 0.0, 0.0
            g_rr, g_rl, g_cr = -1.0, 0.0, 0.0
        elif theta >= 1:
            v, ga, gt = -(theta - 1), 0.0, -1.0
        elif theta_a <= theta:
            return None
        else:
            lu, lv = math.log(theta_a), math.log(theta)
            v = -lv / (lu - lv)
            ga, gt = lv / (lu - lv) ** 2 / theta_a, -lu / (lu - lv) ** 2 / theta
        if rr < 1:
            g_rr, g_rl, g_cr = gt, gt * cr / N, gt * rl / N
    else:
        # -log N* = log Delta* - log(M ||CR^-1||), Delta* = theta_a^(-q) - rho (_critical_N)
        nu = float(p.nu_d)
        q = nu / (1 - nu)
        Delta_star = theta_a ** (-q) - rr
        if rr >= 1:
            v, ga, g_rr, g_rl, g_cr = _INFEASIBLE - (rr - 1), 0.0, -1.0, 0.0, 0.0
        elif Delta_star <= 0:
            h = (1 - nu) * math.log(rr) + nu * math.log(theta_a)
            v = _INFEASIBLE - h
            ga, g_rr, g_rl, g_cr = -nu / theta_a, -(1 - nu) / rr, 0.0, 0.0
        else:
            v = -math.log(rl * cr) + math.log(Delta_star)
            ga, g_rr = -q * theta_a ** (-q - 1) / Delta_star, -1.0 / Delta_star
            g_rl, g_cr = -1.0 / rl, -1.0 / cr
    RiT = Ri.T
    gR = (ga * (G1 @ RiT @ Xa.T - M1.T @ G1 @ RiT)
          + g_rr * (G4 @ RiT @ X.T - M4.T @ G4 @ RiT)
          + g_rl * (G3 @ Lx.T)
          - g_cr * (RiT @ Cx.T @ G2 @ RiT))
    off = p.gains.n if p.origin else 0
    H = R.T @ G4 @ RiT
    gL = g_rr * (-H[off:, off:] @ p.gains.C.T) + g_rl * (R.T @ G3)[off:, :]
    return v, gR, gL


def _critical_N(sc: SchemeConstants, nu_d: float, nu_f: float) -> float | None:
    """The real ``N*`` with the DoS condition holding exactly for ``N > N*`` (None: no ``N``).

    The condition ``(1 - ν_d - ν_f) log(ρ + Δ) + ν_f log(M_0 ρ + Δ) + ν_d log θ_a < 0``
    (and ``ρ + Δ < 1``, ``eq:N_cond``) holds exactly for ``Δ < Δ*``; ``N* = M ||CR^-1|| / Δ*``.
    """
    theta_a, rho = sc.theta_a, sc.rho
    M0rho, MC = sc.M0 * sc.rho, sc.M * sc.CR_inv_norm
    if not sc.general:
        nu_f = 0.0
    if not (rho < 1 and MC > 0):
        return None

    def F(Delta: float) -> float:
        return ((1 - nu_d - nu_f) * math.log(rho + Delta) + nu_f * math.log(M0rho + Delta)
                + nu_d * math.log(theta_a))

    if F(0.0) >= 0:
        return None
    if not sc.general or nu_f == 0:
        if nu_d >= 1:
            return None
        Delta_star = theta_a ** (-nu_d / (1 - nu_d)) - rho
    else:
        lo, hi = 0.0, 1.0 - rho
        if F(hi) < 0:
            Delta_star = hi
        else:
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if F(mid) < 0:
                    lo = mid
                else:
                    hi = mid
            Delta_star = lo
    Delta_star = min(Delta_star, 1.0 - rho)
    if not Delta_star > 0:
        return None
    return MC / Delta_star


def objective_value(sc: SchemeConstants | None, problem: DesignProblem) -> float:
    """The objective of a candidate, to be maximised; infeasible candidates score below 0.

    ``nu_d``: the ``nu_d`` bound at ``(N, nu_f)`` (at most 1); ``nu_f``: the ``nu_f``
    bound at ``(N, nu_d)`` (at most ``min(0.5, 1 - nu_d)``); ``N``: ``-log N*``.
    Infeasible: ``-(θ - 1)`` when ``θ >= 1`` (``eq:N_cond`` violated),
    ``-(ρ - 1) - 1`` when ``ρ >= 1`` (``eq:R_ALC_cond`` violated), ``bound - nu_d``
    for ``nu_f``, ``-100 - h_inf`` for ``N`` (``h_inf``: the DoS condition's left side
    as ``N -> infinity``).
    """
    if sc is None:
        return _INFEASIBLE * 10
    nu_f = float(problem.nu_f) if problem.general else 0.0
    if problem.objective == "N":
        if not sc.rho < 1:
            return _INFEASIBLE - (sc.rho - 1)
        n_star = _critical_N(sc, float(problem.nu_d), nu_f)
        if n_star is None:
            nu_d = float(problem.nu_d)
            h = ((1 - nu_d - nu_f) * math.log(sc.rho) + nu_f * math.log(sc.M0 * sc.rho)
                 + nu_d * math.log(sc.theta_a))
            return _INFEASIBLE - max(h, 0.0)
        return -math.log(n_star)
    _theta_a, t0, t = sc.rates(problem.N)
    if not sc.rho < 1:
        return -(sc.rho - 1) - 1.0
    if not t < 1:
        return -(t - 1)
    line = sc.dos_line(problem.N)
    if line is None:  # theta_a <= theta < 1: nu_d does not hurt; the condition at nu_d = 0 decides
        bound = 1.0 if (1 - nu_f) * math.log(t) + nu_f * math.log(t0) < 0 else 0.0
    else:
        bound = min(line[0] + line[1] * nu_f, 1.0)
    if problem.objective == "nu_d":
        return bound
    nu_d = float(problem.nu_d)
    cap = min(0.5, 1 - nu_d)
    if line is None:
        return cap if bound > nu_d else bound - nu_d
    b, s = line
    if b <= nu_d:
        return b - nu_d
    if s >= 0:
        return cap
    return min((b - nu_d) / -s, cap)


def paper_constants(problem: DesignProblem) -> SchemeConstants:
    """The paper's choice: the Section V ``R`` of the scheme with the default gains."""
    g = problem.gains
    return scheme_constants(problem.scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=g.L)


def paper_value(problem: DesignProblem) -> float:
    """:func:`objective_value` of the paper's choice (independent float evaluation)."""
    return objective_value(paper_constants(problem), problem)


def _independent(problem: DesignProblem, R: np.ndarray, L: np.ndarray) -> SchemeConstants | None:
    g = problem.gains
    try:
        T = user_transform(np.real(R), n=problem.size,
                           R_imag=np.imag(R) if np.iscomplexobj(R) and np.any(np.imag(R)) else None)
        return scheme_constants(problem.scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=L, R=T)
    except (DesignError, BudgetExhausted, np.linalg.LinAlgError):
        return None
