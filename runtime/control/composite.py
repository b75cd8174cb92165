"""Composite adaptation's torque-prediction error (Slotine & Li, "Composite adaptive control of robot
manipulators", Automatica 25(4), 1989): filtered torque against a filtered regressor, no acceleration needed.

The dynamics (eq. 1-2) written with the momentum p = H(q) qd and the Christoffel C (H_dot = C + C^T):

    tau = d/dt (H qd) + N(q, qd),     N = C qd + G + F(qd) - H_dot qd = (Y_p(q, qd)' + Y_n(q, qd)) a

Both sides pass through the same low-pass F(s) = (f / (s + f))^2 (two first-order stages, f rad/s). The
derivative of p is taken *after* the first stage (d/dt F1[p] = F1[d/dt p], exact for a linear filter), so

    tau_f = F[tau],    W = F2[d/dt F1[Y_p]] + F[Y_n],    e = W a_hat - tau_f     (n,) N m,  W (n, p_b)

and e = W (a_hat - a) with no qdd and no approximation beyond sampling: the prediction error measures the
parameter error directly. Here, from the compiled base regressor Y(q, qd, qdd) (n, p_b):

    Y_p v   = Y(q, 0, v) - Y(q, 0, 0)                          (H v: friction and C vanish at qd = 0)
    H_dot v = [Y_p(q + h v, v) - Y_p(q - h v, v)] / (2 h)       (central difference along the motion)
    Y_n     = Y(q, v, 0) - H_dot v

Each sample covers one segment of E control periods and the torque applied over it (`delay_steps`
control periods earlier than the newest measurement, the sensor's known latency). N is sampled at the
segment's midpoint (q = (q_c + q_c0)/2, v = (q_c - q_c0)/(E dt): with quantised encoders this *is* the
finite-difference velocity). The momentum is sampled at the segment's END (q_c, with the velocity of a
window centred there), so that its backward difference p(c) - p(c0) is the momentum change over the very
segment whose torque it is compared with. Sampled at the midpoint too, that difference spans the previous
half segment and this one: a lag of E/2 control periods against the torque, which biased the Coulomb and
viscous estimates (measured on the Panda, 60 s: Fc +0.05, Fv -0.05 N m (s/rad) on joints 1, 2, 4; the true
parameters fitted the filtered samples twice as badly as the least-squares fit, RMS whitened residual 0.20
against 0.10; with the end sample 0.077 against 0.049, and the error vs plant 1.33 % -> 0.7 %).
The friction columns (Fv_i v_i, Fc_i sgn(v_i)) are the one
nonlinearity a noisy velocity biases (sgn of a quantisation-noisy speed near a reversal averages toward
0), so they use a central difference over 2 `smooth` steps instead; the whole sample is taken `smooth`
steps behind the newest measurement so that window is centred (identification tolerates the delay).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np

from armguard.runtime.native.adaptation import CompositeStruct

_sum, _any, _all = np.add.reduce, np.logical_or.reduce, np.logical_and.reduce
_D = ctypes.c_void_p


def _addr(a: np.ndarray) -> int:
    return a.ctypes.data


def _lib_fn(model, name, restype, argtypes):
    fn = getattr(getattr(model, "_lib", None), name, None)
    if fn is not None:
        fn.restype, fn.argtypes = restype, argtypes
    return fn


class FilteredPrediction:
    """Filtered regressor W (n, p_b) and filtered torque tau_f (n,) N m from measured q and applied tau.

    update(q_meas, tau_prev) every control period, with q_meas (n,) rad the newest measurement and
    tau_prev (n,) N m the torque applied over the previous period (the controller's own last command).
    The filters run every `every` periods on a segment of that many steps (torque averaged over it,
    q and v = mean velocity at its ends/middle; O(segment^2) accurate): update() returns True when a
    new sample was made. .ready is False during the first `warmup_s` (filters settling).
    """

    def __init__(self, model, dt: float, bandwidth: float = 10.0, delay_steps: int = 1, h: float = 1e-4,
                 warmup_s: float = 1.0, every: int = 5, smooth: int = 3, use_c: bool = True):
        self.model, self.f, self.h = model, float(bandwidth), float(h)
        self.E, self.m = int(every), int(smooth)
        self.dt = float(dt) * self.E          # sample period of the filters, s
        n, pb = model.n, model.p_b
        self.n, self.p_b = n, pb
        self.alpha = 1.0 - np.exp(-self.f * self.dt)
        self._Y = model.functions["regressor"]
        self.p1 = np.zeros((n, pb))     # F1[Y_p]
        self.w2 = np.zeros((n, pb))     # F1[d/dt F1[Y_p]]
        self.n1 = np.zeros((n, pb))
        self.n2 = np.zeros((n, pb))
        self.t1 = np.zeros(n)
        self.t2 = np.zeros(n)
        self.W = np.zeros((n, pb))
        self.tau_f = self.t2
        # rows valid for identification: joint i was not near standstill within the filter's memory (static
        # friction is not the smooth Coulomb law: a stuck joint takes any torque up to Fc, measured on ur5 j6)
        self.v_stick = 3.0 * float(model.manifest["coulomb_velocity"])
        self.s1 = np.zeros(n)
        self.s2 = np.zeros(n)
        self.valid = np.ones(n, dtype=bool)
        self.e = np.zeros(n)
        # ring buffers of the newest measurements and applied torques (row tick % L holds sample tick)
        self._Lq = self.E + 2 * self.m + 1
        self._Lt = int(delay_steps) + self.m + self.E
        self._qbuf = np.zeros((self._Lq, n))
        self._tbuf = np.zeros((self._Lt, n))
        # the seven regressor states of one sample, in one batched C call:
        #   (qc, 0, v_end), (qc, 0, 0), (qm + dq, 0, v), (qm + dq, 0, 0), (qm - dq, 0, v), (qm - dq, 0, 0), (qm, v, 0)
        self._plan = self._Y.plan(7)
        self._pq, self._pqd, self._pqdd = self._plan.inputs
        self._R = self._plan.outputs[0]          # (7, n, p_b)
        names = model.base_param_names
        self._fv = np.array([names.index(f"Fv{i + 1}") for i in range(n)])
        self._fc = np.array([names.index(f"Fc{i + 1}") for i in range(n)])
        self._rows = np.arange(n)
        self._cv = float(model.manifest["coulomb_velocity"])
        self._k = 0
        self._tick = 0
        self._warm = int(round(warmup_s / self.dt))
        self._first = True
        # the C path (armguard_cp_prepare / armguard_cp_filter); use_c=False: the numpy reference below
        self._cprep = _lib_fn(model, "armguard_cp_prepare", None, [ctypes.c_void_p, ctypes.c_long]) if use_c else None
        self._cfilt = _lib_fn(model, "armguard_cp_filter", None, [ctypes.c_void_p]) if use_c else None
        if self._cprep is not None and self._cfilt is not None:
            self._idx = (self._fv.astype(np.int64), self._fc.astype(np.int64))
            self._scratch = (np.zeros(n), np.zeros(n), np.zeros((n, pb)), np.zeros((n, pb)))
            self._vbytes = self.valid.view(np.uint8)
            raw_in, raw_out = self._plan.raw_inputs, self._plan.raw_outputs
            ptr = {"fv": self._idx[0], "fc": self._idx[1], "qbuf": self._qbuf, "tbuf": self._tbuf,
                   "Q": raw_in[0], "QD": raw_in[1], "QDD": raw_in[2], "R": raw_out[0], "p1": self.p1,
                   "w2": self.w2, "n1": self.n1, "n2": self.n2, "t1": self.t1, "t2": self.t2, "s1": self.s1,
                   "s2": self.s2, "W": self.W, "valid": self._vbytes, "tau": self._scratch[0],
                   "vs": self._scratch[1], "Yp": self._scratch[2], "Yn": self._scratch[3]}
            self._cs = CompositeStruct(n=n, pb=pb, E=self.E, m=self.m, Lq=self._Lq, Lt=self._Lt, h=self.h, dt=self.dt,
                                       alpha=self.alpha, cv=self._cv, v_stick=self.v_stick, first=1,
                                       **{k: _addr(v) for k, v in ptr.items()})
            self._cs_addr = ctypes.addressof(self._cs)
        else:
            self._cprep = self._cfilt = None

    @property
    def ready(self) -> bool:
        return self._k > self._warm

    @property
    def on_c(self) -> bool:
        """Whether the filters run on the library's C kernels (armguard_cp_prepare / armguard_cp_filter)."""
        return self._cprep is not None

    def rings(self) -> tuple[np.ndarray, np.ndarray, int, int]:
        """(q ring (Lq, n), torque ring (Lt, n), Lq, Lt): the buffers update() writes, row tick % L holding the
        sample of that tick (for a kernel that writes them itself, then calls `sample`)."""
        return self._qbuf, self._tbuf, self._Lq, self._Lt

    @property
    def tick(self) -> int:
        """Control periods seen so far (update() calls)."""
        return self._tick

    @tick.setter
    def tick(self, value: int) -> None:
        self._tick = int(value)

    def update(self, q_meas, tau_prev) -> bool:
        """Advance by one control period; returns True when a new filtered sample was made."""
        tick = self._tick
        self._qbuf[tick % self._Lq] = q_meas
        self._tbuf[tick % self._Lt] = tau_prev
        self._tick = tick = tick + 1
        if tick % self.E or tick < self._Lq or tick < self._Lt:
            return False
        return self.sample(tick)

    def sample(self, tick) -> bool:
        """Make the filtered sample due at `tick` (update's second half, after the rings were written; the
        controllers' C step writes them itself and calls this); returns True."""
        if self._cprep is not None:
            self._cprep(self._cs_addr, tick)
            self._plan.run()
            self._cfilt(self._cs_addr)
            self._k += 1
            return True
        E, m, dt, Lq = self.E, self.m, self.dt, self._Lq
        qb, tb = self._qbuf, self._tbuf
        tick = int(tick)
        # oldest-first: qs[j] = qb[(tick - Lq + j) % Lq]; the applied torque over the segment: the oldest E
        tau = np.mean(tb[(tick - self._Lt + np.arange(E)) % self._Lt], axis=0)
        qc, qc0 = qb[(tick - 1 - m) % Lq], qb[(tick - Lq + m) % Lq]       # segment ends
        qm = 0.5 * (qc + qc0)
        v = (qc - qc0) / dt
        vs = (qb[(tick - 1) % Lq] - qb[tick % Lq]) / ((E + 2 * m) * dt / E)  # wider centred window (friction)
        v_end = (qb[(tick - 1) % Lq] - qb[(tick - 1 - 2 * m) % Lq]) / (2 * m * dt / E)   # centred on q_c
        dq = self.h * v
        Q, QD, QDD = self._pq, self._pqd, self._pqdd
        Q[:] = qm
        Q[0:2] = qc                 # the momentum at the segment's end (see the module docstring)
        Q[2:4] += dq
        Q[4:6] -= dq
        QDD[0] = v_end
        QDD[2:5:2] = v
        QD[6] = v
        self._plan.run()
        R = self._R
        Yp = R[0] - R[1]
        Hdot_v = ((R[2] - R[3]) - (R[4] - R[5])) / (2.0 * self.h)
        Yn = R[6] - Hdot_v
        Yn[self._rows, self._fv] = vs
        Yn[self._rows, self._fc] = np.tanh(vs / self._cv)
        a = self.alpha
        if self._first:      # start the filters at the first sample (no step response at t = 0)
            self.p1[:] = Yp
            self.n1[:] = Yn
            self.n2[:] = Yn
            self.t1[:] = tau
            self.t2[:] = tau
            self.w2[:] = 0.0
            self._first = False
        d1 = (a / dt) * (Yp - self.p1)          # d/dt F1[Y_p] over this sample period
        self.p1 += a * (Yp - self.p1)
        self.w2 += a * (d1 - self.w2)
        self.n1 += a * (Yn - self.n1)
        self.n2 += a * (self.n1 - self.n2)
        self.t1 += a * (tau - self.t1)
        self.t2 += a * (self.t1 - self.t2)
        low = (np.abs(vs) < self.v_stick).astype(float)
        self.s1 += a * (low - self.s1)
        self.s2 += a * (self.s1 - self.s2)
        np.less(self.s2, 0.01, out=self.valid)
        np.add(self.w2, self.n2, out=self.W)
        self._k += 1
        return True

    def error(self, a_hat) -> np.ndarray:
        """e = W a_hat - tau_f (n,) N m: the filtered torque-prediction error."""
        np.subtract(self.W @ a_hat, self.t2, out=self.e)
        return self.e


def prediction_gain(model, traj, gamma: float, stride: int = 20, reg: float = 1e-3) -> np.ndarray:
    """Gamma_p (p_b, p_b) = gamma (E[Y_d^T Y_d] + reg tr/p_b I)^-1 along the desired trajectory (nominal
    model's regressor only, no parameters): the averaged prediction term then decays the parameter error
    at about gamma 1/s in every direction (a_tilde_dot ~ -Gamma_p E[W^T W] a_tilde)."""
    Y = model.regressor(traj.q[::stride], traj.qd[::stride], traj.qdd[::stride])     # one C loop, (N, n, p_b)
    M = np.einsum("tij,tik->jk", Y, Y) / len(Y)
    M += reg * np.trace(M) / len(M) * np.eye(len(M))
    return gamma * np.linalg.inv(M)


class CompositeLS:
    """Least-squares gain for composite adaptation (Slotine & Li 1989, the "composite adaptive law with a
    least-squares gain"): a_dot = -P (k_s Y_SL^T s + W^T R e),  P_dot = beta P - P W^T R W P.

    Discretely the prediction part is exact recursive least squares on the filtered samples (W, tau_f):

        S = sigma_e^2 I + W P W^T (n, n),  G = P W^T S^-1 (p_b, n),  a -= G e,  P -= G W P

    P(0) = diag(sigma_a^2) is a prior around the nominal estimate: sigma_a = prior_frac |a_nom| + prior_floor
    mean|a_nom| (base-parameter units; prior_floor defaults to 0.2 prior_frac). sigma_e (n,) N m =
    noise_frac x the RMS nominal torque of each joint
    along the desired trajectory (so weak joints weigh as much as strong ones). The tracking term's gain is
    track_weight mean(K_D / sigma_e^2) P. forgetting beta (1/s) keeps P from vanishing (P <= P(0)) for a
    plant that changes; 0 for identification (the estimate then settles like a batch fit and does not drift).
    viscous_prior: sigma(Fv_i) >= prior_frac Fc_nom,i / RMS(qd_d,i) along traj (N m s/rad), the viscous
    friction that would match the nominal Coulomb level at the joint's typical speed. A relative prior has no
    scale where the nominal Fv is 0 (the Panda's spec): there it held Fv at 0 +- 0.022 while a plant with
    0.06-0.25 N m s/rad made the Coulomb estimates absorb it (5.5 % error at 60 s; with this floor 1.0 %).
    """

    def __init__(self, model, traj, a_nominal, dt: float, kd=None, prior_frac: float = 0.5,
                 prior_floor: float | None = None, noise_frac: float = 0.02, track_weight: float = 0.0,
                 forgetting: float = 0.0, stride: int = 20, use_c: bool = True, viscous_prior: bool = False):
        a = np.abs(np.asarray(a_nominal, float))
        prior_floor = 0.2 * prior_frac if prior_floor is None else prior_floor
        sa = prior_frac * a + prior_floor * a.mean()
        if viscous_prior:
            names = model.base_param_names
            v_rms = np.sqrt((np.asarray(traj.qd, float) ** 2).mean(axis=0))
            for i in range(model.n):
                iv, ic = names.index(f"Fv{i + 1}"), names.index(f"Fc{i + 1}")
                sa[iv] = max(sa[iv], prior_frac * a[ic] / max(v_rms[i], 1e-3))
        self.P0 = np.diag(sa**2)
        self.P = self.P0.copy()
        tau = model.inverse_dynamics(traj.q[::stride], traj.qd[::stride], traj.qdd[::stride], a_nominal)
        rms = np.sqrt((tau**2).mean(axis=0))
        self.sigma_e = noise_frac * np.maximum(rms, 1e-3 * rms.max())
        self._S0 = np.diag(self.sigma_e**2)
        kd = np.ones(model.n) if kd is None else np.asarray(kd, float)
        self.track_gain = float(track_weight * np.mean(kd / self.sigma_e**2)) * dt / dt
        self.beta, self.dt = float(forgetting), float(dt)
        self._p0_diag = np.diag(self.P0).copy()
        self._w = 1.0 / self.sigma_e
        # the C step (armguard_rls), or use_c=False: the numpy reference in update()
        n, pb = model.n, model.p_b
        self._c = _lib_fn(model, "armguard_rls", ctypes.c_int, [ctypes.c_int, ctypes.c_int] + [_D] * 5
                          + [ctypes.c_double] + [_D] * 3) if use_c else None
        self._corr = np.zeros(pb)
        self._work = np.zeros(3 * n * pb + n * n + n)
        self._ones = np.ones(n, np.uint8)
        self._grow = 1.0 + self.beta * self.dt if self.beta > 0.0 else 1.0
        self._bound = None

    def _bind(self, W, e, valid):
        """The C call's arguments for these arrays, or None when their layout is not C's (numpy path)."""
        n, pb = len(self._w), len(self.P)
        ok = all(isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous for a in (W, e, self.P))
        if not ok or W.shape != (n, pb) or e.shape != (n,) or n > 64:    # the C step takes up to 64 rows
            return None
        if valid is None:
            v = self._ones
        else:
            valid = np.asarray(valid)
            if valid.dtype != np.bool_ or valid.shape != (n,) or not valid.flags.c_contiguous:
                return None
            v = valid.view(np.uint8)
        self._keep = (W, e, v)
        return (n, pb, _addr(W), _addr(e), _addr(self._w), _addr(v), _addr(self.P), self._grow,
                _addr(self._p0_diag), _addr(self._corr), _addr(self._work))

    def update(self, W, e, valid=None) -> np.ndarray:
        """One RLS step on the sample (W (n, p_b), e (n,)), rows `valid` only; returns the correction G e
        (p_b,). The C path returns its own buffer, overwritten by the next call: use it before then."""
        if self._c is not None:
            bd = self._bound
            if bd is None or not (W is bd[0][0] and e is bd[0][1] and valid is bd[0][2] and self.P is bd[0][3]):
                bd = self._bound = ((W, e, valid, self.P), self._bind(W, e, valid))   # pointers once per set
            args = bd[1]
            if args is not None:
                self._c(*args)
                return self._corr
        P = self.P
        w = self._w                              # whitened rows: S = I + W~ P W~^T >= I while P >= 0
        if valid is not None and not _all(valid):
            if not _any(valid):
                return np.zeros(len(P))
            W, e, w = W[valid], e[valid], w[valid]
        Wt = W * w[:, None]
        WP = Wt @ P
        S = WP @ Wt.T
        S.flat[::len(S) + 1] += 1.0
        try:
            G = np.linalg.solve(S, WP).T
        except np.linalg.LinAlgError:
            return np.zeros(len(P))
        if not math.isfinite(_sum(G, axis=None)):
            return np.zeros(len(P))
        P -= G @ WP
        P += P.T                                # keep P symmetric (round-off in the rank-n downdate)
        P *= 0.5
        e = e * w
        if self.beta > 0.0:
            P *= 1.0 + self.beta * self.dt
            d = P.diagonal()
            over = d > self._p0_diag
            if _any(over):          # bounded gain: no direction more uncertain than the prior
                s = np.sqrt(np.where(over, self._p0_diag / d, 1.0))
                P *= np.outer(s, s)
        return G @ e
