"""The records of one detector on one run of the detection benchmark (`evaluate`, called by
runtime.bench.jobs.eval_job), and the event sources, contact windows, isolation and floors they are built from.

A detector is an *event source* on the run's logged residual: `RuleSource` (the shared rule |r_i - mu_i| >
k_i sigma_i + reversal band for P steps; its grid: uniform k in KS x persistence in PS) or
`seqdet.Source` (a sequential test; grid: threshold scales HS). Events are alarms as the loop would raise
them (rising edges, merged within the refractory time; restarted sequential statistics), so one definition
counts false alarms in free motion and detections of contacts (runtime.bench.scoring.score_window).

Contacts: every pulse of an impact run (truth["pulses"]) is a contact window of its own, scored and recorded
on its own (record id "<case>#<pulse>"); other contact families have one window. Per contact: detection,
delay from the true onset, premature alarms, `strength_ref` = max_i |tau_ext,i| / (k_paper,i sigma_ref,i)
with ONE noise reference for every detector (sigma_ref: calibration sigma of the paper's residual eps on that
(robot, condition)); `strong` = peak >= STRONG_N and strength_ref >= 2; isolation (runtime.control.contact_link on
the momentum residual at detection); the physical floor of the contact (min_j thr_j / |J_j^T n|).
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.bench import calibrated as CB
from armguard.runtime.bench import calibstats as CS
from armguard.runtime.bench import metrics as M
from armguard.runtime.bench import scoring as SC
from armguard.runtime.bench import seqdet as SQ
from armguard.runtime.bench.seqdet import SEQ
from armguard.runtime.bench.settings import ARM_S, GRACE_S, KS, PERSISTENCE_MS, PS, REFRACTORY_S

STRONG_N = 20.0            # N, strong contact: peak force at least this ...
STRONG_REF = 2.0           # ... and joint torque >= 2 x the reference threshold (k_paper sigma_ref)
ISO_WINDOW_S = 0.02        # s after the detection in which the momentum residual is read for isolation
ISO_BASE_S = (0.08, 0.05)  # s before the detection: the baseline subtracted (slow model error of r)


class RuleSource:
    """Alarm events of the threshold rule on z = (|r - mu| - band) / sigma (N, n): nominal k (n,), P."""

    def __init__(self, z, k, P: int, arm: int, refractory: int):
        self.z = np.asarray(z, float)
        self.k = np.asarray(k, float)
        self.P, self.arm, self.refr = int(P), arm, refractory
        self.N = len(self.z)

    def _events_of(self, over_rl, P, stop):
        a = over_rl[:stop] >= max(int(P), 1)
        return M.alarm_events(a, self.refr).tolist()

    def _rl(self, zz, k):
        over = zz > k
        over[:self.arm] = False
        return M.run_lengths(over).max(axis=1)

    def events(self, stop=None) -> list:
        return self._events_of(self._rl(self.z / self.k, 1.0), self.P, stop)

    def grid_events(self, ks, ps, stop=None) -> list:
        """[[events for P in ps] for k in ks] with k uniform over joints."""
        out = []
        for k in ks:
            rl = self._rl(self.z, k)
            out.append([self._events_of(rl, p, stop) for p in ps])
        return out


class SeqGrid:
    """seqdet.Source with the grid interface of RuleSource (grid: scales HS x one column)."""

    def __init__(self, src):
        self.src = src
        self.N = src.N

    def events(self, stop=None) -> list:
        return self.src.events(1.0, stop)

    def grid_events(self, hs, _ps=(1,), stop=None) -> list:
        return [[self.src.events(c, stop)] for c in hs]


def contact_windows(case, run, grace_s: float) -> list[dict]:
    """[{k_on, k_end, truth, index}] of the run's contacts: each pulse of an impact run (onset: its first
    step with force on its link), else the first ground-truth contact until the event's end + grace."""
    dt = run.dt
    N = len(run.t)
    pulses = case.truth.get("pulses")
    if pulses:
        force = np.asarray(run.log["contact_force"])
        out = []
        for j, p in enumerate(pulses):
            k0 = max(int(round(p["onset_s"] / dt)) - 2, 0)
            f = force[k0:min(N, k0 + 50), p["link"] - 1]
            hit = np.flatnonzero(f > 0)
            if not hit.size:
                continue
            out.append({"k_on": k0 + int(hit[0]), "k_end": min(N, int(round((p["end_s"] + grace_s) / dt))),
                        "truth": p, "index": j})
        return out
    if run.t_contact is None:
        return []
    end = case.truth.get("end_s")
    return [{"k_on": int(round(run.t_contact / dt)), "k_end": N if end is None else min(N, int(round((end + grace_s)
                                                                                                     / dt))),
             "truth": case.truth, "index": None}]


