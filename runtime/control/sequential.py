"""Sequential change detection on a detector residual (numpy only): CUSUM and GLR per joint, and a
joint-combined Mahalanobis GLR.

The residual r (N, n) N m (eps = tau_a - tau_d of eq. 10-11 / 15-16, or De Luca's momentum residual) is
first whitened with the statistics of collision-free calibration runs (`Whitener`):
    z_t = (r_t - mu - sum_j A_j (r_{t-j} - mu)) / s              (n,) dimensionless
with an AR(p) model per joint (p = 0: z = (r - mu) / sigma, the scaling of the paper's rule, eq. 13-14).
A contact is a change of the mean of z. Tests, for a design shift delta (in units of the whitened sigma):

  CUSUM (Page 1954), per joint and sign, reference value nu = delta / 2:
      g+_t = max(0, g+_{t-1} + z_t - nu),  g-_t = max(0, g-_{t-1} - z_t - nu),  alarm when g > h.
  GLR (Lorden 1971; Willsky & Jones 1976), per joint, unknown shift, windows w in a geometric set <= W:
      G_t = max_w (S_t - S_{t-w})^2 / (2 w),  S = cumsum(z),  alarm when G > h.
  Mahalanobis GLR (joint-combined), unknown shift vector, x_t = L^-1 (r_t - mu) (Sigma = L L^T from
  calibration, so x ~ N(0, I)):   M_t = max_w ||X_t - X_{t-w}||^2 / (2 w),  X = cumsum(x);  w = 1 gives
  the instantaneous Mahalanobis distance d_t^2 / 2.

Design from an average run length (ARL, steps between false alarms on white noise) of the whole
detector: with m parallel one-sided statistics each gets ARL m x ARL_target (their alarms are nearly
independent, so the first of them comes m times sooner). CUSUM: Siegmund's approximation (1985),
    ARL(h, nu, mu) ~ (exp(-2 D b) + 2 D b - 1) / (2 D^2),  D = mu - nu,  b = h + 1.166,
which gives ARL0 (mu = 0) and the delay for a step of mu sigma (ARL1; ~ (h + 1.166) / (mu - nu) for large h).
GLR: a union bound over the windows, P(alarm at a step) <= L P(chi^2_d > 2 h), so ARL >= 1 / that
(conservative: the tests are tested on white noise against both).

Streaming classes (`Cusum`, `Glr`, `MahalanobisGlr`): update(r) -> bool, latched like detectors.ThresholdRule;
offline functions (`cusum_stat`, `glr_stat`, `mahalanobis_stat`, `alarm_events`) for logged residuals.
"""

from __future__ import annotations

import math

import numpy as np

SIEGMUND = 1.166          # Siegmund's correction: the CUSUM overshoots h by ~ 0.583 sigma on each side


# --- design ----------------------------------------------------------------------------------------

def siegmund_arl(h: float, nu: float, mu: float = 0.0) -> float:
    """Average run length (steps) of a one-sided CUSUM max(0, g + z - nu) > h, z ~ N(mu, 1) iid."""
    b = h + SIEGMUND
    D = mu - nu
    if abs(D) < 1e-9:
        return b * b
    return (math.exp(-2.0 * D * b) + 2.0 * D * b - 1.0) / (2.0 * D * D)


def cusum_threshold(arl: float, nu: float) -> float:
    """h (>= 0) whose in-control ARL (Siegmund) is `arl` steps for reference value nu > 0."""
    if arl <= 1 or nu <= 0:
        raise ValueError(f"need arl > 1 and nu > 0, got {arl}, {nu}")
    lo, hi = 0.0, 1.0
    while siegmund_arl(hi, nu) < arl:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if siegmund_arl(mid, nu) < arl else (lo, mid)
    return 0.5 * (lo + hi)


def cusum_delay(h: float, nu: float, shift: float) -> float:
    """Expected steps to alarm (from g = 0) for a step of `shift` sigma (Siegmund's ARL1)."""
    return siegmund_arl(h, nu, shift)


