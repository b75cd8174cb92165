"""The detection benchmark's report (runtime.bench_detection): report.md, and rewriting a result folder.

write_all(out_dir, results) writes results.json, report.md and the plots atomically (temp + rename);
rebuild(out_dir) recomputes the tables from the stored records (no simulation). The tables themselves are
runtime.bench_results; matplotlib is imported lazily (runtime.bench_plots).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from armguard.runtime.bench import metrics as M
from armguard.runtime.bench.results import (  # noqa: F401  (re-exported for bench_detection / plots / tests)
    DETS,
    HEAD,
    _atomic,
    _cfg,
    _clean,
    _edges,
    _sel,
    build_results,
    force_tables,
    headline,
    roc_tables,
    write_results,
)


def rebuild(out_dir) -> dict:
    """Recompute the derived tables of out_dir/results.json from its records with the current code and
    rewrite results.json, report.md and the plots (no simulation)."""
    from armguard.runtime.bench.detection import KS, PS

    out_dir = Path(out_dir)
    res = json.loads((out_dir / "results.json").read_text())
    recs = res["records"]
    robots = sorted({r["robot"] for r in recs})
    res.update({"config": _cfg(), "headline": {rb: headline(recs, rb) for rb in robots},
                "roc": {rb: roc_tables(recs, rb, KS, PS) for rb in robots},
                "force": force_tables(recs, robots),
                "aggregate": M.aggregate(recs)})
    write_all(out_dir, res)
    return res


def write_all(out_dir, results) -> None:
    """results.json, the plots and report.md into out_dir (with out_dir/ablation.json, if there, in the
    report)."""
    out_dir = Path(out_dir)
    abl = out_dir / "ablation.json"
    if abl.exists():
        results["ablation"] = json.loads(abl.read_text())
    write_results(out_dir / "results.json", results)
    from armguard.runtime.bench.plots import plots

    plots(out_dir, results)
    text = report(results)
    _atomic(out_dir / "report.md", lambda tmp: Path(tmp).write_text(text))


# --- report.md -------------------------------------------------------------------------------------

def _f(x, nd=1, unit=""):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{nd}f}{unit}"


def _frac(a, b):
    return "–" if not b else f"{a}/{b} ({100 * a / b:.0f} %)"


def _vec(v, nd=2):
    return "–" if v is None else "[" + ", ".join(_f(x, nd) for x in v) + "]"


def _links(d, nd=0):
    return "–" if not d else ", ".join(f"{k}: {_f(v, nd)}" for k, v in sorted(d.items(), key=lambda kv: int(kv[0])))


def _ci(d):
    if not d:
        return "–"
    return ", ".join(f"{k}: [{_f(v[0], 0)}, {_f(v[1], 0)}]" for k, v in sorted(d.items(), key=lambda kv: int(kv[0])))


def _k_rule_text(cfg) -> str:
    """How k (and the arming) were chosen, by the results' k_rule (results without one: the margin rule)."""
    rule = cfg.get("k_rule", "margin")
    if rule == "calibrate":
        return ("k, the friction band and the arming as `armguard calibrate` chooses them (tail fit at 0.1 false "
                "alarms per hour, floor 3; quiet arming criterion)")
    if rule == "tail":
        return "k = the tail fit at 0.1 false alarms per hour floored at the paper's k, armed 0.2 s after the start"
    return f"k = {cfg.get('margin', 1.4)} x the largest persistent deviation seen there, armed 0.2 s after the start"


