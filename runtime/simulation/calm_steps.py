"""The simulated loop's calm steps with one C call each (`armguard_tick`, runtime/native/csrc/tick.c).

A calm step is the common one: the plant in a quiet period on its C friction and C sensor sample, the adaptive
controller between filtered samples on its C step, the monitor armed on its fused sample with nothing raised,
no reaction engaged. `simulation.loop.simulate` runs such steps here, each as three PyBullet calls and one C
call, with Python continuations for the controller's filtered samples (`AdaptiveController.finish_sample`) and
the monitor's noise-gain updates (`_noise_gain_step`).
Every other step, and every step the tick hands back (see armguard_tick), runs `simulate`'s own sequence: the
state that sequence reads (the plant's, the sensors', the monitor's, the recorder's) is written back before
(`_sync`). The same kernels on the same inputs: the run is the same bit for bit (tests/test_calm_steps.py).
"""

from __future__ import annotations

import ctypes
from bisect import bisect_left

import numpy as np

from armguard.runtime.control.faultcheck import TOL
from armguard.runtime.control.native_monitor import ACT
from armguard.runtime.native.tick import MAXD, TickStruct

GO, MOTOR, CTRL_DUE, MID, NG_DUE = 0, 1, 3, 4, 5     # armguard_tick's returns


def _addr(a) -> int:
    return a.__array_interface__["data"][0]


def _f64(a) -> bool:
    return isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous


class CalmSteps:
    """Bound to one simulated run; `bind` returns None when its set-up has no calm steps the tick covers."""

    @classmethod
    def bind(cls, model, plant, ctrl, mon, react, traj, held, rec, a_every, pass_ref):
        from armguard.sim.plant_native import loud_steps  # the simulator side (pybullet): imported when used

        ok, _ = cls.supports(model, plant, ctrl, mon, react, traj, held, pass_ref)
        if not ok:
            return None
        loud = loud_steps(plant, rec.N)
        if loud is None:
            return None
        return cls(model, plant, ctrl, mon, react, traj, held, rec, a_every, mon.native().fused, loud)

    @staticmethod
    def supports(model, plant, ctrl, mon, react, traj, held, pass_ref) -> tuple[bool, str]:
        """Whether a run's set-up has calm steps the tick covers: (ok, the first reason why not)."""
        fz, sens = mon.native().fused, plant.sensors.native()
        why = [
            (getattr(model.lib, "armguard_tick", None) is None, "the library lacks armguard_tick"),
            (fz is None, "the monitor has no fused sample (control.native_monitor: see its supports)"),
            (fz is not None and not fz.momentum and not pass_ref, "the residual detector without the reference torque"),
            (getattr(ctrl, "c_step", None) is None, "the controller has no C step (controllers._CtrlStep.bind)"),
            (ctrl.f.leading_inputs(5) is None, "the controller's inputs are not one block"),
            (plant.native() is None, "the plant's friction has no C form (Stribeck, or no kernel)"),
            (sens is None, "the sensors' sample is not the C one (faults, a delay fault's history, no kernel)"),
            (bool(plant.obstacles) or plant.has_penalty, "obstacles"),
            (plant.substeps != 1, "physics substeps"),
            (sens is not None and sens.delay_len > MAXD, f"a sensor delay longer than {MAXD - 1} steps"),
            (not mon.opt.check_faults, "fault checks off"),
            (not all(_f64(a) for a in (traj.q, traj.qd, traj.qdd)), "a trajectory not in contiguous float64"),
            (held is not None and not (held.dtype == np.bool_ and held.flags.c_contiguous), "held not contiguous bool"),
            (react.kind not in ("none", "stop", "brake", "float", "reflex"), f"reaction {react.kind!r}"),
        ]
        for bad, reason in why:
            if bad:
                return False, reason
        return True, ""

    def __init__(self, model, plant, ctrl, mon, react, traj, held, rec, a_every, fz, loud):
        fn = model.lib.armguard_tick
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_long, ctypes.c_int]
        self.plant, self.ctrl, self.mon, self.react, self.rec, self.fz = plant, ctrl, mon, react, rec, fz
        self.traj = traj
        n = model.n
        self.n, self.a_every = n, a_every
        sens, cf, nat = plant.sensors.native(), plant.native(), mon.native()
        cr = nat.rule
        self.x = np.zeros(2 * n)
        self.meas = np.zeros(2 * n)          # the last calm step's measurement (for the reaction's copy)
        self.alog = np.zeros((rec.N // a_every + 1, model.p_b))
        st = TickStruct(n=n, pb=model.p_b, nd=sens.delay_len, L=sens.ring_len, dt=plant.control_dt,
                        sens=sens.address, sens_q=_addr(sens.q_in), ctrl=ctrl.c_step.addr,
                        ctrl_head=_addr(ctrl.f.leading_inputs(5)), mon=ctypes.cast(fz.kernel, ctypes.c_void_p).value,
                        mon_st=fz.state, br=cr.address, fc_buf=_addr(nat.checks.sample), has_ref=int(not fz.momentum),
                        rule_on=int(fz.rule_on), track_ng=int(nat.periodic), gain_every=mon.opt.gain_every,
                        antimasking=int(mon.opt.antimasking), q_prev=_addr(nat.q_prev), mask=_addr(cr.mask),
                        held=0 if held is None else _addr(held), tq=_addr(traj.q), tqd=_addr(traj.qd),
                        tqdd=_addr(traj.qdd), tau_a=_addr(ctrl.tau_a), tau_d=_addr(ctrl.tau_d), eps=_addr(ctrl.eps),
                        tau_cmd=_addr(ctrl.tau_cmd), a_hat=_addr(ctrl.a_hat), r=_addr(mon.status.residual),
                        thr=_addr(mon.rule.step_threshold if fz.rule_on else mon.status.threshold), fr=cf.address,
                        fr_in=_addr(cf.inputs), x=_addr(self.x), alog=_addr(self.alog), a_every=a_every)
        self._zero = np.zeros(n)
        block, has_mom, has_ng = rec.native()
        if rec.record:
            st.rec, st.rec_w = _addr(block), block.shape[1]
            st.has_mom, st.has_ng = int(has_mom), int(has_ng)
            st.t_meas = _addr(rec.t_meas)
        st.rec_adapt = _addr(rec.adapt)
        self._st, self._fn, self._addr = st, fn, ctypes.addressof(st)
        self._keep = (traj, held, rec, self.x, self.alog)
        self._cf, self._rule = cf, cr
        self._meas_copy = react.kind == "reflex" or getattr(react, "_damped", False)
        st.meas = _addr(self.meas)              # the noise gain's q; the reaction's latest measurement
        self._skip_until, self._backoff = 0, 1
        self.calm_steps = 0                     # steps run here (whole: their end included)
        self._loud = loud.tolist()             # the steps an event acts in (sim.plant_native.loud_steps): general ones

    # ------------------------------------------------------------------ entering and leaving
    def _enter(self, k) -> int | None:
        """Write the live state into the tick before step k; the last step the segment may run (exclusive), or
        None when step k cannot start calm."""
        plant, mon, ctrl = self.plant, self.mon, self.ctrl
        ms = mon.status
        i = bisect_left(self._loud, k)
        loud_next = self._loud[i] if i < len(self._loud) else 1 << 62
        t_prev, _, _, samples, scale, freeze_until = mon.clock()
        if self.why_not_calm(k, loud_next, t_prev):
            return None
        st, sens = self._st, plant.sensors
        left = sens.c_ready()                   # as Sensors.sample does before its C sample
        ke = min(k + left if left else 1 << 62, loud_next)   # the segment's samples stay within the noise block
        self._cf.sync_motors(plant)              # as NativeFriction.step does
        line, sk, zi = sens.delay_line()
        for i, (qm, qdm) in enumerate(line):
            st.dq[i], st.dqd[i] = _addr(qm), _addr(qdm)
        st.dhead, st.sk, st.zi = 0, sk, zi
        st.samples, st.t_prev, st.implicit, st.pending = samples, t_prev, 0, 0
        st.freeze_lim = freeze_until + TOL
        st.adapt = int(ctrl.adapt_enabled)
        if self.fz.rule_on:                     # as FusedResidual._run does every sample
            self._rule.set_scale(scale)
        self.fz.prepare(mon)                     # the state the monitor's kernel keeps a C copy of
        ng = ms.noise_gain if ms.noise_gain is not None else self._zero
        rm = ms.r_mom if ms.r_mom is not None else self._zero
        self._hold = (ng, rm)
        st.ng, st.r_mom = _addr(ng), _addr(rm)
        self.x[:self.n], self.x[self.n:] = plant.q_now, plant.qd_now
        return ke

    def why_not_calm(self, k, loud_next, t_prev) -> str:
        """Why step k cannot start calm ("" when it can): the state of the run at k (`supports`: its set-up)."""
        plant, mon, react = self.plant, self.mon, self.react
        ms = mon.status
        if loud_next == k:
            return "an event acts in this step"
        if plant.steps != k or t_prev is None:
            return "the plant or the monitor is not at this step"
        if ms.fault is not None:
            return "the monitor has faulted"
        if (ms.alarm or mon.rule.detected) and react.kind != "none":   # with no reaction the run goes on
            return "a detection with a reaction"
        if mon.detect and not ms.armed:
            return "the rule is not armed yet"
        if mon.following_load:
            return "the monitor follows a load change"
        if react.hold is not None or react.applied is not None or react.braking:
            return "a reaction is engaged"
        if plant.payload is not None and not plant.payload_attached:
            return "the payload is not attached yet"
        return ""

    def _sync(self, k0, k1, states) -> None:
        """Write the tick's state back after the calm steps k0 .. k1 - 1 (all ended; states: PyBullet's last
        joint states), as the general loop would have left it."""
        m = k1 - k0
        if m <= 0:
            return
        st, plant, mon, rec = self._st, self.plant, self.mon, self.rec
        n, cdt = self.n, plant.control_dt
        # the plant and its truth log, the sensors (Sensors.sample's C branch)
        plant.resume(states, m, st.implicit)
        st.implicit = 0
        plant.sensors.resume(st.sk, st.zi, m)
        # the monitor (Monitor.native_sample_done with code 0; Monitor.update's start)
        t = (k1 - 1) * cdt
        ms, rule = mon.status, mon.rule
        mon.native_ran(st.t_prev, st.samples)
        ms.t, ms.detected_now, ms.noise_gain = t, False, mon.noise_gain
        if self.fz.rule_on:
            rule.took_native(self._rule.struct.hmax)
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
            rec.threshold_seen()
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
        cf = self._cf
        fn, addr, x, out, n = self._fn, self._addr, self.x, cf.out, self.n
        body, joints, cid = plant.body, plant.joints, plant.client
        TQ, VEL, zeros = p.TORQUE_CONTROL, p.VELOCITY_CONTROL, plant.zeros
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
                motor = cf.motor.tolist()
                p.setJointMotorControlArray(body, joints, VEL, targetVelocities=zeros, forces=motor,
                                            physicsClientId=cid)
                cf.set_motors(plant, motor)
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
        tr = self.traj
        mon.desired_now(None, None, tr.q[k], tr.qd[k], tr.qdd[k])
        return k, self.fz.post(mon, t, self._st.code, mon.rule.detected)

    def _noise_gain_step(self, k) -> int:
        """Step k's monitor sample with the update Monitor.update makes every gain_every samples
        (`Monitor.periodic_update`: the noise gain, H^ at the measured q on the live estimate, and the uncertainty
        terms at the desired state), the rule's scale from them into its buffer, then the kernel (stage 3). The
        new values are the monitor's unless the fault checks stopped the sample (as there, where the update comes
        after them). Returns the tick's code."""
        mon, st, n, tr = self.mon, self._st, self.n, self.traj
        ng, scale, rscale = mon.periodic_update(k * self.plant.control_dt, self.meas[:n], self.meas[n:], tr.q[k],
                                                tr.qd[k], tr.qdd[k], commit=False)
        if self.fz.rule_on and rscale is not None:
            self._rule.set_scale(rscale)
        rc = self._fn(self._addr, k, 3)
        if rc != MID or not 0 < st.code < ACT:
            mon.set_periodic(ng, scale, rscale)
            if ng is not None:
                self._hold = (ng, self._hold[1])
                st.ng = _addr(ng)
        return rc

    def _back_off(self, k) -> None:
        """No calm step from k: the next tries wait 1, 2, 4 .. 64 steps (a run whose steps are seldom calm, e.g.
        one whose friction takes the implicit path every step, pays for a try only now and then)."""
        self._skip_until = k + 1 + self._backoff
        self._backoff = min(2 * self._backoff, 64)