def chi2_sf(x: float, d: int) -> float:
    """P(chi^2_d > x) for integer d >= 1 (closed form; no scipy)."""
    if x <= 0:
        return 1.0
    h = 0.5 * x
    if d % 2 == 0:
        term, s = 1.0, 1.0
        for k in range(1, d // 2):
            term *= h / k
            s += term
        return math.exp(-h) * s
    s = math.erfc(math.sqrt(h))
    term = math.sqrt(h) * 2.0 / math.sqrt(math.pi)
    acc = 0.0
    for k in range(1, (d + 1) // 2):
        acc += term
        term *= h / (k + 0.5)
    return s + math.exp(-h) * acc


def windows(max_window: int) -> np.ndarray:
    """The GLR's window lengths: 1, 2, 3, 4, 6, 8, 11, 16, ... (ratio ~ sqrt 2) up to max_window steps."""
    w, out = 1.0, set()
    while w <= max_window:
        out.add(int(round(w)))
        w *= math.sqrt(2.0)
    out.add(int(max_window))
    return np.array(sorted(out), dtype=int)


def glr_threshold(arl: float, dim: int, n_windows: int) -> float:
    """h with L P(chi^2_dim > 2 h) = 1 / arl (union bound over L windows; true ARL is larger)."""
    target = 1.0 / (arl * n_windows)
    lo, hi = 0.0, 1.0
    while chi2_sf(2 * hi, dim) > target:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if chi2_sf(2 * mid, dim) > target else (lo, mid)
    return 0.5 * (lo + hi)


def arl_steps(fa_per_hour: float, dt: float) -> float:
    """ARL in steps of a false-alarm rate (alarms per hour) at control period dt s."""
    return 3600.0 / (fa_per_hour * dt)


# --- whitening -------------------------------------------------------------------------------------

class Whitener:
    """Per-joint AR(p) whitening with calibration statistics: z_t = (e_t - sum_j A[:, j] e_{t-j}) / s,
    e = r - mu. mu (n,) N m, A (n, p), s (n,) N m (innovation sigma), Sigma (n, n) N m^2 the covariance of
    the innovations across joints (for the Mahalanobis statistic)."""

    def __init__(self, mu, s, A=None, Sigma=None):
        self.mu = np.asarray(mu, float)
        n = self.mu.shape[0]
        self.s = np.asarray(s, float)
        self.A = np.zeros((n, 0)) if A is None else np.asarray(A, float).reshape(n, -1)
        self.Sigma = np.diag(self.s**2) if Sigma is None else np.asarray(Sigma, float)
        if np.any(self.s <= 0) or not np.all(np.isfinite(self.s)):
            raise ValueError(f"innovation sigma must be positive and finite, got {self.s}")
        # Mahalanobis on innovations scaled to unit sigma: correlation matrix of z
        corr = self.Sigma / np.outer(self.s, self.s)
        self.L_inv = np.linalg.inv(np.linalg.cholesky(corr))
        self._hist = np.zeros((self.A.shape[1], n))   # last p values of e, newest first

    @property
    def p(self) -> int:
        return self.A.shape[1]

    def to_dict(self) -> dict:
        return {"mu": self.mu.tolist(), "s": self.s.tolist(), "A": self.A.tolist(), "Sigma": self.Sigma.tolist()}

    @classmethod
    def from_dict(cls, d) -> Whitener:
        return cls(d["mu"], d["s"], d.get("A"), d.get("Sigma"))

    def reset(self):
        self._hist[:] = 0.0

    def update(self, r) -> np.ndarray:
        """(n,) z of one residual sample (n,)."""
        e = np.asarray(r, float) - self.mu
        z = e.copy()
        if self.p:
            z -= np.einsum("ij,ji->i", self.A, self._hist)
            self._hist[1:] = self._hist[:-1]
            self._hist[0] = e
        return z / self.s

    def apply(self, r) -> np.ndarray:
        """(N, n) z of a residual stream (N, n); the first p samples use zeros for the missing past."""
        e = np.asarray(r, float) - self.mu
        z = e.copy()
        for j in range(self.p):
            z[j + 1:] -= self.A[:, j] * e[:-(j + 1)]
        return z / self.s


def fit_whitener(runs, p: int = 0) -> Whitener:
    """Whitener from collision-free residual streams (list of (N_k, n) arrays): pooled mean, per-joint AR(p)
    by least squares (Yule-Walker normal equations on the pooled lagged products), innovation covariance."""
    runs = [np.asarray(r, float) for r in runs if len(r) > p + 1]
    mu = np.concatenate(runs).mean(axis=0)
    n = mu.shape[0]
    A = np.zeros((n, p))
    for i in range(n):
        if p == 0:
            break
        X = np.concatenate([np.column_stack([r[p - j - 1:len(r) - j - 1, i] - mu[i] for j in range(p)])
                            for r in runs])
        y = np.concatenate([r[p:, i] - mu[i] for r in runs])
        A[i] = np.linalg.lstsq(X, y, rcond=None)[0]
    w = Whitener(mu, np.ones(n), A)
    innov = np.concatenate([w.apply(r)[p:] for r in runs])      # s = 1: raw innovations, N m
    Sigma = np.cov(innov, rowvar=False).reshape(n, n)
    return Whitener(mu, np.sqrt(np.diag(Sigma)), A, Sigma)


# --- offline statistics ----------------------------------------------------------------------------

def cusum_stat(z, nu, dead=None) -> np.ndarray:
    """(N, n) max(g+, g-) of the two-sided CUSUM of z (N, n) from g = 0 at step 0 (Lindley recursion as
    S_t - min_{j<=t} S_j, S = cumsum(z - nu), vectorised). `dead` (N, n) or None: a dead zone subtracted
    from |z| first (the reversal band in sigma units)."""
    z = np.asarray(z, float)
    zp, zm = z, -z
    if dead is not None:
        zp, zm = z - dead, -z - dead
    out = None
    for x in (zp, zm):
        S = np.cumsum(x - nu, axis=0)
        g = S - np.minimum(np.minimum.accumulate(S, axis=0), 0.0)
        out = g if out is None else np.maximum(out, g)
    return out


def _window_stat(Z, ws) -> np.ndarray:
    """max over w in ws of ||Z_t - Z_{t-w}||^2 / (2 w) with Z (N + 1, d) cumulative sums (Z_0 = 0);
    windows longer than t use Z_0. Returns (N,)."""
    N = len(Z) - 1
    best = np.zeros(N)
    t = np.arange(1, N + 1)
    for w in ws:
        j = np.maximum(t - w, 0)
        d = Z[t] - Z[j]
        best = np.maximum(best, (d * d).sum(axis=1) / (2.0 * (t - j)))
    return best


def glr_stat(z, max_window: int) -> np.ndarray:
    """(N, n) per-joint GLR max_w (S_t - S_{t-w})^2 / (2 w) of z (N, n), windows `windows(max_window)`."""
    z = np.asarray(z, float)
    ws = windows(max_window)
    S = np.vstack([np.zeros((1, z.shape[1])), np.cumsum(z, axis=0)])
    return np.column_stack([_window_stat(S[:, [i]], ws) for i in range(z.shape[1])])


def mahalanobis_stat(z, L_inv, max_window: int) -> np.ndarray:
    """(N,) joint-combined GLR on x = L^-1 z (unit covariance): max_w ||X_t - X_{t-w}||^2 / (2 w)."""
    x = np.asarray(z, float) @ np.asarray(L_inv, float).T
    X = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0)])
    return _window_stat(X, windows(max_window))


