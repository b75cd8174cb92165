"""Controllers on the base parameters: Slotine-Li adaptive (eq. 3-4) and PD + feed-forward (eq. 18-19).

Both run one fused compiled call per control step (generated `adaptive_step` / `pdff_step`) writing
into preallocated buffers; a step returns views of those buffers (copy them to keep them).
"""

from __future__ import annotations

import ctypes

import numpy as np

from armguard.runtime.model import Model
from armguard.runtime.native.controller import CtrlStepStruct, ProjectStruct


def default_gains(model: Model) -> dict:
    """Sane per-robot defaults: Lambda (1/s), K_D (N m s/rad) scaled by the arm's inertia, gamma."""
    q0 = (model.spec.limits()["q_min"] + model.spec.limits()["q_max"]) / 2
    Hd = np.maximum(np.diag(model.H(q0)), 1e-3)
    return {"lam": np.full(model.n, 10.0), "kd": np.maximum(10.0 * Hd, 1.0), "kp": np.full(model.n, 100.0),
            "gamma": 5.0}


def trajectory_kd(model: Model, traj, scale: float = 10.0, stride: int = 20, floor: float = 0.0,
                  dt: float | None = None, cap_frac: float = 0.2) -> np.ndarray:
    """K_D (n,) N m s/rad = scale * max over the desired trajectory of diag H(q_d) (nominal model).

    The s-loop bandwidth K_D / H is then at least `scale` rad/s everywhere on the path, not only at
    mid-range (arm3's waist inertia H11 goes from 0.10 to 1.5 kg m^2 as the arm stretches out). With the
    control period dt given, K_D is capped at cap_frac * min over the path of the effective inertia 1 / (H^-1)_ii,
    divided by dt: a sampled velocity loop with a one-step delay needs K_D dt / H well below 1 (the old
    1 N m s/rad floor made the UR5's wrist, H66 ~ 1.3e-4 kg m^2, a 7.7 dt-gain loop: 0.24 rad tracking
    error and a model mismatch of 80 % of its torque).
    """
    Hm = model.H(np.ascontiguousarray(traj.q[::stride]))          # (N, n, n), one C loop
    Hs = np.diagonal(Hm, axis1=1, axis2=2)
    kd = np.maximum(scale * Hs.max(axis=0), floor)
    if dt is not None:
        # the effective inertia 1 / (H^-1)_ii (joint i pushed, the others free) is what a velocity kick meets;
        # it is far below H_ii where axes line up (Panda joints 1 and 3 at q2 ~ 0: 10 % saturation measured)
        eff = (1.0 / np.diagonal(np.linalg.inv(Hm), axis1=1, axis2=2)).min(axis=0)
        kd = np.minimum(kd, cap_frac * eff / dt)
    return kd


def normalized_gamma_inv(model: Model, traj, gamma: float, stride: int = 20, mode: str = "uniform",
                         kd=None, reg: float = 3e-3) -> np.ndarray:
    """Gamma^-1 (p_b,) scaled by the regressor power along the desired trajectory (no true parameters used).

    mode "uniform" (default): Gamma^-1 = gamma / mean_j P_j * I, with P_j = mean_t ||Y_j(q_d, qd_d, qdd_d)||^2.
      Then 1/2 a~^T Gamma a~ in V (eq. 4's Lyapunov function) is the Euclidean error, so ||a~|| cannot
      grow past its initial value (plus the initial s^T H s): the estimate approaches a_b monotonically
      in the metric the benchmark reports.
    mode "matrix": Gamma^-1 = gamma (E[Y^T K_D^-1 Y] + reg tr/p I)^-1, which makes the averaged
      parameter error decay at about gamma 1/s in every direction (quasi-static s ~ K_D^-1 Y a~); measured
      on arm3 (period 6 s, amplitude 0.8, gamma 0.6, K_D = 40 max diag H): 0.9 % error after 60 s.
    mode "column": Gamma^-1_j = gamma / P_j balances the rates of columns of very different power, but
      lets weakly excited parameters wander far in the Euclidean norm.
    """
    Y = model.regressor(traj.q[::stride], traj.qd[::stride], traj.qdd[::stride])     # one C loop, (N, n, p_b)
    power = (Y**2).sum(axis=1).mean(axis=0)
    if mode == "matrix":
        w = np.ones(model.n) if kd is None else 1.0 / np.asarray(kd, float)
        M = np.einsum("tij,i,tik->jk", Y, w, Y) / len(Y)
        M += reg * np.trace(M) / len(M) * np.eye(len(M))
        return gamma * np.linalg.inv(M)
    if mode == "column":
        return gamma / np.maximum(power, 1e-9 * power.max())
    return np.full(model.p_b, gamma / power.mean())


