"""armguard on a ROS 2 bus: the collision monitor as an rclpy node (`node.py`, run by its own wait-set loop
`spin.py`, `armguard ros2 monitor`), a log player (`play.py`, `armguard ros2 play`), the serialized JointState
(`cdr.py`), the subcommands (`commands.py`); the node's cost benchmark is `runtime/bench/ros2.py`
(`armguard bench ros2`).

The logic is numpy-only (`core.py`); rclpy and the message packages (the `ros2` extra) are imported only by
the node, the player and the benchmark (`extra.require`). See docs/ros2.md.
"""