def first_crossing(stat, h, start: int = 0) -> int | None:
    """First step >= start where stat (N,) or (N, n) exceeds h (any column), or None."""
    s = np.asarray(stat)
    over = s > h if s.ndim == 1 else (s > h).any(axis=1)
    hit = np.flatnonzero(over[start:])
    return int(hit[0]) + start if hit.size else None


def alarm_events(stat_fn, N: int, h: float, arm: int = 0, refractory: int = 0, stop: int | None = None) -> list:
    """Alarms of a restarted sequential test over steps [arm, stop): the statistic is (re)started from 0 at
    `arm` and `refractory` steps after each alarm. stat_fn(a, b) -> the statistic (b - a,) or (b - a, n) of
    steps a..b-1 started at a. Returns the alarm step indices."""
    stop = N if stop is None else min(stop, N)
    out, a = [], arm
    while a < stop:
        k = first_crossing(stat_fn(a, stop), h)
        if k is None:
            break
        out.append(a + k)
        a = a + k + max(refractory, 1)
    return out


# --- streaming -------------------------------------------------------------------------------------

class _Latch:
    detected = False
    stat = 0.0

    def _latch(self, over: bool) -> bool:
        if over:
            self.detected = True
        return self.detected


class Cusum(_Latch):
    """Two-sided CUSUM per joint on the whitened residual; update(r, dead=None) -> bool (latched).
    h, nu in whitened sigma units; `dead` (n,) optional dead zone in sigma units (reversal band)."""

    def __init__(self, whitener: Whitener, h, nu):
        self.w = whitener
        n = whitener.mu.shape[0]
        self.h = np.broadcast_to(np.asarray(h, float), (n,)).copy()
        self.nu = np.broadcast_to(np.asarray(nu, float), (n,)).copy()
        self.gp, self.gm = np.zeros(n), np.zeros(n)

    @classmethod
    def design(cls, whitener: Whitener, arl: float, shift: float) -> Cusum:
        """For an ARL of the whole detector (steps) and a design shift (sigma): nu = shift / 2, each of the
        2 n one-sided statistics at 2 n x arl."""
        n = whitener.mu.shape[0]
        nu = shift / 2.0
        return cls(whitener, cusum_threshold(2 * n * arl, nu), nu)

    def reset(self):
        self.gp[:] = 0.0
        self.gm[:] = 0.0
        self.detected = False
        self.w.reset()

    def update(self, r, dead=None) -> bool:
        z = self.w.update(r)
        d = 0.0 if dead is None else dead
        self.gp = np.maximum(0.0, self.gp + z - d - self.nu)
        self.gm = np.maximum(0.0, self.gm - z - d - self.nu)
        g = np.maximum(self.gp, self.gm)
        self.stat = float((g / self.h).max())
        return self._latch(bool((g > self.h).any()))