def _state_loader(f):
    """load(q, qd, q_des, qd_des, qdd_des): copy the measured and desired state into the first five input buffers
    of a fused step, in one copy when they lie back to back (CFunction.leading_inputs), else five."""
    head = f.leading_inputs(5)
    if head is not None:
        def load(q, qd, q_des, qd_des, qdd_des, _cat=np.concatenate, _head=head):
            _cat((q, qd, q_des, qd_des, qdd_des), out=_head)
        return load
    b = f.inputs

    def load5(q, qd, q_des, qd_des, qdd_des):
        b[0][:] = q
        b[1][:] = qd
        b[2][:] = q_des
        b[3][:] = qd_des
        b[4][:] = qdd_des
    return load5


class AdaptiveController:
    """Slotine-Li adaptive control, eq. (3)-(4), on a_hat (p_b,); tau_d of eq. (15) alongside.

    step(q, qd, q_des, qd_des, qdd_des, adapt) -> (tau_a, tau_d, s), each (n,) N m / rad/s; a_hat is
    updated by explicit Euler a_hat -= dt Gamma^-1 Y_SL^T s when adapt is true (frozen otherwise).
    Optional box bounds keep the estimate plausible (projection onto a convex set keeps V_dot <= 0); the
    lower bound is applied in the compiled step. After step(), .eps is tau_a - tau_d and .tau_cmd is tau_a
    clipped to +-tau_max.
    """

    kind = "adaptive"

    def __init__(self, model: Model, a0, lam, kd, gamma_inv, dt: float, bounds=None, tau_max=None,
                 prediction=None, gamma_p=None, ls=None, adapt_enabled: bool = True, inertia_floor=None):
        self.model, self.dt = model, float(dt)
        # consistency.InertiaFloor or None: H^(q) >= rho H_nom(q) at each composite sample (the composite laws
        # only: the plain gradient law updates in the C step, and it is the paper's ablation)
        self.inertia_floor = inertia_floor
        # composite adaptation (Slotine & Li 1989): a_dot = -Gamma^-1 Y_SL^T s - Gamma_p W^T e, with e the
        # filtered torque-prediction error of `prediction` (runtime.control.composite.FilteredPrediction)
        self.prediction = prediction
        self.gamma_p = None if gamma_p is None else np.asarray(gamma_p, float)
        self.ls = ls          # CompositeLS: least-squares gain P for both terms (then gamma_inv is ignored)
        self.adapt_enabled = bool(adapt_enabled)
        self.lower = None if bounds is None else np.asarray(bounds[0], float)
        self.pred_stats = np.zeros(3)    # sum |e|^2, sum |tau_f|^2, samples (after the filter warm-up)
        # this controller's own workspace of the fused step: its estimate and gains live in its input buffers
        self.f = model.functions["adaptive_step"].workspace()
        b = self.inputs = self.f.inputs
        b.a_hat[:] = a0
        b.lam[:] = lam
        b.kd[:] = kd
        gamma_inv = np.asarray(gamma_inv, float)
        self.gamma_matrix = gamma_inv if gamma_inv.ndim == 2 else None
        b.gamma_inv[:] = 1.0 if self.gamma_matrix is not None else gamma_inv
        b.dt[:] = dt
        b.adapt[:] = 1.0
        b.a_min[:] = -np.inf if bounds is None else bounds[0]
        b.tau_max[:] = np.inf if tau_max is None else tau_max
        self._b = b
        self._load_state = _state_loader(self.f)
        self.tau_a, self.tau_d, self.s, self._a_next, self.eps, self.tau_cmd = self.f.outputs
        self.upper = None if bounds is None or np.all(np.isinf(bounds[1])) else np.asarray(bounds[1], float)
        self._pl = None          # (the C projection bound to a_next, lower and P, that P)
        self._cstep = _CtrlStep.bind(self)   # the step between filtered samples in one C call (or None)

    @property
    def a_hat(self) -> np.ndarray:
        """The estimate (p_b,), live: this controller's buffer, updated in place by step()."""
        return self._b.a_hat

    @property
    def c_step(self) -> "_CtrlStep | None":
        """The step between filtered samples in one C call (`_CtrlStep`: its `addr` is the kernel's state), or
        None when this controller's set-up runs its step in Python."""
        return self._cstep

    def step(self, q, qd, q_des, qd_des, qdd_des, adapt=True):
        adapt = adapt and self.adapt_enabled
        pr = self.prediction
        cs = self._cstep
        if cs is not None:                    # the C step (_CtrlStep): done unless a filtered sample is due
            self._load_state(q, qd, q_des, qd_des, qdd_des)
            if not cs.fn(cs.addr, adapt):
                return self.tau_a, self.tau_d, self.s
            return self.finish_sample(adapt)
        fresh = pr is not None and pr.update(q, self.tau_cmd)   # tau_cmd: the torque applied last period
        self._load_state(q, qd, q_des, qd_des, qdd_des)
        return self._finish(fresh, adapt)

    def finish_sample(self, adapt):
        """The rest of a step whose C step (`_CtrlStep`) returned with a filtered sample due (the state loaded,
        the rings and the tick advanced in C); adapt as step() resolved it. Returns (tau_a, tau_d, s)."""
        return self._finish(self.prediction.sample(self._cstep.sync()), adapt)

    def _finish(self, fresh, adapt):
        b, pr = self._b, self.prediction
        a_hat = b.a_hat
        b.adapt[0] = 1.0 if adapt else 0.0
        self.f.raw()
        ls = self.ls
        if ls is not None and adapt:
            # the C step used Gamma^-1 = 1: a_hat - a_next = dt Y_SL^T s (before the lower bound); with no
            # tracking term (track_weight 0, the default) that is a_next = a_hat, without the 3-4 us matvec
            # (a non-finite step comes from non-finite inputs, which the monitor faults on in this sample)
            if ls.track_gain == 0.0:
                self._a_next[:] = a_hat
            else:
                self._a_next[:] = a_hat - ls.track_gain * (ls.P @ (a_hat - self._a_next))
        elif self.gamma_matrix is not None and adapt:
            # the C step used Gamma^-1 = I (a_next = max(a - dt Y^T s, a_min)); apply the full matrix here
            self._a_next[:] = np.maximum(a_hat - self.gamma_matrix @ (a_hat - self._a_next), b.a_min)
        if fresh and pr.ready:
            e = pr.error(a_hat)
            ps = self.pred_stats
            ps[0] += e @ e
            ps[1] += pr.tau_f @ pr.tau_f
            ps[2] += 1.0
            if adapt and ls is not None:
                self._a_next -= ls.update(pr.W, e, pr.valid)
                self._consistent(ls.P)
                if self.lower is not None:
                    if self._pl is None or self._pl[1] is not ls.P:
                        self._pl = (ProjectLowerC.bind(self.model, self._a_next, self.lower, ls.P), ls.P)
                    project_lower(self._a_next, self.lower, ls.P, kernel=self._pl[0])
            elif adapt and self.gamma_p is not None:
                self._a_next -= self.dt * (self.gamma_p @ (pr.W.T @ e))
                self._consistent(self.gamma_p)
                if self.lower is not None:
                    np.maximum(self._a_next, self.lower, out=self._a_next)
        if self.upper is not None:
            np.minimum(self._a_next, self.upper, out=self._a_next)
        a_hat[:] = self._a_next
        return self.tau_a, self.tau_d, self.s

    def _consistent(self, P):
        """The inertia floor's projection of a_next at the current q (inputs.q) in the law's metric P; the
        friction bound is applied after it (the floor's step does not touch friction columns, but P couples)."""
        if self.inertia_floor is not None:
            self.inertia_floor.project(self._a_next, self._b.q, P)

    @property
    def kd(self) -> np.ndarray:
        """K_D (n,), N m s/rad (read-only copy)."""
        return self._b.kd.copy()

    @property
    def lam(self) -> np.ndarray:
        """Lambda (n,), 1/s (read-only copy)."""
        return self._b.lam.copy()


