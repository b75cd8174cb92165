"""armguard.sim: the PyBullet plant.

Modules: kinematics (DH frames, numpy), urdf (URDF from a spec; CLI entry ``main``), plant (Plant:
torque loop, sensors), plant_body (its PyBullet body, the payload's reload), friction_step (the
friction a substep applies, stiff joints implicitly), friction, sensors, events (external force
pulses/steps/ramps), world (paper cup, rigid wall, soft object; the demo's cup placement), truth
(ground-truth contact log), readback (true parameters read back from PyBullet), render (offscreen PNG),
reference (independent numpy RNEA oracle), bench (bare-loop speed). Importing this package imports nothing
heavy.
"""