class _Windows:
    """Cumulative sums of the last max(windows) + 1 samples (ring buffer): the window sums S_t - S_{t-w}."""

    def __init__(self, ws, dim: int):
        self.ws = ws
        self.buf = np.zeros((int(ws[-1]) + 1, dim))
        self.k = 0

    def push(self, x):
        """Add x (dim,); yield (w, S_t - S_{t-w}) for every window (w capped at the samples seen)."""
        L = len(self.buf)
        S = self.buf[(self.k - 1) % L] + x if self.k else np.array(x, float)
        self.buf[self.k % L] = S
        self.k += 1
        for w in self.ws:
            w = min(int(w), self.k)
            yield w, (S - self.buf[(self.k - 1 - w) % L]) if self.k - 1 - w >= 0 else S

    def reset(self):
        self.buf[:] = 0.0
        self.k = 0


class Glr(_Latch):
    """Per-joint windowed GLR (unknown shift) on the whitened residual; update(r) -> bool (latched).
    h in units of the log-likelihood ratio; windows `windows(max_window)` steps."""

    def __init__(self, whitener: Whitener, h: float, max_window: int):
        self.w = whitener
        self.h = float(h)
        self.win = _Windows(windows(max_window), whitener.mu.shape[0])

    @classmethod
    def design(cls, whitener: Whitener, arl: float, max_window: int) -> Glr:
        """n per-joint statistics, each at n x arl (union bound over the windows, glr_threshold)."""
        n = whitener.mu.shape[0]
        return cls(whitener, glr_threshold(n * arl, 1, len(windows(max_window))), max_window)

    def reset(self):
        self.win.reset()
        self.w.reset()
        self.detected = False

    def update(self, r) -> bool:
        g = 0.0
        for w, d in self.win.push(self.w.update(r)):
            g = np.maximum(g, d * d / (2.0 * w))
        self.stat = float(np.max(g) / self.h)
        return self._latch(bool(np.max(g) > self.h))


class MahalanobisGlr(Glr):
    """Joint-combined GLR on the spatially whitened residual x = L^-1 z (unit covariance over joints):
    max_w ||X_t - X_{t-w}||^2 / (2 w); update(r) -> bool (latched)."""

    @classmethod
    def design(cls, whitener: Whitener, arl: float, max_window: int) -> MahalanobisGlr:
        """One statistic with n degrees of freedom at arl (union bound over the windows)."""
        n = whitener.mu.shape[0]
        return cls(whitener, glr_threshold(arl, n, len(windows(max_window))), max_window)

    def update(self, r) -> bool:
        x = self.w.L_inv @ self.w.update(r)
        g = max(float(d @ d) / (2.0 * w) for w, d in self.win.push(x))
        self.stat = g / self.h
        return self._latch(g > self.h)
