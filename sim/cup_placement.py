"""Where a paper cup stands for a robot, and the joint-space sweep that presses the last link onto it.

No PyBullet here: the scenario loader uses `has_default_cup_placement` to validate a scenario before any
simulation. Units: m, rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from armguard.sim.kinematics import forward_kinematics
from armguard.sim.urdf import DEFAULT_RADIUS

# The demo's sweep for arm3 (waist 0, upper arm tilted forward by 0.4 rad): the elbow turns from
# DEMO_Q3_START to DEMO_Q3_END; the forearm is horizontal (and touches the cup) at q3 = -pi/2 + 0.4.
DEMO_Q2 = -0.4
DEMO_Q3_START = -0.95
DEMO_Q3_END = -1.50
CUP_HEIGHT = 0.09        # m (sim.world.PaperCup's default height)
TOUCH_S = 0.30 / 0.48    # the touch point: 0.30 m out from the elbow along arm3's 0.48 m forearm


@dataclass(frozen=True)
class CupPlacement:
    """Where the demo's cup stands and the joint-space sweep through it.

    position (x, y) m: the cup's axis; stand_top m (world z of the stand's top, on which the cup stands);
    q_start, q_end (n,) rad: the straight joint-space path whose motion presses the last link down onto the
    cup; q_touch: where the link meets the cup top.
    """

    position: tuple[float, float]
    stand_top: float
    q_start: tuple[float, ...]
    q_end: tuple[float, ...]
    q_touch: tuple[float, ...]

    def cup(self, **kwargs):
        """A sim.world.PaperCup at this placement (kwargs go to PaperCup)."""
        from armguard.sim.world import PaperCup

        return PaperCup(position=self.position, stand_top=self.stand_top, **kwargs)


def cup_placement(spec, q_start, q_end, q_touch, s: float, radius: float = DEFAULT_RADIUS,
                  cup_height: float = CUP_HEIGHT) -> CupPlacement:
    """Place a cup so that the last link's capsule (radius m) just touches its top at q_touch.

    The touch point is s (0..1) of the way along the last link, from the origin of DH frame n-1 to that
    of frame n, on the capsule's underside.
    """
    fr = forward_kinematics(spec, q_touch)
    a, b = fr[-2][:3, 3], fr[-1][:3, 3]
    pt = a + s * (b - a)
    top = pt[2] - radius
    return CupPlacement(position=(float(pt[0]), float(pt[1])), stand_top=float(top - cup_height),
                        q_start=tuple(q_start), q_end=tuple(q_end), q_touch=tuple(q_touch))


def default_cup_mismatch(spec) -> str | None:
    """None when `spec` has arm3's kinematics (the default placement is computed from them), else why not.

    The name does not matter: a plant spec of arm3 (e.g. 'arm3_plant_seed7', same DH rows and limits) or a
    renamed copy gets the same placement; a robot with other kinematics does not."""
    from armguard.derive.spec import load_spec
    from armguard.sim.perturb import kinematics_mismatch

    if getattr(spec, "links", None) is None:
        return f"{getattr(spec, 'name', spec)!r} is not a robot spec"
    return kinematics_mismatch(load_spec("arm3"), spec)


def has_default_cup_placement(spec) -> bool:
    return default_cup_mismatch(spec) is None


def default_cup_placement(spec) -> CupPlacement:
    """The demo's cup for arm3 (or any spec with arm3's kinematics): the forearm comes down onto the cup's top
    like the paper's arm.

    Waist q1 = 0, upper arm tilted forward (q2 = -0.4 rad); the elbow turns from q3 = -0.95 rad (forearm
    13 deg above horizontal, its underside 6.5 cm above the cup) to q3 = -1.50 rad (19 deg below). The forearm is
    horizontal at q3 = -1.17 rad, where its underside touches the cup top 0.30 m out from the elbow: cup axis at
    x = 0.475 m, y = 0, stand top at z = 0.601 m (cup top 0.691 m). Past the touch the path would press the
    forearm ~10 cm further down: the cup (20 N after 8 mm at 2.5 N/mm) is crushed unless the arm stops within
    a few mm of touching it. ValueError for a robot with other kinematics (use cup_placement).
    """
    why = default_cup_mismatch(spec)
    if why is not None:
        raise ValueError(f"no default cup placement for {getattr(spec, 'name', spec)!r}: it is computed from "
                         f"arm3's kinematics ({why}); give the cup a position and stand_top")
    q_start, q_end = (0.0, DEMO_Q2, DEMO_Q3_START), (0.0, DEMO_Q2, DEMO_Q3_END)
    q_touch = (0.0, DEMO_Q2, -math.pi / 2 - DEMO_Q2)
    return cup_placement(spec, q_start, q_end, q_touch, s=TOUCH_S)
