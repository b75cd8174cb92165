"""Ground truth of what touched the arm: per control step and per source (obstacle or force event).

Each physics substep the plant hands in the contributions of that substep: (source name, link
(1-based DH link index), force (3,) N on the arm in the world frame, world point (3,) m). The log keeps,
per control step:

- ``link_force`` (K, n): magnitude of the net external force on each link, N, averaged over the
  control period's substeps (= impulse / period);
- ``tau_ext`` (K, n): the joint torques those forces produce, J^T F, N m (what a detector estimates);
- ``source_force`` (K, S): per source, the summed force magnitude, N.

and per source: ``first_contact[name]`` (s), the start of the first physics substep during which the
source pushed on the arm (None if never), ``first_link[name]`` (1-based) and ``peak[name]`` (N, peak
over substeps). A controller loop reads ``log.last_link_force`` / ``log.in_contact`` as it runs.
"""

from __future__ import annotations

import numpy as np

from armguard.sim.kinematics import joint_torque_of_force


class GroundTruth:
    """The contact / external-force log of one plant (n links)."""

    def __init__(self, n: int, threshold: float = 1e-6):
        self.n = n
        self.threshold = threshold  # N: a contribution below this does not count as contact
        self.sources: list[str] = []
        self._zero_n = np.zeros(n)
        self._zero_n.setflags(write=False)
        self._zero_src = np.zeros(0)
        self.first_contact: dict[str, float | None] = {}
        self.first_link: dict[str, int | None] = {}
        self.peak: dict[str, float] = {}
        self.clear()

    def clear(self) -> None:
        """Forget everything recorded (sources stay registered)."""
        self._t: list[float] = []
        self._link: list[np.ndarray] = []
        self._tau: list[np.ndarray] = []
        self._src: list[np.ndarray] = []
        for s in self.sources:
            self.first_contact[s], self.first_link[s], self.peak[s] = None, None, 0.0
        self._begin()
        self.last_link_force = self.last_tau_ext = self._zero_n

    def register(self, name: str) -> None:
        """Add a source; names must be unique."""
        if name in self.sources:
            raise ValueError(f"duplicate ground-truth source name {name!r}")
        self.sources.append(name)
        self.first_contact[name], self.first_link[name], self.peak[name] = None, None, 0.0
        self._zero_src = np.zeros(len(self.sources))
        self._zero_src.setflags(write=False)

    def _begin(self) -> None:
        self._touched = False
        self._nsub = 0

    def _zero_accumulators(self) -> None:
        self._acc_link = np.zeros(self.n)
        self._acc_tau = np.zeros(self.n)
        self._acc_src = np.zeros(len(self.sources))

    def add_substep(self, t_start: float, contributions, axes=None) -> None:
        """Accumulate one physics substep starting at t_start (s).

        contributions: iterable of (name, link, force (3,), point (3,)); axes: (origins, dirs) of the
        joints (from ``kinematics.joint_axes``), needed when contributions is non-empty.
        """
        self._nsub += 1
        if not contributions:
            return
        if not self._touched:
            self._touched = True
            self._zero_accumulators()
        vec = np.zeros((self.n, 3))
        src = np.zeros(len(self.sources))
        for name, link, force, point in contributions:
            f = np.asarray(force, dtype=float)
            mag = float(np.linalg.norm(f))
            if mag < self.threshold:
                continue
            k = self.sources.index(name)
            vec[link - 1] += f
            src[k] += mag
            if self.first_contact[name] is None:
                self.first_contact[name], self.first_link[name] = t_start, link
            self._acc_tau += joint_torque_of_force(axes[0], axes[1], link, point, f)
        self._acc_link += np.linalg.norm(vec, axis=1)
        self._acc_src += src
        for k, s in enumerate(self.sources):
            self.peak[s] = max(self.peak[s], float(src[k]))

    def quiet_step(self, t: float) -> None:
        """A control step of one substep that nothing touched, ending at t (s): add_substep(..., ()) then
        end_step(t), the same rows (the plant's fast path)."""
        z = self._zero_n
        self._t.append(t)
        self._link.append(z)
        self._tau.append(z)
        self._src.append(self._zero_src)
        self.last_link_force = self.last_tau_ext = z

    def end_step(self, t: float) -> None:
        """Close the control step that ends at t (s)."""
        self._t.append(t)
        if self._touched:
            k = max(self._nsub, 1)
            self.last_link_force = self._acc_link / k
            self.last_tau_ext = self._acc_tau / k
            src = self._acc_src / k
        else:  # the common case: nothing touched the arm; share one read-only zero row
            self.last_link_force = self.last_tau_ext = self._zero_n
            src = self._zero_src
        self._link.append(self.last_link_force)
        self._tau.append(self.last_tau_ext)
        self._src.append(src)
        self._begin()

    @property
    def in_contact(self) -> bool:
        """True if anything pushed on the arm during the last control step."""
        return bool(self.last_link_force.any())

    @property
    def t(self) -> np.ndarray:
        """(K,) end time of each logged control step, s."""
        return np.array(self._t)

    @property
    def link_force(self) -> np.ndarray:
        """(K, n) external force magnitude per link, N."""
        return np.array(self._link).reshape(-1, self.n)

    @property
    def tau_ext(self) -> np.ndarray:
        """(K, n) external joint torque J^T F, N m."""
        return np.array(self._tau).reshape(-1, self.n)

    @property
    def source_force(self) -> np.ndarray:
        """(K, S) force magnitude per source (order of ``sources``), N."""
        return np.array(self._src).reshape(-1, len(self.sources))

    def first_contact_time(self) -> float | None:
        """Earliest first contact over all sources, s (None if nothing touched the arm)."""
        times = [v for v in self.first_contact.values() if v is not None]
        return min(times) if times else None