def _headline_md(rb, h, roc) -> list[str]:
    L = [f"## Headline: {rb}, noise + friction + payload", "",
         "Threshold rule (adaptive, adaptive+, pdff, momentum, id): |r_i - mu_i| > k_i sigma_i + 2 Fc^_i "
         "exp(-(qd_d,i / 0.05)^2) for 5 ms on any joint, k_i (and the band's use and the arming) calibrated on "
         "collision-free runs (below). "
         "`id`: the monitor's inverse-dynamics residual (state-variable filter, jobs.ID_BANDWIDTH) on the "
         "adaptive run's logged measurements, open-loop cases only. "
         "`<residual>+cusum` / `+mahal`: sequential tests on the same logged residual (runtime.bench.seqdet). "
         "Impacts: every pulse of the force sweep (5-150 N, 20-200 ms, every link). Strong: peak >= 20 N and "
         "joint torque >= 2 x k_paper sigma of adaptive's eps (one reference for every detector). An alarm up "
         "at the onset is a false alarm, not a detection.", "",
         "| detector | false alarms in free motion | impacts detected | strong detected | strong delay median / "
         "p95, ms | F90 at 100 ms per link, N | its 95 % CI, N | physical floor per link (own threshold / "
         "reference), N | isolation (correct link) | push detected |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for det, x in h.items():
        fa = (f"{x['false_alarms']} in {x['free_hours']:.2f} h" if "free_hours" in x else "–")
        if x.get("false_alarms_in_fault_runs"):
            fa += f" ({x['false_alarms_in_fault_runs']} in {x['free_runs_with_fault']} run(s) stopped by a fault)"
        ds = x.get("strong_delay_ms", {})
        fl = x.get("floor_N") or {}
        flr = x.get("floor_ref_N") or {}
        floor = ", ".join(f"{k}: {_f(fl.get(k), 0)} / {_f(flr.get(k), 0)}" for k in sorted(flr, key=int)) or "–"
        iso = x.get("isolation_accuracy")
        iso_s = "–" if iso is None else f"{100 * iso:.0f} % of {x.get('isolated')}"
        ev = (x.get("isolation_accuracy_by_rule") or {}).get("evidence")
        if ev is not None:
            iso_s += f" (evidence rule {100 * ev:.0f} %)"
        L.append(f"| {det} | {fa} | {_frac(x.get('impacts_detected', 0), x.get('impacts', 0))} | "
                 f"{_frac(x.get('strong_detected', 0), x.get('strong_impacts', 0))} | "
                 f"{_f(ds.get('median'), 0)} / {_f(ds.get('p95'), 0)} | {_links(x.get('min_detectable_N'))} | "
                 f"{_ci(x.get('F90_ci_N'))} | {floor} | "
                 f"{iso_s} | "
                 f"{_frac(x.get('push_detected', 0), x.get('push_runs', 0))} |")
    ua = [(det, x) for det, x in h.items() if x.get("unarmed_s")]
    if ua:
        L += ["", "Unarmed time (the calibrated arming: the rule at its unarmed level k_unarmed until the quiet "
              "criterion arms it at k; free and impact runs):", ""]
        L += [f"- {det}: median {_f(x['unarmed_s'].get('median'), 3)} s, p95 {_f(x['unarmed_s'].get('p95'), 3)} s, "
              f"max {_f(x['unarmed_s'].get('max'), 3)} s after the start of {x['unarmed_s'].get('n')} runs; "
              f"{x['arm_timeouts']} armed by the max_s bound" for det, x in ua]
    L += ["", "Targets:"]
    for det, x in h.items():
        bits = []
        if "free_hours" in x:
            bits.append(("OK" if x["false_alarms"] == 0 and x["free_hours"] >= 1.0 else "MISSED")
                        + f" 0 false alarms in >= 1 h ({x['false_alarms']} in {x['free_hours']:.3f} h)")
        med = x.get("strong_delay_ms", {}).get("median")
        if med is not None:
            bits.append(("OK" if med <= 10 else "MISSED") + f" strong-impact median delay <= 10 ms ({med:.0f} ms)")
        iso = x.get("isolation_accuracy")
        if iso is not None:
            bits.append(("OK" if iso >= 0.9 else "MISSED") + f" isolation >= 0.9 ({iso:.2f})")
        f90 = x.get("min_detectable_N") or {}
        flr = x.get("floor_N") or {}
        within = [k for k in f90 if f90[k] is not None and flr.get(k) and f90[k] <= 1.5 * flr[k]]
        if f90:
            bits.append(f"F90 within 1.5 x own floor on links {within or 'none'} of {sorted(f90, key=int)}")
        L.append(f"- {det}: " + "; ".join(bits))
    if roc:
        L += ["", "At equal false alarms per hour (free runs; most sensitive grid point at or below the rate; "
              "strong impacts; curves: delay_vs_fa.png):", "",
              "| detector | " + " | ".join(f"<= {lv:g}/h: k or scale, strong detected, delay median ms"
                                        for lv in (0.0, 1.0, 5.0)) + " |", "|---|---|---|---|"]
        for det, d in roc.items():
            cells = []
            for lv in ("0.0", "1.0", "5.0"):
                c = d.get("at_fa", {}).get(lv)
                cells.append("–" if c is None else f"{c['k']:.2f}, {100 * c['strong_rate']:.0f} %, "
                             f"{_f(c['strong_median_delay_ms'], 0)}")
            L.append(f"| {det} | " + " | ".join(cells) + " |")
    return L + [""]


def findings(results, rb) -> list[str]:
    """Measured reasons behind the headline figures (pulse widths, masking, divergence)."""
    records, L = results["records"], []
    cal = results["calibration"].get(f"{rb}/{HEAD}", {})
    for det in DETS:
        imp = _sel(records, rb, det, "impact", HEAD)
        strong = [r for r in imp if r.get("strong")]
        miss = [r for r in strong if not r["detected"]]
        hit = [r for r in strong if r["detected"]]
        width = lambda rs: [1e3 * (r["truth"]["end_s"] - r["truth"]["onset_s"]) for r in rs]  # noqa: E731
        if miss:
            L.append(f"- {det}: the {len(miss)} missed impacts >= 2x threshold are short pulses (width median "
                     f"{np.median(width(miss)):.0f} ms vs {_f(np.median(width(hit)) if hit else None, 0)} ms for the "
                     f"detected ones; reference strength median {np.median([r['strength_ref'] for r in miss]):.1f}): "
                     f"the residual "
                     f"follows tau_ext through the closed loop (eps) or the observer's first-order lag (1/K_O).")
        if hit:
            ratio = [r["delay_ms"] / w for r, w in zip(hit, width(hit))]
            orc = [r["oracle_delay_ms"] for r in hit if r.get("oracle_delay_ms") is not None]
            tail = ("." if not orc else
                    f"; an oracle on the true external torque at the same k sigma and persistence "
                    f"(no model error, no lag) would detect them at {np.median(orc):.0f} ms (median), against "
                    f"{np.median([r['delay_ms'] for r in hit]):.0f} ms: the rest is the residual's lag.")
            L.append(f"- {det}: detected impacts >= 2x threshold: delay = {np.median(ratio):.2f} x the pulse width "
                     f"(median; a half-sine pulse rises from 0 N at the onset){tail}")
    for det in DETS:
        free = [r for r in _sel(records, rb, det, "free", HEAD) if r["alarms"]]
        if free:
            L.append(f"- {det}: false alarms in {len(free)} of the free runs (first at "
                     + ", ".join(f"{r['first_alarm_s']:.1f} s" for r in free[:6] if r.get("first_alarm_s"))
                     + f"); thresholds from {cal.get('runs')} collision-free calibration runs, "
                     + _k_rule_text(results["config"]) + ".")
    pa = {d: _sel(records, rb, d, "push", HEAD) for d in ("adaptive", "adaptive+")}
    if all(pa.values()):
        o = {d: np.mean([r.get("over_fraction", 0.0) for r in v]) for d, v in pa.items()}
        f = {d: np.median([r["force_at_detect_N"] for r in v if r["detected"]] or [np.nan]) for d, v in pa.items()}
        L.append(f"- slow push: adaptive is over its threshold {100 * o['adaptive']:.0f} % of the contact time "
                 f"(the update law absorbs the push), adaptive+ {100 * o['adaptive+']:.0f} %; force at detection "
                 f"median {f['adaptive']:.0f} N vs {f['adaptive+']:.0f} N.")
    div = sorted({r["case"] for r in records if r["robot"] == rb and r.get("diverged")})
    if div:
        L.append(f"- {len(div)} case(s) where a residual ran away (> 20 x its calibrated sigma: the adaptive estimate "
                 f"diverged): {', '.join(div[:8])}{' ...' if len(div) > 8 else ''}.")
    return L


def report(results) -> str:
    s = results["summary"]
    L = [f"# armguard detection benchmark ({results['suite']} suite)", "",
         f"{s['cases']} seeded cases, {s['simulations']} simulations, {s['records']} detector records; "
         f"{s['wall_s']:.0f} s wall ({s['executor']}, {results['machine']['cpus']} CPUs, "
         f"{results['machine']['date']}). "
         + "; ".join(f"{rb}: {v['cases']} cases, {v['simulated_s']:.0f} s simulated per detector, "
                     f"{v['free_hours']:.2f} h free motion" for rb, v in s["per_robot"].items()) + ".", ""]
    for rb in results["headline"]:
        L += _headline_md(rb, results["headline"][rb], results["roc"].get(rb, {}))
        fl = findings(results, rb)
        if fl:
            L += ["Why (measured):", ""] + fl + [""]
    L += ["## Detection against force per link (impact pulses, headline condition)", "",
          "F90: the peak force detected with 90 % probability for 100 ms pulses, from a logistic fit of detection "
          "against ln force and ln width over every pulse of the link (5-150 N, 20-200 ms), 95 % bootstrap "
          "interval ('–': not reached within 1.5 x the largest force tested). Floor: 90th percentile over the "
          "link's pulses of min_j thr_j / |J_j^T n| (the force whose joint torque just reaches the threshold; own "
          "threshold / reference k_paper sigma_eps). Curves: detection_vs_force.png.", "",
          "| robot | detector | link | pulses | detected | F90, N | 95 % CI, N | floor own / reference, N |",
          "|---|---|---|---|---|---|---|---|"]
    for rb, tab in results["force"].items():
        for det, t in tab.items():
            for link, v in sorted(t.items(), key=lambda kv: int(kv[0])):
                f = v["f90"]
                L.append(f"| {rb} | {det} | {link} | {f['n']} | {f['detected']} | {_f(f['F90_N'], 0)} | "
                         f"[{_f(f['ci_N'][0], 0)}, {_f(f['ci_N'][1], 0)}] | {_f(v['floor_N'], 0)} / "
                         f"{_f(v['floor_ref_N'], 0)} |")
    agg = results["aggregate"]
    L += ["", "## Body region in the path (closed loop, stop on detection) against ISO/TS 15066", "",
          "| robot | detector | runs | detected | delay median, ms | peak force median / max, N | within limits "
          "(transient peak, quasi-static held) | stop distance median, mm |", "|---|---|---|---|---|---|---|---|"]
    for a in agg:
        if a["scenario"] == "body":
            pk, sd = a.get("peak_force_N", {}), a.get("stop_distance_m", {})
            L.append(f"| {a['robot']} | {a['detector']} | {a['runs']} | {_frac(a['detected'], a['contact_runs'])} | "
                     f"{_f(a['delay_ms']['median'], 0)} | {_f(pk.get('median'), 0)} / {_f(pk.get('max'), 0)} | "
                     f"{a.get('iso_ok', '–')} | {_f(None if sd.get('median') is None else 1e3 * sd['median'], 1)} |")
    base = [r["closed"] for r in results["records"] if r["scenario"] == "body" and r["detector"] == "adaptive"
            and r.get("closed") and r["closed"].get("baseline_iso")]
    if base:
        med = np.median([b["baseline_peak_force_N"] for b in base])
        L.append(f"\nWithout detection the same runs peak at {med:.0f} N (median); "
                 f"{sum(b['baseline_iso']['ok'] for b in base)}/{len(base)} within the limits.")
    cups = [a for a in agg if a["scenario"] == "cup"]
    if cups:
        L += ["", "## Paper cup (arm3, closed loop)", "", "| detector | cup crushed | detected | delay median, ms |",
              "|---|---|---|---|"]
        L += [f"| {a['detector']} | {a.get('cup_crushed', '–')} | {_frac(a['detected'], a['contact_runs'])} | "
              f"{_f(a['delay_ms']['median'], 0)} |" for a in cups]
        nb = [r["closed"]["baseline_cup_crushed"] for r in results["records"] if r["scenario"] == "cup"
              and r["detector"] == "adaptive"]
        L.append(f"\nWithout detection: crushed {sum(nb)}/{len(nb)}.")
    ps = [r for r in results["records"] if r["scenario"] == "payload_step"]
    if ps:
        L += ["", "## Payload step (collision-free; a payload attaches mid-run)", "",
              "| robot | detector | runs with an alarm after the step | alarms within 3 s | alarms later |",
              "|---|---|---|---|---|"]
        for (rb, det) in sorted({(r["robot"], r["detector"]) for r in ps}):
            rs = [r for r in ps if r["robot"] == rb and r["detector"] == det]
            L.append(f"| {rb} | {det} | {_frac(sum(r['alarm_after_step'] for r in rs), len(rs))} | "
                     f"{sum(r['alarms_at_step'] for r in rs)} | {sum(r['alarms_after_3s'] for r in rs)} |")
    if results.get("ablation"):
        L += ["", "## adaptive+ variants (arm3, headline condition; push and free cases outside the suite)", "",
              "| variant | pushes detected | delay median, ms | time over threshold | force at detection median, N "
              "| false alarms (free) | threshold, N m |", "|---|---|---|---|---|---|---|"]
        for name, v in results["ablation"].items():
            L.append(f"| {name} | {v['push_detected']}/{v['push_runs']} | {_f(v['push_delay_ms']['median'], 0)} | "
                     f"{100 * v['push_over_fraction']:.0f} % | {_f(v['push_force_at_detect_N']['median'], 0)} | "
                     f"{v['free_alarms']} in {v['free_hours']:.2f} h | {_vec(v['threshold_Nm'], 1)} |")
    L += ["", "## Every scenario (robot x detector x scenario)", "",
          "| robot | scenario | detector | runs | detected | >= 2x thr detected | premature | delay med / p95, ms "
          "| false alarms / h | residual mean, N m | residual sigma, N m | param. error final (median) |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for a in sorted(agg, key=lambda a: (a["robot"], a["scenario"], a["detector"])):
        pe = a.get("param_error_final", {}).get("median")
        cr, sr = a["contact_runs"], a["strong_runs"]
        strong = _frac(round((a["strong_detection_rate"] or 0) * sr), sr) if sr else "–"
        L.append(f"| {a['robot']} | {a['scenario']} | {a['detector']} | {a['runs']} | "
                 f"{_frac(a['detected'], cr) if cr else '–'} | {strong} | {a['premature'] if cr else '–'} | "
                 f"{_f(a['delay_ms']['median'], 0)} / {_f(a['delay_ms']['p95'], 0)} | {_f(a.get('fa_per_hour'), 1)} | "
                 f"{_vec(a.get('residual_mean_Nm'))} | {_vec(a.get('residual_sigma_Nm'))} | {_f(pe, 3)} |")
    L += ["", "## Calibration (collision-free runs, seeds disjoint from evaluation)", "",
          "| robot/condition | runs | detector | sigma, N m | largest persistent deviation / sigma | k "
          "| threshold k sigma, N m | band | arming |",
          "|---|---|---|---|---|---|---|---|---|"]
    seq = []
    for key, c in results["calibration"].items():
        for det in DETS:
            e = c.get(det)
            if e and "sigma" in e:
                ru = e.get("rule") or {}
                ar = ru.get("arming")
                arm = ("0.2 s after the start" if not ar else f"quiet {ar['quiet_s']:g} s (from {ar['min_s']:g} s, "
                       f"at most {ar['max_s']:g} s), k_unarmed {_vec(ar['k_unarmed'])}")
                L.append(f"| {key} | {c['runs']} | {det} | {_vec(e['sigma'])} | {_vec(e['max_dev'])} | "
                         f"{_vec(e['k'])} | {_vec(np.asarray(e['k']) * np.asarray(e['sigma']))} | "
                         f"{'off' if ru and not ru['reversal_band'] else 'on'} | {arm} |")
            elif e:
                ar = [a[0] if a else None for a in e["whitener"]["A"]]
                seq.append(f"| {key} | {det} | {_vec(e['whitener']['s'], 3)} | {_vec(ar)} | "
                           f"{_vec(e['h_design'], 1)} | {_vec(e['cal_max'], 1)} | {_vec(e['h'], 1)} |")
    if seq:
        L += ["", f"Sequential tests (AR({results['config']['sequential']['ar_order']})-whitened residual; design "
              f"ARL {results['config']['sequential']['arl_hours']:g} h of the whole detector on white noise; "
              f"threshold = max(design, margin x the largest statistic on the calibration runs)):", "",
              "| robot/condition | detector | innovation sigma, N m | AR coefficient | h designed | largest on "
              "calibration | h used |", "|---|---|---|---|---|---|---|"] + seq
    L += ["", "## Identification and compute time", ""]
    for rb, i in results["identification"].items():
        L.append(f"- {rb}: {i['method']}, {i['duration_s']:.0f} s: final error {100 * i['error_final']:.2f} %, "
                 f"below 10 % from {_f(i['t_conv_s'], 1, ' s')}"
                 + ("" if i["converge_error_final"] <= 0.3 else
                    f" (experiments.adaptive_identification itself ended at error {i['converge_error_final']:.3g})"))
    for rb, t in results["compute_us"].items():
        L.append(f"- {rb}: controller + detector per control step (Python loop, compiled model): "
                 + ", ".join(f"{d} {v:.1f} µs" for d, v in t["us_per_step"].items()))
    L += ["", "## How to read this", "",
          "- Conditions: nominal (model = plant), noise (2^20-count encoders, 0.5-1.5 quanta noise, finite-difference "
          "velocity, one-step delay), friction (1.2-1.6 x viscous and Coulomb, Stribeck 1.3-2 x), payload "
          "(unknown, from the start), full = all three (the headline). Each case first adapts for 5 s on its own "
          "task (warm-up) unless it is a cold start; pdff uses the identified a_bar (no payload knowledge).",
          "- Calibration: per (robot, condition), collision-free runs with their own seeds; sigma_i from all "
          "samples; " + _k_rule_text(results["config"]) + ". "
          "The paper's fixed k = (4, 3, 3) without the band is reported alongside (its false-alarm count).",
          "- Each case is a pure function of its seed; detectors see the same plant, sensors and contact. Open-loop "
          "families (reaction none) apply the rule offline to the recorded residual; body and cup run each detector "
          "in the loop with the stop reaction. adaptive and momentum share one run (the observer is recorded "
          "alongside the adaptive controller, on the estimate at the start of monitoring).",
          "- Delay: first alarm event (rising edge, merged within the 1 s refractory time) at or after the true "
          "contact onset (ground truth), within the contact + 0.1 s; an alarm already up at the onset is a false "
          "alarm. "
          "'premature': an alarm before the contact (a false alarm in a contact run).",
          "- Strong contacts, one definition for every detector: peak force >= 20 N and max over the contact of "
          "|tau_ext,i| / (k_paper,i sigma_ref,i) >= 2, sigma_ref the calibration sigma of adaptive's eps on that "
          "(robot, condition) (the true J^T F against one noise reference; `strength` in the records is the same "
          "against the detector's own threshold).",
          "- Isolation: runtime.control.contact_link on the momentum residual recorded on the detector's run, read "
          "within 20 ms after the detection (baseline 50-80 ms before subtracted); correct = the named link is the "
          "pulse's link. The default (nested) rule is scored; the evidence rule, on the same sample, in brackets. "
          "`armguard bench isolation` measures both on exact torques (the geometry's own limit).",
          "- Plots: roc.png, delay_vs_fa.png, delays.png, detection_vs_force.png, param_error.png."]
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    import sys

    rebuild(sys.argv[1] if len(sys.argv) > 1 else "bench/detection")