class PDFFController:
    """PD + full dynamics feed-forward with constant a_bar, eq. (18)-(19). Same step() signature."""

    kind = "pdff"

    def __init__(self, model: Model, a_bar, kp, kd, dt: float):
        self.model, self.dt = model, float(dt)
        self.f = model.functions["pdff_step"].workspace()      # its own buffers (a_bar and the gains)
        b = self.inputs = self.f.inputs
        b.a_bar[:] = a_bar
        b.kp[:] = kp
        b.kd[:] = kd
        self._b = b
        self._load_state = _state_loader(self.f)
        self.tau_a, self.tau_d = self.f.outputs
        self.s = np.zeros(model.n)
        self.eps = np.zeros(model.n)

    @property
    def a_hat(self) -> np.ndarray:
        """The constant parameters a_bar (p_b,) (this controller's buffer)."""
        return self._b.a_bar

    @property
    def kd(self) -> np.ndarray:
        """K_D (n,), N m s/rad (read-only copy)."""
        return self._b.kd.copy()

    def step(self, q, qd, q_des, qd_des, qdd_des, adapt=True):
        self._load_state(q, qd, q_des, qd_des, qdd_des)
        self.f.raw()
        self.s[:] = qd - qd_des
        np.subtract(self.tau_a, self.tau_d, out=self.eps)
        return self.tau_a, self.tau_d, self.s


