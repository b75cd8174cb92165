"""Threshold calibration (paper sec. IV-A/B): per-joint mean mu_i and deviation sigma_i of the residual in a
collision-free run after convergence, saved as JSON together with the converged estimate a_hat, and (format 2)
the rule calibration decided (`rule`: k and the contact level per joint, persistence, prefilter, friction bands,
arming, the stated and the expected false-alarm rate; `runtime/control/thresholds.py`), the same for the other
detectors (`sections`), the spec's hash, where the parameters came from and how much data it saw.

File format (all arrays per joint, N m; a_hat per base parameter):
  {"format": 2, "robot": "arm3", "spec_sha256": "...", "detector": "residual", "mu": [...], "sigma": [...],
   "rule": {"k": [...], "k_contact": [...], "persistence_s": 0.005, ...}, "params_source": "...",
   "data": {"seconds": 30.0, "segments": 3, "source": "..."},
   "sections": {"momentum": {"mu": [...], "sigma": [...], "rule": {...}}, "id": {...}},
   "a_hat": [...], "base_param_names": [...], "samples": 50000, "skip_s": 5.0, "scenario": "...",
   "setup": {"a0": [...], "kd": [...], "lam": [...], "gamma_inv": [...]},
   "identification": {"converged": true, "heldout_prediction_residual": 0.01, "drift_rate_per_s": 1e-5,
                      "saturation_fraction": 0.0, "relative_error_vs_plant": 0.01, ...},
   "noise_gain": [...] or null, "controller": "adaptive"}

`load_calibration` refuses (CalibrationError, exit 2, naming the field) anything that would silently weaken
detection: non-finite or non-positive sigma, non-finite mu / noise_gain / a_hat, a file for another robot
(name, joint count, base parameters or spec hash), a detector it holds no section for, another controller than
the run's, or other parameters than those it was calibrated with (`params`). Format 1 files (no rule) load as
before: the run's own options then decide the rule.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from armguard import validate as V
from armguard.errors import InputError

DETECTORS = ("residual", "momentum", "id")
CONTROLLERS = ("adaptive", "pdff")


class CalibrationError(InputError):
    """A thresholds file is invalid (file, field, problem; exit status 2)."""


@dataclass(frozen=True)
class Calibration:
    robot: str
    detector: str
    mu: tuple
    sigma: tuple
    a_hat: tuple | None
    base_param_names: tuple
    samples: int
    skip_s: float
    scenario: str = ""
    noise_gain: tuple | None = None      # mean of K_D + Lambda diag H^(q) during calibration, N m s/rad
    setup: dict | None = None            # what the method used: a0, kd, lam, gamma_inv (+ composite gain)
    identification: dict | None = None   # converged (observable criteria), relative_error_vs_plant (report only)
    format: int = 1
    controller: str = ""                 # the controller the residual was calibrated under ("" = unrecorded)
    spec_sha256: str = ""                # the nominal spec's hash ("" = unrecorded)
    params_source: str = ""              # where a_hat came from (identification, --params FILE, nominal)
    rule: dict | None = None             # the rule calibration decided (thresholds.RULE_KEYS); None: format 1
    data: dict | None = None             # {"seconds", "segments", "source"}: the collision-free data it saw
    sections: dict | None = None         # {detector: {"mu", "sigma", "rule"}} of the other detectors

    @property
    def detectors(self) -> tuple:
        """The detectors this file holds thresholds for (its own first)."""
        return (self.detector,) + tuple(d for d in (self.sections or {}) if d != self.detector)

    def for_detector(self, detector: str) -> "Calibration":
        """The file as seen by `detector` (its section's mu, sigma and rule); ValueError if it has none."""
        if detector == self.detector:
            return self
        sec = (self.sections or {}).get(detector)
        if sec is None:
            raise ValueError(f"calibrated for {', '.join(self.detectors)}, not {detector}")
        others = {d: v for d, v in (self.sections or {}).items() if d != detector}
        others[self.detector] = {"mu": list(self.mu), "sigma": list(self.sigma), "rule": self.rule}
        from dataclasses import replace

        return replace(self, detector=detector, mu=tuple(sec["mu"]), sigma=tuple(sec["sigma"]), rule=sec["rule"],
                       sections=others)

    def save(self, path) -> None:
        from armguard.fileio import write_json

        write_json(Path(path), asdict(self))


def residual_stats(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean and standard deviation (ddof=1) of r (N, n)."""
    r = np.asarray(r, float)
    return r.mean(axis=0), r.std(axis=0, ddof=1)


def calibrate(r, robot, detector, a_hat, base_names, skip_s, scenario="", noise_gain=None,
              controller="", **extra) -> Calibration:
    """A Calibration of mu, sigma (ddof=1) of the residual samples r (N, n); `extra`: the format-2 fields."""
    mu, sigma = residual_stats(r)
    sigma = np.maximum(sigma, 1e-9)
    if "rule" in extra and extra["rule"] is not None:
        extra.setdefault("format", 2)
    return Calibration(robot=robot, detector=detector, mu=tuple(mu.tolist()), sigma=tuple(sigma.tolist()),
                       a_hat=None if a_hat is None else tuple(np.asarray(a_hat, float).tolist()),
                       base_param_names=tuple(base_names), samples=int(len(r)), skip_s=float(skip_s),
                       scenario=scenario, controller=controller,
                       noise_gain=None if noise_gain is None else tuple(np.asarray(noise_gain, float).tolist()),
                       **extra)


def _finite_list(path, key, v, n=None, positive=False):
    if not isinstance(v, list) or (n is not None and len(v) != n):
        raise CalibrationError(path, key, f"must be a list of {n if n is not None else 'finite'} numbers"
                                          f"{'' if n is None else ' (one per joint)'}")
    for k, x in enumerate(v):
        try:
            V.number(path, key, x, 0.0 if positive else None, lo_open=positive)
        except InputError as e:
            raise CalibrationError(path, key, f"entry {k} (joint/parameter {k + 1}) {e.problem}") from None


def check_calibration_data(path, data) -> None:
    """Structure and ranges of a parsed thresholds file (no model needed). Raises CalibrationError."""
    if not isinstance(data, dict):
        raise CalibrationError(path, "<file>", "must be a JSON object")
    fields = set(Calibration.__dataclass_fields__)
    for key in data:
        if key not in fields:
            raise CalibrationError(path, key, "unknown field")
    for key in ("robot", "detector", "mu", "sigma", "samples", "skip_s", "base_param_names"):
        if key not in data:
            raise CalibrationError(path, key, "missing")
    try:
        V.identifier(path, "robot", data["robot"])
        if data["detector"] not in DETECTORS:
            raise CalibrationError(path, "detector", f"must be one of {', '.join(DETECTORS)}, got {data['detector']!r}")
        if data.get("controller", "") not in (*CONTROLLERS, ""):
            raise CalibrationError(path, "controller", f"must be one of {', '.join(CONTROLLERS)}, "
                                                       f"got {data['controller']!r}")
        if data.get("format", 1) not in (1, 2) or isinstance(data.get("format"), bool):
            raise CalibrationError(path, "format", f"unsupported format {data.get('format')!r} "
                                                   "(this armguard reads 1 and 2)")
        mu = data["mu"]
        if not isinstance(mu, list) or not 1 <= len(mu) <= 20:
            raise CalibrationError(path, "mu", "must be a list of 1 to 20 finite numbers (one per joint)")
        n = len(mu)
        _finite_list(path, "mu", mu, n)
        _finite_list(path, "sigma", data["sigma"], n, positive=True)
        if data.get("noise_gain") is not None:
            _finite_list(path, "noise_gain", data["noise_gain"], n, positive=True)
        names = data["base_param_names"]
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise CalibrationError(path, "base_param_names", "must be a list of names")
        if data.get("a_hat") is not None:
            _finite_list(path, "a_hat", data["a_hat"], len(names))
        V.integer(path, "samples", data["samples"], 2)
        V.number(path, "skip_s", data["skip_s"], 0.0, unit="s")
        for key in ("scenario", "spec_sha256", "params_source"):
            if not isinstance(data.get(key, ""), str):
                raise CalibrationError(path, key, "must be a string")
        _check_v2(path, data, n)
    except CalibrationError:
        raise
    except InputError as e:
        raise CalibrationError(e.path, e.field, e.problem) from None


def _check_v2(path, data, n) -> None:
    """The format-2 fields: rule (thresholds.check_rule), data, sections (each mu, sigma, rule)."""
    from armguard.runtime.control.thresholds import check_rule

    if data.get("format", 1) == 1:
        for key in ("rule", "sections"):
            if data.get(key) is not None:
                raise CalibrationError(path, key, "needs format 2")
        return
    if data.get("rule") is None:
        raise CalibrationError(path, "rule", "missing (a format-2 file carries the rule it decided)")
    check_rule(path, "rule", data["rule"], n)
    if data.get("data") is not None and not isinstance(data["data"], dict):
        raise CalibrationError(path, "data", "must be an object")
    secs = data.get("sections")
    if secs is None:
        return
    if not isinstance(secs, dict):
        raise CalibrationError(path, "sections", "must be an object {detector: {mu, sigma, rule}}")
    for det, sec in secs.items():
        where = f"sections.{det}"
        if det not in DETECTORS or det == data["detector"]:
            raise CalibrationError(path, where, f"must be another of {', '.join(DETECTORS)} than 'detector'")
        if not isinstance(sec, dict) or set(sec) != {"mu", "sigma", "rule"}:
            raise CalibrationError(path, where, "must hold exactly mu, sigma and rule")
        _finite_list(path, where + ".mu", sec["mu"], n)
        _finite_list(path, where + ".sigma", sec["sigma"], n, positive=True)
        check_rule(path, where + ".rule", sec["rule"], n)


def same_params(a, b, rtol: float = 1e-6) -> bool:
    """Two parameter vectors equal to rtol of their norm (the file's a_hat against the caller's)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and float(np.linalg.norm(a - b)) <= rtol * max(float(np.linalg.norm(b)), 1e-12)


def load_calibration(path, model=None, detector: str | None = None, controller: str | None = None,
                     params=None) -> Calibration:
    """Load and validate a thresholds file; with `model`, `detector`, `controller`, `params`, check it belongs to
    them, and return the file as `detector` sees it (its section, Calibration.for_detector).

    A file calibrated for another robot (name, joints, base parameters, spec hash), a detector it holds no
    thresholds for, another controller ('adaptive'/'pdff'), or other parameters than `params` (p_b,) is
    refused: its mu and sigma describe another residual. detector 'none' skips the detector check.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise CalibrationError(path, "<file>", f"cannot read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise CalibrationError(path, "<file>", "not UTF-8 text") from None
    except (json.JSONDecodeError, RecursionError) as e:
        raise CalibrationError(path, "<file>", f"not valid JSON: {e}") from None
    check_calibration_data(path, data)
    n = len(data["mu"])
    if model is not None:
        if data["robot"] != model.name or n != model.n:
            raise CalibrationError(path, "robot", f"is for {data['robot']!r} (n={n}), not {model.name!r} "
                                                  f"(n={model.n})")
        if list(data["base_param_names"]) != list(model.base_param_names):
            raise CalibrationError(path, "base_param_names", f"do not match {model.name}'s {model.p_b} base "
                                                             "parameters (another derivation of the robot)")
        if data.get("a_hat") is not None and len(data["a_hat"]) != model.p_b:
            raise CalibrationError(path, "a_hat", f"needs {model.p_b} base parameters")
        sha = getattr(model.spec, "sha256", "")
        if data.get("spec_sha256") and sha and data["spec_sha256"] != sha:
            raise CalibrationError(path, "spec_sha256", f"is {data['spec_sha256'][:12]}..., the spec of {model.name} "
                                                        f"is {sha[:12]}... (calibrated on another version of it)")
    if params is not None and data.get("a_hat") is not None and not same_params(data["a_hat"], params):
        raise CalibrationError(path, "a_hat", "differs from the parameters given (--params): the thresholds "
                                              "were calibrated on the residual of other parameters")
    held = [data["detector"]] + list(data.get("sections") or {})
    if detector not in (None, "none") and detector not in held:
        raise CalibrationError(path, "detector", f"was calibrated for the {', '.join(held)} detector"
                                                 f"{'s' if len(held) > 1 else ''}, not {detector} "
                                                 f"(calibrate with --detector {detector} or --detector all)")
    if controller is not None and data.get("controller") and data["controller"] != controller:
        raise CalibrationError(path, "controller", f"was calibrated under the {data['controller']} controller, "
                                                   f"not {controller}")
    vals = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items()}
    cal = Calibration(**vals)
    cal = cal if detector in (None, "none") else cal.for_detector(detector)
    object.__setattr__(cal, "_path", str(path))     # a file's: the Monitor checks its detector (any format)
    return cal
