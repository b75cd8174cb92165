"""Experiments: identification, calibration runs, residual tables, the paper-cup experiment, the demo, figures."""
