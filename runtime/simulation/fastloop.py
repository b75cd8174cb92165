"""The simulated loop's calm steps with one C call each (`armguard_tick`, runtime/model/ckernels_tick.py).

A calm step is the common one: the plant in a quiet period on its C friction and C sensor sample, the adaptive
controller between filtered samples on its C step, the monitor armed on its fused sample with nothing raised,
no reaction engaged. `simulation.loop.simulate` runs such steps here, each as three PyBullet calls and one C
call, with Python continuations for the controller's filtered samples (`AdaptiveController.finish_sample`) and
the monitor's noise-gain updates (`_noise_gain_step`).
Every other step, and every step the tick hands back (see armguard_tick), runs `simulate`'s own sequence: the
state that sequence reads (the plant's, the sensors', the monitor's, the recorder's) is written back before
(`_sync`). The same kernels on the same inputs: the run is the same bit for bit (tests/test_fastloop.py).
"""

from __future__ import annotations

import ctypes
from bisect import bisect_left

import numpy as np

from armguard.runtime.control.faultcheck import TOL
from armguard.runtime.control.fused import ACT
from armguard.runtime.model.ckernels_tick import MAXD, TickStruct

GO, MOTOR, CTRL_DUE, MID, NG_DUE = 0, 1, 3, 4, 5     # armguard_tick's returns


def _addr(a) -> int:
    return a.__array_interface__["data"][0]


def _f64(a) -> bool:
    return isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous


