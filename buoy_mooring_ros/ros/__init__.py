"""
The ROS 2 front end: the node ``mooring_node`` (:mod:`.node`, wiring and ``main()``).

Its collaborators: :mod:`.loop` (the simulation thread, ROS-free), :mod:`.pacing`
(ticks against the steady clock), :mod:`.inputs` (input messages checked or rejected),
:mod:`.publishing` (snapshots to messages), :mod:`.reporting` (diagnostics, status
lines), :mod:`.messages` and :mod:`.templates` (the messages and their serialized
form), :mod:`.parameters` (ROS parameters from the model's schema).
"""