class _CtrlStep:
    """AdaptiveController.step between two filtered samples in one C call (`armguard_ctrl_step`): the
    composite filter's ring writes and tick, the fused generated step, and the estimate's update. Bound when
    that is all such a step does: the composite filter on its C path (or none), the least-squares law without
    a tracking term (or none), no Gamma matrix, no upper bound; else `bind` returns None and step() runs in
    Python. When a sample is due the kernel returns 1 after the rings, and step() goes on in Python from there
    (`FilteredPrediction.sample`); the step's outputs are the same bit for bit (tests/test_control_kernels.py)."""

    @classmethod
    def bind(cls, ctrl):
        if not cls.supports(ctrl)[0]:
            return None
        return cls(ctrl.model.lib.armguard_ctrl_step, ctrl)

    @staticmethod
    def supports(ctrl) -> tuple[bool, str]:
        """Whether the controller's step between filtered samples is all the C step does: (ok, why not)."""
        pr, ls = ctrl.prediction, ctrl.ls
        why = [(getattr(ctrl.model.lib, "armguard_ctrl_step", None) is None, "the library lacks armguard_ctrl_step"),
               (ctrl.gamma_matrix is not None, "a Gamma matrix"), (ctrl.upper is not None, "an upper bound"),
               (ls is not None and ls.track_gain != 0.0, "the least-squares law with a tracking term"),
               (pr is not None and not pr.on_c, "the composite filter in Python")]
        for bad, reason in why:
            if bad:
                return False, reason
        return True, ""

    def __init__(self, fn, ctrl):
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_int]
        f, b, pr = ctrl.f, ctrl._b, ctrl.prediction
        addr = lambda a: a.__array_interface__["data"][0]      # noqa: E731
        arg, res, iw, w = f.work
        st = CtrlStepStruct(n=ctrl.model.n, has_pr=pr is not None, ls_hold=ctrl.ls is not None, f=f.fn_address,
                            arg=arg, res=res, iw=iw, w=w, q=addr(b.q), adapt=addr(b.adapt),
                            a_hat=addr(b.a_hat), a_next=addr(ctrl._a_next), tau_cmd=addr(ctrl.tau_cmd),
                            pb=ctrl.model.p_b)
        if pr is not None:
            qbuf, tbuf, Lq, Lt = pr.rings()
            st.qbuf, st.tbuf, st.E, st.Lq, st.Lt, st.tick = addr(qbuf), addr(tbuf), pr.E, Lq, Lt, pr.tick
        self._st, self._pr, self._keep = st, pr, (f, b, ctrl._a_next, ctrl.tau_cmd)
        self.fn, self.addr = fn, ctypes.addressof(st)

    def sync(self) -> int:
        """The filter's tick after the kernel advanced it, written back to the filter; returns it."""
        self._pr.tick = self._st.tick
        return self._st.tick