class FastLoop:
    """Bound to one simulated run; `bind` returns None when its set-up has no calm steps the tick covers."""

    @classmethod
    def bind(cls, model, plant, ctrl, mon, react, traj, held, rec, a_every, pass_ref):
        from armguard.sim.fastpath import loud_steps  # the simulator side (pybullet): imported when used

        lib = model.lib
        fz = mon._fused
        sens = plant.sensors
        if (getattr(lib, "armguard_tick", None) is None or fz is None or (not fz.momentum and not pass_ref)
                or getattr(ctrl, "c_step", None) is None or ctrl.f.leading_inputs(5) is None
                or plant._cf is None or sens._c is None or sens.faults or sens._hist is not None
                or plant.obstacles or plant._penalty or plant.substeps != 1
                or sens._buf.maxlen > MAXD or not mon.opt.check_faults
                or not all(_f64(a) for a in (traj.q, traj.qd, traj.qdd))
                or (held is not None and not (held.dtype == np.bool_ and held.flags.c_contiguous))
                or react.kind not in ("none", "stop", "brake", "float", "reflex")):
            return None
        loud = loud_steps(plant, rec.N)
        if loud is None:
            return None
        return cls(model, plant, ctrl, mon, react, traj, held, rec, a_every, fz, loud)

    def __init__(self, model, plant, ctrl, mon, react, traj, held, rec, a_every, fz, loud):
        fn = model.lib.armguard_tick
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_long, ctypes.c_int]
        self.plant, self.ctrl, self.mon, self.react, self.rec, self.fz = plant, ctrl, mon, react, rec, fz
        self.traj = traj
        n = model.n
        self.n, self.a_every = n, a_every
        sens, cf, cr = plant.sensors, plant._cf, mon._crule
        self.x = np.zeros(2 * n)
        self.meas = np.zeros(2 * n)          # the last calm step's measurement (for the reaction's copy)
        self.alog = np.zeros((rec.N // a_every + 1, model.p_b))
        st = TickStruct(n=n, pb=model.p_b, nd=sens._buf.maxlen, L=sens._c[7], dt=plant.control_dt,
                        sens=sens._c[2], sens_q=_addr(sens._c[3]), ctrl=ctrl.c_step.addr,
                        ctrl_head=_addr(ctrl.f.leading_inputs(5)), mon=ctypes.cast(fz.kernel, ctypes.c_void_p).value,
                        mon_st=fz.state, br=cr._addr, fc_buf=_addr(mon.faults._fin_all), has_ref=int(not fz.momentum),
                        rule_on=int(fz.rule_on), track_ng=int(mon._periodic), gain_every=mon.opt.gain_every,
                        antimasking=int(mon.opt.antimasking), q_prev=_addr(mon._q_prev_buf), mask=_addr(cr._mask),
                        held=0 if held is None else _addr(held), tq=_addr(traj.q), tqd=_addr(traj.qd),
                        tqdd=_addr(traj.qdd), tau_a=_addr(ctrl.tau_a), tau_d=_addr(ctrl.tau_d), eps=_addr(ctrl.eps),
                        tau_cmd=_addr(ctrl.tau_cmd), a_hat=_addr(ctrl.a_hat), r=_addr(mon.status.residual),
                        thr=_addr(mon.rule._thr if fz.rule_on else mon.status.threshold), fr=cf[2],
                        fr_in=_addr(cf[3]), x=_addr(self.x), alog=_addr(self.alog), a_every=a_every)
        self._zero = np.zeros(n)
        if rec.record:
            st.rec, st.rec_w = _addr(rec._block), rec._block.shape[1]
            st.has_mom, st.has_ng = int(rec._momentum), int(rec._gain)
            st.t_meas = _addr(rec.t_meas)
        st.rec_adapt = _addr(rec.adapt)
        self._st, self._fn, self._addr = st, fn, ctypes.addressof(st)
        self._keep = (traj, held, rec, self.x, self.alog)
        self._out, self._motor = cf[4], cf[5]
        self._meas_copy = react.kind == "reflex" or getattr(react, "_damped", False)
        st.meas = _addr(self.meas)              # the noise gain's q; the reaction's latest measurement
        self._skip_until, self._backoff = 0, 1
        self.calm_steps = 0                     # steps run here (whole: their end included)
        self._loud = loud.tolist()             # the steps an event acts in (sim.fastpath.loud_steps): general ones

    # ------------------------------------------------------------------ entering and leaving
    def _enter(self, k) -> int | None:
        """Write the live state into the tick before step k; the last step the segment may run (exclusive), or
        None when step k cannot start calm."""
        plant, mon, react, ctrl = self.plant, self.mon, self.react, self.ctrl
        ms, rule = mon.status, mon.rule
        i = bisect_left(self._loud, k)
        loud_next = self._loud[i] if i < len(self._loud) else 1 << 62
        latched = ms.alarm or rule.detected      # with no reaction the run goes on after a detection
        if (loud_next == k or plant.steps != k or ms.fault is not None or (latched and react.kind != "none")
                or (mon.detect and not ms.armed)
                or mon._t_prev is None or react.hold is not None or react.applied is not None or react.braking
                or (plant.payload is not None and not plant._payload_attached)):
            return None
        st, sens = self._st, plant.sensors
        left = sens.c_ready()                   # as Sensors.sample does before its C sample
        ke = min(k + left if left else 1 << 62, loud_next)   # the segment's samples stay within the noise block
        if plant._motor is not plant._cf_motor:  # as fastpath.step does
            plant._cf[6][:] = plant._motor
            plant._cf_motor = plant._motor
        for i, (qm, qdm) in enumerate(sens._buf):
            st.dq[i], st.dqd[i] = _addr(qm), _addr(qdm)
        st.dhead, st.sk, st.zi = 0, sens._k, sens._zi
        st.samples, st.t_prev, st.implicit, st.pending = mon._samples, mon._t_prev, 0, 0
        st.freeze_lim = mon._freeze_until + TOL
        st.adapt = int(ctrl.adapt_enabled)
        cr = mon._crule
        if self.fz.rule_on:                     # as FusedResidual._run does every sample
            if mon._rscale is None:
                cr._st.has_scale = 0
            else:
                cr._st.has_scale = 1
                cr._sc[:] = mon._rscale
        self.fz.prepare(mon)                     # the state the monitor's kernel keeps a C copy of
        ng = ms.noise_gain if ms.noise_gain is not None else self._zero
        rm = ms.r_mom if ms.r_mom is not None else self._zero
        self._hold = (ng, rm)
        st.ng, st.r_mom = _addr(ng), _addr(rm)
        self.x[:self.n], self.x[self.n:] = plant._q, plant._qd
        return ke

    def _sync(self, k0, k1, states) -> None:
        """Write the tick's state back after the calm steps k0 .. k1 - 1 (all ended; states: PyBullet's last
        joint states), as the general loop would have left it."""
        m = k1 - k0
        if m <= 0:
            return
        st, plant, mon, rec = self._st, self.plant, self.mon, self.rec
        n, cdt = self.n, plant.control_dt
        # the plant and its truth log (Plant._read, _advance's quiet branch)
        plant._qdl = [s[1] for s in states]
        plant._q = np.array([s[0] for s in states])
        plant._qd = np.array(plant._qdl)
        log = plant.log
        for s in range(plant.steps + 1, plant.steps + m + 1):
            log.quiet_step(s * cdt)
        plant.steps += m
        plant.implicit_steps += st.implicit
        st.implicit = 0
        # the sensors (Sensors.sample's C branch)
        sens = plant.sensors
        views, L = sens._c[6], sens._c[7]
        for j in range(st.sk - min(m, sens._buf.maxlen) + 1, st.sk + 1):
            sens._buf.append(views[j % L])
        sens._k, sens._zi = st.sk, st.zi
        # the monitor (FusedResidual.post with code 0, _after_rule; Monitor.update's start)
        t = (k1 - 1) * cdt
        ms, rule = mon.status, mon.rule
        mon._t_prev, mon._samples = st.t_prev, st.samples
        ms.t, ms.detected_now, ms.noise_gain = t, False, mon._ng
        if self.fz.rule_on:
            cr = mon._crule
            rule._hmax = cr._st.hmax
            rule._last_thr = rule._thr
            if rule.suspect_thr is not None:
                rule.suspicious = False
            ms.active = rule.active
            ms.threshold[:] = rule.last_threshold
        ms.suspicious = rule.suspicious
        ms.freeze = False
        self.fz.take_back(mon)
        # the recorder's estimate samples, the reaction's copies
        for k in range(-(-k0 // self.a_every) * self.a_every, k1, self.a_every):
            rec.estimate(k * cdt, self.alog[k // self.a_every])
        if rec.record:
            rec._thr_seen = True
        if self._meas_copy:
            self.react.after_monitor(k1 - 1, self.meas[:n].copy(), ms, self.meas[n:].copy())

    # ------------------------------------------------------------------ the calm steps
    def run(self, k, ke):
        """Calm steps from k while k < ke; returns (k, status): the step to go on from, and None (run step k
        from its start) or the monitor's Status of step k (the controller and the monitor ran; go on after
        the monitor)."""
        if k < self._skip_until:
            return k, None
        lim = self._enter(k)
        if lim is None:
            self._back_off(k)
            return k, None
        ke = min(ke, lim)
        import pybullet as p

        plant, ctrl = self.plant, self.ctrl
        fn, addr, x, out, n = self._fn, self._addr, self.x, self._out, self.n
        body, joints, cid = plant.body, plant.joints, plant.client
        TQ, VEL, zeros = p.TORQUE_CONTROL, p.VELOCITY_CONTROL, plant._zeros
        adapt = bool(ctrl.adapt_enabled)
        k0, states, rc = k, None, GO
        while k < ke:
            rc = fn(addr, k, 0)
            if rc == CTRL_DUE:
                ctrl.finish_sample(adapt)
                rc = fn(addr, k, 1)
            if rc == NG_DUE:
                rc = self._noise_gain_step(k)
            if rc > MOTOR:
                break
            if rc:
                motor = self._motor.tolist()
                p.setJointMotorControlArray(body, joints, VEL, targetVelocities=zeros, forces=motor,
                                            physicsClientId=cid)
                plant._motor = plant._cf_motor = motor
            p.setJointMotorControlArray(body, joints, TQ, forces=out.tolist(), physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
            states = p.getJointStates(body, joints, physicsClientId=cid)
            x[:n] = [s[0] for s in states]
            x[n:] = [s[1] for s in states]
            k += 1
        else:
            fn(addr, k, 2)                       # the last step's end
        self._sync(k0, k, states)
        if k == k0:
            self._back_off(k)
        else:
            self._backoff = 1
            self.calm_steps += k - k0
        if k >= ke:
            return k, None
        # MID: step k ran the controller and the monitor's kernel; the monitor's bookkeeping as Monitor.update
        mon = self.mon
        t = k * plant.control_dt
        mon.status.t, mon.status.detected_now = t, False
        return k, self.fz.post(mon, t, self._st.code, mon.rule.detected)

    def _noise_gain_step(self, k) -> int:
        """Step k's monitor sample with the update Monitor.update makes every gain_every samples
        (`Monitor._periodic_step`: the noise gain, H^ at the measured q on the live estimate, and the uncertainty
        terms at the desired state), the rule's scale from them into its buffer, then the kernel (stage 3). The
        new values are the monitor's unless the fault checks stopped the sample (as there, where the update comes
        after them). Returns the tick's code."""
        mon, st, n, tr = self.mon, self._st, self.n, self.traj
        ng, scale, rscale = mon._periodic_step(k * self.plant.control_dt, self.meas[:n], self.meas[n:], tr.q[k],
                                               tr.qd[k], tr.qdd[k], commit=False)
        cr = mon._crule
        if self.fz.rule_on and rscale is not None:
            cr._st.has_scale = 1
            cr._sc[:] = rscale
        rc = self._fn(self._addr, k, 3)
        if rc != MID or not 0 < st.code < ACT:
            mon._ng, mon._scale, mon._rscale = ng, scale, rscale
            if mon._track_ng:
                self._hold = (ng, self._hold[1])
                st.ng = _addr(ng)
        return rc

    def _back_off(self, k) -> None:
        """No calm step from k: the next tries wait 1, 2, 4 .. 64 steps (a run whose steps are seldom calm, e.g.
        one whose friction takes the implicit path every step, pays for a try only now and then)."""
        self._skip_until = k + 1 + self._backoff
        self._backoff = min(2 * self._backoff, 64)