def _point_world(spec, truth, q):
    from armguard.sim.kinematics import forward_kinematics

    T = forward_kinematics(spec, q)[truth["link"]]
    return T[:3, :3] @ np.asarray(truth["point"], float) + T[:3, 3]


def floors(spec, truth, q, thr_by_det: dict) -> dict:
    """Physical floor (N) of one contact for each threshold vector (n,) N m: min_j thr_j / |J_j^T n|."""
    from armguard.runtime.control.contact_link import floor_force, segments

    if "point" not in truth or "direction" not in truth:
        return {}
    o, z, _ = segments(spec, q)
    p = _point_world(spec, truth, q)
    return {k: (None if thr is None else floor_force(o, z, truth["link"], p, truth["direction"], thr))
            for k, thr in thr_by_det.items()}


def isolate_at(r_mom, q, k_det: int, spec, mu, sigma, dt: float) -> dict:
    """Isolation from the momentum residual (N, n) read within ISO_WINDOW_S after the detection step
    (the sample of largest |r - base| / sigma), baseline base = its mean ISO_BASE_S before: the default
    (nested) rule's link, |F| and point, and by_rule: each rule's link (contact_link.RULES) on the same sample."""
    from armguard.runtime.control.contact_link import isolate

    r = np.asarray(r_mom, float)
    a, b = max(k_det - int(round(ISO_BASE_S[0] / dt)), 0), max(k_det - int(round(ISO_BASE_S[1] / dt)), 1)
    base = r[a:b].mean(axis=0) if b > a else np.asarray(mu, float)
    w = r[k_det:min(len(r), k_det + int(round(ISO_WINDOW_S / dt)) + 1)] - base
    k = k_det + int(np.argmax(((w / np.asarray(sigma, float)) ** 2).sum(axis=1)))
    if not (np.all(np.isfinite(r[k] - base)) and np.all(np.isfinite(q[k]))):     # a run whose residual blew up
        none = {"link": None}
        return {"link": None, "magnitude_N": None, "k": int(k), "point": None, "by_rule": {"nested": none,
                                                                                         "evidence": dict(none)}}
    got = isolate(r[k] - base, q[k], spec, sigma, n_axial=6, n_radial=4)
    alt = isolate(r[k] - base, q[k], spec, sigma, rule="evidence", n_axial=6, n_radial=4)
    return {"link": got["link"], "magnitude_N": got["magnitude"], "k": int(k), "point": got["point"],
            "by_rule": {"nested": {"link": got["link"]}, "evidence": {"link": alt["link"], "point": alt["point"]}}}


def isolation_record(c, q, kd: int, truth: dict, force, dt: float) -> dict:
    """isolate_at on the run's momentum residual, scored against the truth's link (for every rule, in
    by_rule); correct is None when the truth names no link (the cup: the contact is found by the ground truth,
    not planned on a link). point_error_m: distance from the fitted point to the true one (m)."""
    iso = isolate_at(c["r_mom"], q, kd, c["spec"], c["mom_mu"], c["mom_sigma"], dt)
    k = iso.pop("k")
    named = "link" in truth and iso["link"] is not None      # no link named: left out, as the cup is
    iso["correct"] = (iso["link"] == truth["link"]) if named else None
    iso["true_N"] = float(force[k])
    for rule, got in iso["by_rule"].items():
        got["correct"] = (got["link"] == truth["link"]) if named else None
    if named and "point" in truth:          # the fitted point against the true one, both in world at q[k]
        p = _point_world(c["spec"], truth, q[k])
        iso["point_error_m"] = round(float(np.linalg.norm(np.asarray(iso["point"]) - p)), 4)
        ev = iso["by_rule"]["evidence"]
        ev["point_error_m"] = round(float(np.linalg.norm(np.asarray(ev.pop("point")) - p)), 4)
    else:
        iso["by_rule"]["evidence"].pop("point", None)
    iso.pop("point")
    return iso