class ProjectLowerC:
    """`armguard_project_lower` (runtime/native/csrc/controller.c) bound to fixed arrays: project_lower's loop
    while at most one bound is active, in C. `bind` returns None when the library lacks it."""

    def __init__(self, fn, a, lower, P, max_iter):
        self._a0 = np.zeros(len(a))
        self._keep = (a, lower, P)
        self._st = ProjectStruct(pb=len(a), max_iter=max_iter, a=a.ctypes.data, lower=lower.ctypes.data,
                                 P=P.ctypes.data, a0=self._a0.ctypes.data)
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p]
        self._fn, self._addr = fn, ctypes.addressof(self._st)

    @classmethod
    def bind(cls, model, a, lower, P, max_iter: int = 50):
        fn = getattr(getattr(model, "lib", None), "armguard_project_lower", None)
        ok = all(isinstance(x, np.ndarray) and x.dtype == np.float64 and x.flags.c_contiguous for x in (a, lower, P))
        if fn is None or not ok or P.shape != (len(a), len(a)) or lower.shape != a.shape:
            return None
        return cls(fn, a, lower, P, max_iter)

    def __call__(self) -> int:
        return self._fn(self._addr)


def project_lower(a, lower, P, max_iter: int = 50, kernel=None) -> None:
    """In place: a (p_b,) onto {a >= lower} in the metric of the least-squares covariance P (p_b, p_b), i.e.
    argmin (x - a)^T P^-1 (x - a) s.t. x >= lower (an active-set solve; the active set is tiny in practice).

    With the bounds S active, x = a + P[:, S] lam with P[S, S] lam = lower_S - a_S and lam >= 0: the
    parameters correlated with a bounded one move with it, as the data say they must. Clipping a_i alone
    (np.maximum) leaves them where the unclipped a_i had put them, and the next update moves them again: on
    the Panda with a viscous prior wider than 0.03 N m s/rad (true Fv = 0, at the bound) that drift doubled
    the prediction error every sample from 1.03 s and ended in a velocity-limit fault at 1.1-1.5 s (measured);
    with the projection the same runs converge (0.6 % error at 60 s)."""
    if kernel is not None:            # a ProjectLowerC bound to these arrays: 1 no violation, 0 done, 2 general
        rc = kernel()
        if rc == 1:
            return
        if rc == 0:
            np.maximum(a, lower, out=a)
            return
    if not np.any(a < lower):
        return
    a0 = a.copy()
    lo_tol = lower - 1e-15
    S = []
    for _ in range(max_iter):
        viol = [k for k in np.flatnonzero(a < lo_tol).tolist() if k not in S]
        if not viol:
            break
        gap = lower[viol] - a[viol]
        S.append(viol[int(np.argmax(gap))])      # the largest violation (the first of equals, as max() takes)
        if len(S) == 1:                         # one active bound (most calls): the 1 x 1 solve is a division,
            k = S[0]                            # which is what LAPACK's gesv computes for it (checked in
            pkk = P[k, k]                       # tests/test_prediction.py), and P[:, S] @ lam one product
            if pkk != 0.0:
                lam0 = (lower[k] - a0[k]) / pkk
                np.add(a0, P[:, k] * lam0, out=a)
                a[k] = lower[k]
                continue
        while S:
            idx = np.array(S)
            try:
                lam = np.linalg.solve(P[np.ix_(idx, idx)], lower[idx] - a0[idx])
            except np.linalg.LinAlgError:
                lam = np.linalg.lstsq(P[np.ix_(idx, idx)], lower[idx] - a0[idx], rcond=None)[0]
            if np.all(lam >= -1e-12) or len(S) == 1:
                break
            S.pop(int(np.argmin(lam)))          # a bound that pulls down is not active
        a[:] = a0 + P[:, idx] @ lam
        a[idx] = lower[idx]
    np.maximum(a, lower, out=a)


def friction_bounds(model: Model, lo_default=-np.inf, hi_default=np.inf):
    """Box bounds that keep the friction base parameters (Fv, Fc) non-negative."""
    lo = np.full(model.p_b, lo_default)
    hi = np.full(model.p_b, hi_default)
    lo[model.friction_mask] = 0.0
    return lo, hi
