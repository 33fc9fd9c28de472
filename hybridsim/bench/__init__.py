"""``hybridsim bench``: the benchmark harness.

For every example tape in ``runtapes/`` and for the fixed reference workload
(``../shared/benchmarks/reference-workload.md``, built as the tape
``runtapes/reentry_ref.yaml`` by ``benchmarks/make_reference.py``) it measures,
in one process, medians of several repetitions after a warm-up:

* unpaced achieved time scale (problem s per wall s) and ns per integration step;
* the same model in scipy ``solve_ivp`` and in a plain Python loop (speed-ups);
* the same patch as straight-line C at -O3 (the patch's own limit), and the workload's
  equations written by hand in C and numba (the equations limit, :mod:`.limit`);
* paced mode, batch fast-time runs on one core and on all cores;
* JIT compile time cold (fresh cache, in a subprocess) and the process time of a
  warm-cache ``hybridsim run``; peak memory.

One module per concern: :mod:`.workload` (the spec), :mod:`.compare` (C, Python, scipy),
:mod:`.limit` (the equations limit), :mod:`.paced`, :mod:`.harness` (one run, the targets),
:mod:`.render` (RESULTS.md, README_SECTION.md).  Nothing here asserts a time.
"""
from __future__ import annotations

from .compare import interpreted_kernel, python_reference_loop, scipy_reference
from .harness import TARGETS, autopatch_build_time, evaluate_targets, example_tapes, run_harness
from .render import render_markdown, render_readme_section
from .workload import (A_ENTRIES, B_ENTRIES, DEG, LIMIT, LIMITER_GAINS, N_TABLE_ROWS, REF_LENGTH,
                       REFERENCE_TAPE, RELAYS, SPEC_BOUND, SPEC_LIMITER_SATURATED, SPEC_SWITCHES,
                       STATE_NAMES, UMAX, X0, XMAX, batch_factors, coefficient_names,
                       coefficient_scales, coefficient_tables, reference_design,
                       reference_pot_settings, reference_tape, write_reference_files)

__all__ = ["A_ENTRIES", "B_ENTRIES", "DEG", "LIMIT", "LIMITER_GAINS", "N_TABLE_ROWS", "REF_LENGTH",
           "REFERENCE_TAPE", "RELAYS", "SPEC_BOUND", "SPEC_LIMITER_SATURATED", "SPEC_SWITCHES",
           "STATE_NAMES", "TARGETS", "UMAX", "X0", "XMAX", "autopatch_build_time", "batch_factors",
           "coefficient_names", "coefficient_scales", "coefficient_tables", "evaluate_targets",
           "example_tapes", "interpreted_kernel", "python_reference_loop", "reference_design",
           "reference_pot_settings", "reference_tape", "render_markdown", "render_readme_section",
           "run_harness", "scipy_reference", "write_reference_files"]