def score_contacts(case, det, run, src, grid, ctx_eval) -> list[dict]:
    """One record body per contact window of the run (see the module docstring). ctx_eval: dict with
    dt, arm, grace_s, ks, ps (grid axes), thr (n,) or None (this detector's threshold, N m), P (its
    persistence, samples; for the oracle delay `metrics.oracle_delay_ms`), thr_ref (n,),
    spec, r_mom (N, n) or None, mom_mu, mom_sigma, paper (RuleSource of the paper's rule or None)."""
    c = ctx_eval
    dt, N = run.dt, len(run.t)
    wins = contact_windows(case, run, c["grace_s"])
    if not wins:
        return []
    events = src.events()
    gev = src.grid_events(*grid)
    pev = c["paper"].events() if c.get("paper") is not None else None
    force = np.asarray(run.log["contact_force"]).sum(axis=1)
    tau_ext = np.asarray(run.log["tau_ext"])
    q = np.asarray(run.log["q"])
    out, k_prev = [], c["arm"]
    for w in wins:
        k_on, k_end, tr = w["k_on"], w["k_end"], w["truth"]
        if case.closed_loop:                       # the in-loop detection drove the reaction
            kd = None if run.t_detect is None else int(round(run.t_detect / dt)) - 1
            s = {"k_detect": kd if kd is not None and k_on <= kd < k_end else None,
                 "premature": int(kd is not None and kd < k_on)}
        else:
            s = SC.score_window(events, k_on, k_end, k_prev)
        kd = s["k_detect"]
        t_on = k_on * dt
        t_det = None if kd is None else (kd + 1) * dt
        peak = float(tr.get("peak_N") or force[k_on:k_end].max(initial=0.0))
        sref = M.strength(tau_ext[k_on:k_end], c["thr_ref"])
        rec = {"t_contact_s": t_on, "detected": kd is not None, "t_detect_s": t_det,
               "delay_ms": M.delay_ms(t_det, t_on), "premature": s["premature"] > 0,
               "alarms_before": s["premature"], "peak_N": peak, "strength_ref": sref,
               "strong": bool(peak >= STRONG_N and sref >= STRONG_REF),
               "strength": None if c["thr"] is None else M.strength(tau_ext[k_on:k_end], c["thr"]),
               "oracle_delay_ms": (None if c["thr"] is None or c.get("P") is None
                                   else M.oracle_delay_ms(tau_ext[k_on:k_end], c["thr"], c["P"], dt)),
               "roc_delay_ms": [[None if SC.first_event_in(e, k_on, k_end) is None else
                                 round((SC.first_event_in(e, k_on, k_end) + 1 - k_on) * dt * 1e3, 3) for e in row]
                                for row in gev]}
        if pev is not None:
            kp = SC.first_event_in(pev, k_on, k_end)
            rec["paper_detected"] = kp is not None
            rec["paper_delay_ms"] = None if kp is None else (kp + 1 - k_on) * dt * 1e3
        if kd is not None:
            rec["force_at_detect_N"] = float(force[kd])
            if c.get("r_mom") is not None:
                rec["isolation"] = isolation_record(c, q, kd, tr, force, dt)
        fl = floors(c["spec"], tr, q[min(k_on, N - 1)], {"floor_N": c["thr"], "floor_ref_N": c["thr_ref"]})
        rec.update(fl)
        if w["index"] is not None:
            rec["pulse"] = w["index"]
            rec["truth"] = tr
        out.append(rec)
        k_prev = k_end
    return out


def free_counts(src, grid, stop: int, arm: int, dt: float) -> dict:
    """Alarms of a collision-free stretch [arm, stop): nominal and over the grid."""
    ev = src.events(stop)
    return {"alarms": len(ev), "exposure_s": (stop - arm) * dt, "alarm_steps": ev[:20],
            "roc_alarms": [[len(e) for e in row] for row in src.grid_events(*grid, stop=stop)]}


# --- the records of one detector on one run (runtime.bench.jobs.eval_job) ------------------------

