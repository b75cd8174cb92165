"""armguard.runtime (numpy + stdlib at import).

Subpackages, in pipeline order:
  model/        the compiled model (generated C via ctypes, compile cache)
  control/      controllers, detectors, the streaming monitor, calibration
  scenarios/    scenario schema, desired trajectories, builders
  simulation/   the closed loop against the PyBullet plant
  experiments/  identification, calibration runs, paper experiments, demo, figures
  bench/        benchmarks
"""

from armguard.runtime.model import CompileError, CompilerNotFound, Model, StaleModelError, load_model

__all__ = ["load_model", "Model", "StaleModelError", "CompileError", "CompilerNotFound"]
