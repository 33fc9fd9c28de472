"""Paced runs of the reference workload, as the digital console measures them."""
from __future__ import annotations

from pathlib import Path

def paced(b, path: Path, n_int: int | None) -> dict:
    """Per-interrupt overhead and the highest time scale sustained without overruns, as
    the digital console measures them (:func:`hybridsim.digital.measure.measure_paced`)."""
    from ..digital.measure import measure_paced
    if b.quick:
        mp = measure_paced(path, repeats=3, trials=1, trial_wall=0.1, max_wall=0.3)
    else:
        mp = measure_paced(path, repeats=7, trials=2)
    fast = fast_ladder(path, b.quick)
    run1000 = mp.get("tape_time_scale_run", {})
    return {"status": "measured", "source": "hybridsim.digital.measure.measure_paced",
            "tape": mp.get("name"), "interval_s": mp.get("interval_s"),
            "interrupts": mp.get("interrupts"),
            "overhead_us": mp.get("bare_overhead_us"),
            "cycle_minus_analog_us": None,
            "analog_us_per_interval": mp.get("analog_us_per_interval"),
            "highest_clean_time_scale": mp.get("sustained_time_scale"),
            "highest_clean_time_scale_realtime": mp.get("sustained_time_scale_realtime"),
            "realtime": mp.get("realtime"),
            "cycle_limit_time_scale": mp.get("cycle_limit_time_scale"),
            "overruns_at_1000": [run1000.get("overruns")]
            if run1000.get("time_scale") == 1000 else _overruns_at(path, 1000.0),
            "ladder": [{"time_scale": t["time_scale"], "runs": 1,
                        "clean_runs": int(t["overruns"] == 0), "overruns": [t["overruns"]],
                        "cycle_median_us": None, "cycle_max_us": t.get("cycle_max_us"),
                        "budget_us": 1e6 * (mp.get("interval_s") or 1.0) / t["time_scale"]}
                       for t in mp.get("trials", [])],
            "fast": fast,
            "raw": mp}


def fast_ladder(path: Path, quick: bool) -> dict:
    """The same sustained ladder (trials as :func:`measure_paced` runs them) on the ``fast``
    kernel, without and with real-time scheduling."""
    from ..digital.measure import sustained_time_scale
    out: dict = {"kernel": "fast"}
    for key, rt in (("", False), ("_realtime", True)):
        s = sustained_time_scale(path, kernel="fast", realtime=rt, trials=1 if quick else 2,
                                 trial_wall=0.1 if quick else 0.5)
        out["highest_clean_time_scale" + key] = s["sustained_time_scale"]
        out["ladder" + key] = s["ladder"]
        out["start" + key] = s["start"]
        if rt:
            out["realtime"] = s["granted"]
    return out

def _overruns_at(path: Path, beta: float) -> list[int]:
    from ..digital.console import DigitalConsole
    from ..tape.runtape import load_tape
    r = DigitalConsole(load_tape(path), mode="paced", time_scale=beta).run()
    return [len(r.overruns)]
