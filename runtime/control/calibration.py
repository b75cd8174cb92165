"""Threshold calibration (paper sec. IV-A/B): per-joint mean mu_i and deviation sigma_i of the residual in a
collision-free run after convergence, saved as JSON together with the converged estimate a_hat.

File format (all arrays per joint, N m; a_hat per base parameter):
  {"format": 1, "robot": "arm3", "detector": "residual", "mu": [...], "sigma": [...],
   "a_hat": [...], "base_param_names": [...], "samples": 50000, "skip_s": 5.0, "scenario": "...",
   "setup": {"a0": [...], "kd": [...], "lam": [...], "gamma_inv": [...]},
   "identification": {"converged": true, "heldout_prediction_residual": 0.01, "drift_rate_per_s": 1e-5,
                      "saturation_fraction": 0.0, "relative_error_vs_plant": 0.01, ...}}
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from armguard.errors import InputError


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

    def save(self, path) -> None:
        from armguard.runtime.bench.run import write_json

        write_json(Path(path), asdict(self))


def residual_stats(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean and standard deviation (ddof=1) of r (N, n)."""
    r = np.asarray(r, float)
    return r.mean(axis=0), r.std(axis=0, ddof=1)


def calibrate(r, robot, detector, a_hat, base_names, skip_s, scenario="", noise_gain=None) -> Calibration:
    mu, sigma = residual_stats(r)
    sigma = np.maximum(sigma, 1e-9)
    return Calibration(robot=robot, detector=detector, mu=tuple(mu.tolist()), sigma=tuple(sigma.tolist()),
                       a_hat=None if a_hat is None else tuple(np.asarray(a_hat, float).tolist()),
                       base_param_names=tuple(base_names), samples=int(len(r)), skip_s=float(skip_s),
                       scenario=scenario,
                       noise_gain=None if noise_gain is None else tuple(np.asarray(noise_gain, float).tolist()))


def load_calibration(path, model=None) -> Calibration:
    """Load and validate a thresholds file; with `model`, check it belongs to that robot."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as e:
        raise CalibrationError(path, "<file>", f"cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise CalibrationError(path, "<file>", f"not valid JSON: {e}") from None
    if not isinstance(data, dict):
        raise CalibrationError(path, "<file>", "must be a JSON object")
    fields = set(Calibration.__dataclass_fields__)
    for key in data:
        if key not in fields:
            raise CalibrationError(path, key, "unknown field")
    for key in ("robot", "detector", "mu", "sigma", "samples", "skip_s", "base_param_names"):
        if key not in data:
            raise CalibrationError(path, key, "missing")
    n = len(data["mu"])
    for key in ("mu", "sigma"):
        v = data[key]
        if not isinstance(v, list) or len(v) != n or not all(isinstance(x, (int, float)) and math.isfinite(x)
                                                              for x in v):
            raise CalibrationError(path, key, f"must be a list of {n} finite numbers")
    if any(s <= 0 for s in data["sigma"]):
        raise CalibrationError(path, "sigma", "every sigma must be positive")
    if model is not None:
        if data["robot"] != model.name or n != model.n:
            raise CalibrationError(path, "robot", f"is for {data['robot']!r} (n={n}), not {model.name!r}")
        if data.get("a_hat") is not None and len(data["a_hat"]) != model.p_b:
            raise CalibrationError(path, "a_hat", f"needs {model.p_b} base parameters")
    vals = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items()}
    return Calibration(**vals)
