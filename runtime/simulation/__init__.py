"""The closed loop against the PyBullet plant: a short loop over the monitor, a reaction and a recorder."""
