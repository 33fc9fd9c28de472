"""What an optimisation interrupted by the operator (Ctrl-C) leaves behind.

Interrupted in its search, the optimiser writes the best candidate so far (its report says
where the search stopped, :func:`hybridsim.optimize.search.interruption`).  Interrupted
before the search began — while the kernel was compiled — nothing has been scored: the
report says so, and no tape is written, so that no file claims an optimum."""
from __future__ import annotations

from pathlib import Path

from ..report.files import output_directory, write_json
from ..tape.runtape import RunTape

UNSTARTED = ("interrupted by the operator (Ctrl-C) before the search started (while the kernel "
             "was compiled): no candidate was scored, no optimised tape was written")


def write_unstarted_report(tape: RunTape, outdir: str | Path) -> Path:
    """``*_optimize.json`` of a search interrupted before it began; an optimised tape of an
    earlier search in ``outdir`` is removed (it would sit beside a report that is not its own)."""
    outdir = output_directory(outdir)
    stem = Path(tape.file).stem
    for old in (outdir / f"{stem}_optimised.yaml",):
        if old.is_file() and not old.is_symlink():
            old.unlink()
    return write_json(outdir / f"{stem}_optimize.json",
                      {"tape": tape.file, "interrupted": True, "started": False, "status": UNSTARTED,
                       "runs": 0, "J": None, "files": {}})