def _sources(det, run, r, cal, extra, n, arm, refr, P):
    """(event source, grid, threshold N m or None, paper-rule source or None, over, arm, arming) of one detector
    on one run; with the calibrated arming (the entry's rule) the rule runs from its min_s at k_unarmed and at k
    from the instant the criterion arms it (offline_arming), else from `arm` at k."""
    from armguard.runtime.scenarios.build import paper_k

    if det in SEQ:
        src = SeqGrid(SQ.Source(cal[det], r, arm, refr))
        return src, (SQ.HS, (1,)), None, None, src.src.stat() > 1.0, arm, None
    c = cal[det]
    band = c.get("rule") is None or c["rule"]["reversal_band"]
    z = CS.excess(r, c["mu"], c["sigma"], extra if band else 0.0)
    armed = None
    ar = (c.get("rule") or {}).get("arming")
    if ar:
        z, arm, t_arm, by = CB.offline_arming(run.t[:len(z)], z, c["k"], P, ar)
        armed = {"t_s": t_arm, "by": by, "after_s": t_arm - float(run.t[0])}
    src = RuleSource(z, c["k"], P, arm, refr)
    paper = RuleSource(M.deviation(r, c["mu"], c["sigma"]), paper_k(n), P, arm, refr)
    thr = np.asarray(c["k"]) * np.asarray(c["sigma"])
    return src, (KS, PS), thr, paper, (z / np.asarray(c["k"])).max(axis=1) > 1.0, arm, armed


