"""Run, evaluate, reconfigure: tune the damping pot of runtapes/damped.yaml so that the first
overshoot is 10 % of the initial displacement — on the console, by bisection on the pot.

For x'' + kc·x' + x = 0 from x(0) = x0, x'(0) = 0 the first overshoot is
x0·exp(-ζπ/√(1-ζ²)) with kc = 2ζ, so 20 % needs ζ = 0.4559 (kc = 0.9119): the script
prints what it found beside that value.

    python examples/tune_damping.py
"""
from __future__ import annotations

import math
from pathlib import Path

import hybridsim as hs

TAPE = Path(__file__).resolve().parent.parent / "runtapes" / "damped.yaml"
TARGET = 0.20          # first overshoot / initial displacement


def overshoot(con: hs.Console, kc: float) -> float:
    """Set the pot, reset (mode IC), run 10 s, and read the first overshoot off the trace."""
    con.set_pot("kc", kc)
    con.reset()
    x0 = con.states()["x"]
    tr = con.run(10.0)
    return -float(tr["x"].min()) / x0


def main() -> float:
    con = hs.Console(TAPE, set={"run.record_every": 1})
    lo, hi = 0.05, 1.0                     # overshoot falls as the damping grows
    start = con.snapshot()
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if overshoot(con, mid) > TARGET:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-4:                 # the pot's resolution
            break
    kc = 0.5 * (lo + hi)
    con.restore(start)
    zeta = -math.log(TARGET) / math.sqrt(math.pi ** 2 + math.log(TARGET) ** 2)
    print(f"kc = {kc:.4f} for a {TARGET:.0%} overshoot (exact: 2ζ = {2 * zeta:.4f}); "
          f"overshoot there {overshoot(con, kc):.4f}")
    return kc


if __name__ == "__main__":
    main()
