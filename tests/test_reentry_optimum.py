"""The reentry study's APS optimisation (seed 000 §6.2): J = J_error + J_fuel lower at the
optimum with both components reported and checked against numpy on the optimised tape's
own run, the optimum rebuilt from the problem and passing its static and dynamic check
(§5.5), the laws in engineering units, and the weights of the problem file."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from hybridsim.cli import main

from conftest import RUNTAPES

REENTRY = RUNTAPES / "reentry"
BUILT = REENTRY / "built" / "reentry_hand.yaml"    # the hand patch: engineering_laws reads its summers
sys.path.insert(0, str(REENTRY))
from engineering_laws import gains  # noqa: E402


def _short_tape(tmp_path: Path, length: float) -> Path:
    """The built tape over its first ``length`` s, optimising the pitch pass alone on a 3 x 3
    grid (no gradient search), J = J_error + J_fuel (every path absolute, so that the copy runs from tmp_path)."""
    data = yaml.safe_load(BUILT.read_text())
    for key in ("patchboard", "problem"):
        data[key] = str((BUILT.parent / data[key]).resolve())
    data["dynamic_check"]["reference"] = str((BUILT.parent / data["dynamic_check"]["reference"]).resolve())
    data.pop("output", None)
    data["run"]["length"] = length
    opt = data["optimize"]
    # a 3 x 3 grid around the full study's pitch optimum (kpy 0.21, kry 0.43)
    opt["parameters"] = [{"pot": "kpy", "low": 0.1, "high": 0.3, "grid": 3},
                         {"pot": "kry", "low": 0.3, "high": 0.75, "grid": 3}]  # start 0.3, 0.738 inside
    opt["passes"] = [opt["passes"][0]]
    opt["gradient"] = False
    opt["index"] = [t for t in opt["index"] if "hydraulic" not in t]   # its window is 340-395 s
    path = tmp_path / "reentry.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return path


def test_weights_of_the_problem_file() -> None:
    """a1 = a2 = 1/(1 deg)^2 and b = 395 s / (1 % of 45 000 kg x g), in MU: the error signals
    carry 3 and 5 deg per MU, the propellant integrators 1000 N per MU (the patch's scale)."""
    tape = yaml.safe_load(BUILT.read_text())
    sig = tape["scaling"]["signals"]
    assert abs(sig["ea"]["scale"]) == 3.0 and abs(sig["ephi"]["scale"]) == 5.0
    for w in ("wy", "wx", "wz"):
        assert abs(sig[w]["scale"]) == 1000.0
    b = 395.0 / (0.01 * 45000.0 * 9.80665)
    weights = {t.get("integral") or t.get("final"): t["weight"] for t in tape["optimize"]["index"]}
    assert weights["ea**2"] == pytest.approx(3.0 ** 2, rel=1e-12)
    assert weights["ephi**2"] == pytest.approx(5.0 ** 2, rel=1e-12)
    for w in ("wy", "wx", "wz"):
        assert weights[w] == pytest.approx(1000.0 * b, rel=1e-4)


def test_engineering_laws_reproduce_the_problem_constants_at_the_start() -> None:
    """The pots of the built tape, in the seed's engineering form, are the problem's kp, kr."""
    tape = yaml.safe_load(BUILT.read_text())
    prob = yaml.safe_load((REENTRY / "reentry.yaml").read_text())["constants"]
    laws = gains(BUILT, tape["pots"])
    assert laws["E_yc (pitch)"] == pytest.approx((prob["kpy"], prob["kry"]), rel=1e-6)
    assert laws["E_zc (yaw)"] == pytest.approx((prob["kpz"], prob["krz"]), rel=1e-6)
    assert laws["E_xc (roll)"] == pytest.approx((prob["kpx"], prob["krx"]), rel=1e-6)


def test_pitch_pass_lowers_J_and_the_optimum_passes_its_checks(tmp_path: Path) -> None:
    tape = _short_tape(tmp_path, 60.0)
    assert main(["optimize", str(tape), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    r = json.loads((tmp_path / "o" / "reentry_optimize.json").read_text())
    start, best = r["start"]["J_terms"], r["J_terms"]
    names = list(best)
    assert [n.split("×")[0] for n in names] == ["integral(ea**2)", "integral(ephi**2)", "final(wy)",
                                                "final(wx)", "final(wz)"]
    assert r["J"] < r["start"]["J"] and sum(best.values()) == pytest.approx(r["J"], rel=1e-9)
    # both components move: the pitch jets' propellant and the pitch error (the others held)
    assert best[names[2]] != start[names[2]] and best[names[0]] != start[names[0]]
    assert best[names[1]] == pytest.approx(start[names[1]], rel=1e-12)     # roll gains held
    # the components against numpy on the optimised tape's own run, from the CLI
    assert r["verification"]["rebuilt"], r["verification"]
    opt = Path(r["files"]["tape"])
    import hybridsim.api as api
    tape = api.load_tape(opt, set=["run.length=60"])
    tape.run.record = ["ea", "wy"]
    res = api.run(tape, unpaced=True, checks=True)      # raises unless its setup checks pass
    assert res.setup is not None and res.setup.passed
    tr = res.trace
    ej = 9.0 * np.trapezoid(np.asarray(tr["ea"]) ** 2, tr.t)
    fuel = 89.51 * np.asarray(tr["wy"])[-1]
    assert ej == pytest.approx(best[names[0]], rel=1e-6)
    assert fuel == pytest.approx(best[names[2]], rel=1e-6)
    # optimise, then verify (§5.5): rebuilt from the problem at the optimum, the optimised tape
    # passed its static check and its dynamic check against the digital simulation before that run
    dyn = res.setup.dynamic
    assert res.setup.static.passed and dyn.passed and dyn.length == 50.0
    # the tape's time tolerance went through the rebuild: the jets' switchings were compared
    assert dyn.time_tolerance == 0.2 and set(dyn.switchings) == {"jy", "jx", "jz"}   # the hand patch's jet relays
    assert all(s.passed and len(s.digital) > 0 for s in dyn.switchings.values())
    assert max(dyn.errors.values()) < 0.5 and set(dyn.errors) >= {"a", "q", "de", "p", "r", "phi", "wy"}