def evaluate(case, det, run, r, cal, extra, model, baseline=None) -> list[dict]:
    """The records of one detector on one run: per contact window (each pulse of an impact run) detection,
    delay, grid delays, strength against the shared reference, isolation, floor (evaluate.score_contacts);
    per free run the false alarms (nominal and over the grid); masking, residual statistics, parameter
    error, closed-loop outcome."""
    from armguard.runtime.scenarios.build import paper_k

    dt, r = run.dt, np.asarray(r, float)
    N, n = r.shape
    P = int(round(PERSISTENCE_MS * 1e-3 / dt))
    arm = int(round(ARM_S / dt))
    refr = int(round(REFRACTORY_S / dt))
    src, grid, thr, paper, over, arm, armed = _sources(det, run, r, cal, extra, n, arm, refr, P)
    force = np.asarray(run.log["contact_force"]).sum(axis=1)
    t_c = run.t_contact
    rec = {"case": case.id, "robot": case.robot, "scenario": case.family, "condition": case.condition,
           "seed": case.seed, "detector": det, "closed_loop": case.closed_loop, "truth": case.truth,
           "duration_s": N * dt, "contact": t_c is not None and case.family not in ("free", "payload_step"),
           "in_loop_t_detect_s": run.t_detect, "fault": getattr(run, "fault", None), "armed": armed,
           "in_loop_armed": getattr(run, "armed", None),
           "timing": {"sim_wall_s": run.wall_s, "us_per_step": run.step_us.get("total")}}
    ev = src.events()
    rec["first_alarm_s"] = None if not ev else (ev[0] + 1) * dt     # = the in-loop rule's (open loop)
    if case.truth.get("placement_failed"):
        rec["excluded"] = "no body placement"
    ref = cal.get("reference", cal["adaptive"])     # adaptive's unfiltered eps (older results: adaptive's)
    ce = {"dt": dt, "arm": arm, "grace_s": GRACE_S, "thr": thr, "P": P, "spec": model.spec,
          "thr_ref": paper_k(n) * np.asarray(ref["sigma"]), "paper": paper,
          "r_mom": run.log.get("r_mom") if "r_mom" in run.log else (r if det == "momentum" else None),
          "mom_mu": cal["momentum"]["mu"], "mom_sigma": cal["momentum"]["sigma"]}
    bodies = []
    if rec["contact"]:
        bodies = score_contacts(case, det, run, src, grid, ce)
        wins = contact_windows(case, run, GRACE_S)
        if case.family in ("push", "rest") and bodies:
            bodies[0]["over_s"], bodies[0]["over_fraction"] = M.time_over(over[:, None], 0.5, force > 0, dt)
        mask = (np.arange(N) >= arm) & (np.arange(N) < (wins[0]["k_on"] if wins else N))
        if not bodies:
            rec["contact"] = False
    if not rec["contact"]:
        stop = N
        if case.family == "payload_step":
            k_att = int(round(case.truth["attach_s"] / dt))
            e = np.asarray(ev, int)
            rec["alarms_at_step"] = int(((e >= k_att) & (e < k_att + int(3.0 / dt))).sum())
            rec["alarms_after_3s"] = int((e >= k_att + int(3.0 / dt)).sum())
            rec["alarm_after_step"] = bool((e >= k_att).any())
            stop = k_att
        rec.update(free_counts(src, grid, stop, arm, dt))
        rec["paper_alarms"] = None if paper is None else len(paper.events(stop))
        if case.closed_loop:                   # stopped by a false alarm before reaching the obstacle
            rec["premature"] = run.t_detect is not None
        mask = (np.arange(N) >= arm) & (np.arange(N) < stop)
    rec["residual_mean"], rec["residual_sigma"] = M.residual_stats(r, mask)
    if det.startswith("adaptive") and det not in SEQ and case.family != "payload_step" and len(run.a_log):
        e = M.param_error(run.a_log, run.a_true)
        rec["param"] = {"initial": float(e[0]), "final": float(e[-1]),
                        "t_conv_s": M.convergence_time(run.a_log_t, e, 0.1)}
    # a run whose adaptive estimate ran away (the residual 20x its calibrated sigma) is flagged
    sig0 = cal[det if det not in SEQ else SEQ[det][0]]["sigma"]
    rec["diverged"] = bool(not np.all(np.isfinite(r)) or np.nanmax(np.asarray(rec["residual_sigma"], float)
                                                                      / np.asarray(sig0)) > 20.0)
    if case.closed_loop:
        rec["closed"] = _closed(case, run, force, baseline, model)
    if not bodies:
        return [rec]
    out = []
    for b in bodies:
        x = {**rec, **b}
        if "pulse" in b:
            x["case"], x["run_case"] = f"{case.id}#{b['pulse']}", case.id
        out.append(x)
    # pulses this run never reached (it ended early: a fault stop) get an excluded record, so that every
    # detector has the same records and the metrics leave them out for all
    seen = {b.get("pulse") for b in bodies}
    fault = getattr(run, "fault", None)
    for j, p in enumerate(case.truth.get("pulses") or ()):
        if j in seen:
            continue
        why = ("run ended before the pulse" if p["onset_s"] >= N * dt else "no contact force in the pulse window")
        if fault is not None:
            why += f" (fault {fault['kind']} on joint {fault['joint']} at {fault['t_s']:.3f} s)"
        out.append({**rec, "case": f"{case.id}#{j}", "run_case": case.id, "pulse": j, "detected": False,
                    "delay_ms": None, "strong": False, "excluded": why})
    return out


def _closed(case, run, force, baseline, model) -> dict:
    from armguard.sim.kinematics import forward_kinematics

    dt = run.dt
    held = float(force[-int(0.2 / dt):].mean()) if len(force) else 0.0
    out = {"peak_force_N": float(force.max()) if len(force) else 0.0, "held_force_N": held,
           "baseline_peak_force_N": float(np.asarray(baseline.log["contact_force"]).sum(axis=1).max())}
    if run.t_detect is not None:
        k0 = int(round(run.t_detect / dt)) - 1
        q = np.asarray(run.log["q"])[k0:k0 + 600:5]
        ee = np.array([forward_kinematics(model.spec, qi)[-1][:3, 3] for qi in q])
        out["stop_distance_m"] = M.stopping_distance(ee, 0)
    if case.family == "body" and "region" in case.truth:
        out["iso"] = M.iso_check(out["peak_force_N"], held, case.truth["region"])
        out["baseline_iso"] = M.iso_check(out["baseline_peak_force_N"], float(np.asarray(
            baseline.log["contact_force"]).sum(axis=1)[-200:].mean()), case.truth["region"])
    if case.family == "cup":
        cup = run.obstacles.get("cup1", {})
        out.update({"cup_crushed": bool(cup.get("crushed")), "cup_peak_N": cup.get("peak_force"),
                    "baseline_cup_crushed": bool(baseline.obstacles.get("cup1", {}).get("crushed"))})
    return out
