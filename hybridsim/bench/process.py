"""Whole ``hybridsim`` processes timed from outside, as an installed user runs them: wall
time, CPU time (the process and its children, e.g. the strip chart's helper) and peak RSS
of one command, measured by a wrapper process of its own, whose children's rusage is the
command's alone.  Used by the harness's warm-run row and ``benchmarks/warm_run.py``."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

_WRAPPER = ("import resource, subprocess, sys, time\n"
            "t0 = time.perf_counter(); r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, "
            "stderr=subprocess.DEVNULL)\n"
            "wall = time.perf_counter() - t0\n"
            "u = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
            "print(r.returncode, wall, u.ru_utime + u.ru_stime, u.ru_maxrss)\n")


def installed_env(tmp: str | Path) -> dict[str, str]:
    """The environment of a measured process: as after an install, Python's bytecode cache
    written and used (an environment that sets PYTHONDONTWRITEBYTECODE has every process
    compile hybridsim's modules, ~0.1 s CPU, which an installed user does not pay); kept
    under ``tmp`` (PYTHONPYCACHEPREFIX), not beside the package's sources."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")
    return env


def time_process(cmd: list[str], cwd: str | Path, env: dict[str, str] | None = None,
                 timeout: float = 900) -> tuple[int, float, float, float]:
    """(exit code, wall s, CPU s of the process and its children, peak RSS MB) of ``cmd``."""
    r = subprocess.run([sys.executable, "-c", _WRAPPER, *cmd], capture_output=True, text=True,
                       env=env, cwd=str(cwd), timeout=timeout)
    rc, wall, cpu, rss = r.stdout.split()
    return int(rc), float(wall), float(cpu), int(rss) / 1024.0
