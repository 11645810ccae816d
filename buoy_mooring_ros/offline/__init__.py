"""
The offline command ``buoy-mooring-sim`` and its pieces.

* :mod:`.cli`: the command line and its entry point ``main``;
* :mod:`.series`: snapshots as flat columns, the CSV and JSON files of a run;
* :mod:`.progress`: the progress bar on stderr;
* :mod:`.compare`: a run beside a reference CSV;
* :mod:`.plots`: the figures (matplotlib, imported only when a plot is asked for).

None of them imports ROS.
"""
