"""The `ros2` extra: what the node needs, and the message that says how to install it (exit status 2)."""

from __future__ import annotations

import importlib

INSTALL = "pip install 'armguard[ros2]'"
# import name -> the wheel that brings it
MODULES = {"rclpy": "ros-rclpy (with ros-rmw-fastrtps-cpp)", "sensor_msgs": "ros-sensor-msgs",
           "std_msgs": "ros-std-msgs", "std_srvs": "ros-std-srvs", "diagnostic_msgs": "ros-diagnostic-msgs",
           "trajectory_msgs": "ros-trajectory-msgs"}


class MissingExtra(RuntimeError):
    """The ros2 extra is not installed (the CLI prints the message and exits 2)."""

    exit_code = 2


def missing() -> list[str]:
    """The wheels of MODULES that do not import (an rclpy without its middleware counts as missing)."""
    out = []
    for mod, wheel in MODULES.items():
        try:
            importlib.import_module(mod)
        except ImportError as e:
            out.append(f"{wheel} ({e})" if "librmw" in str(e) else wheel)
    return out


def require() -> None:
    """Raise MissingExtra naming what to install unless every module of the extra imports."""
    miss = missing()
    if miss:
        raise MissingExtra(f"armguard ros2 needs the ros2 extra: {INSTALL} (missing: {'; '.join(miss)})")
