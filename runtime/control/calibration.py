"""Threshold calibration (paper sec. IV-A/B): per-joint mean mu_i and deviation sigma_i of the residual in a
collision-free run after convergence, saved as JSON together with the converged estimate a_hat.

File format (all arrays per joint, N m; a_hat per base parameter):
  {"format": 1, "robot": "arm3", "detector": "residual", "mu": [...], "sigma": [...],
   "a_hat": [...], "base_param_names": [...], "samples": 50000, "skip_s": 5.0, "scenario": "...",
   "setup": {"a0": [...], "kd": [...], "lam": [...], "gamma_inv": [...]},
   "identification": {"converged": true, "heldout_prediction_residual": 0.01, "drift_rate_per_s": 1e-5,
                      "saturation_fraction": 0.0, "relative_error_vs_plant": 0.01, ...},
   "noise_gain": [...] or null, "controller": "adaptive"}

`load_calibration` refuses (CalibrationError, exit 2, naming the field) anything that would silently weaken
detection: non-finite or non-positive sigma, non-finite mu / noise_gain / a_hat, a file for another robot
(name, joint count or base parameters), another detector or another controller than the run's.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from armguard import validate as V
from armguard.errors import InputError

DETECTORS = ("residual", "momentum")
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

    def save(self, path) -> None:
        from armguard.fileio import write_json

        write_json(Path(path), asdict(self))


def residual_stats(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean and standard deviation (ddof=1) of r (N, n)."""
    r = np.asarray(r, float)
    return r.mean(axis=0), r.std(axis=0, ddof=1)


def calibrate(r, robot, detector, a_hat, base_names, skip_s, scenario="", noise_gain=None,
              controller="") -> Calibration:
    mu, sigma = residual_stats(r)
    sigma = np.maximum(sigma, 1e-9)
    return Calibration(robot=robot, detector=detector, mu=tuple(mu.tolist()), sigma=tuple(sigma.tolist()),
                       a_hat=None if a_hat is None else tuple(np.asarray(a_hat, float).tolist()),
                       base_param_names=tuple(base_names), samples=int(len(r)), skip_s=float(skip_s),
                       scenario=scenario, controller=controller,
                       noise_gain=None if noise_gain is None else tuple(np.asarray(noise_gain, float).tolist()))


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
        if data.get("format", 1) != 1 or isinstance(data.get("format"), bool):
            raise CalibrationError(path, "format", f"unsupported format {data.get('format')!r} (this armguard reads 1)")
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
        if not isinstance(data.get("scenario", ""), str):
            raise CalibrationError(path, "scenario", "must be a string")
    except CalibrationError:
        raise
    except InputError as e:
        raise CalibrationError(e.path, e.field, e.problem) from None


def load_calibration(path, model=None, detector: str | None = None, controller: str | None = None) -> Calibration:
    """Load and validate a thresholds file; with `model`, `detector`, `controller`, check it belongs to them.

    A file calibrated for another robot, detector ('residual'/'momentum') or controller ('adaptive'/'pdff')
    is refused: its mu and sigma describe another residual. detector 'none' skips the detector check.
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
    if detector not in (None, "none") and data["detector"] != detector:
        raise CalibrationError(path, "detector", f"was calibrated for the {data['detector']} detector, "
                                                 f"not {detector}")
    if controller is not None and data.get("controller") and data["controller"] != controller:
        raise CalibrationError(path, "controller", f"was calibrated under the {data['controller']} controller, "
                                                   f"not {controller}")
    vals = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items()}
    return Calibration(**vals)
