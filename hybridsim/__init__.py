"""hybridsim — a software hybrid computer.

Analog console (``hybridsim.machine``), digital console (``hybridsim.digital``),
run tapes (``hybridsim.tape``), checks (``hybridsim.checks``), optimiser
(``hybridsim.optimize``), design tools (``hybridsim.synth``), reports
(``hybridsim.report``) and the CLI (``hybridsim.cli``).
"""
__version__ = "0.1.0"
