"""Prints the APS switching laws of an optimisation report in the seed's engineering form
(seed 000 §6.2: "E_zc = 1.42 (psi - psi_c) + 2.41 r", angles in degrees, rates in deg/s).

A switching-line pot p takes signal X (scale s_X: problem units per MU) into the summer E
(scale s_E) with input gain g, so its engineering gain is  p * g * s_E / s_X.  The scales
come from the run tape's scaling section, the wiring from its patchboard.

    python runtapes/reentry/engineering_laws.py out/reentry_opt1000/reentry_optimize.json
"""
import json
import sys
from pathlib import Path

import yaml

LAWS = {  # switching function: (summer, position pot, rate pot, error, rate)
    "E_yc (pitch)": ("ey", "kpy", "kry", "(alpha - alpha_c)", "q"),
    "E_zc (yaw)": ("ez", "kpz", "krz", "(psi - psi_c)", "r"),
    "E_xc (roll)": ("ex", "kpx", "krx", "(phi - phi_c)", "p"),
}


def gains(tape_path: Path, pots: dict[str, float]) -> dict[str, tuple[float, float]]:
    tape = yaml.safe_load(tape_path.read_text())
    scale = {k: abs(v["scale"]) for k, v in tape["scaling"]["signals"].items()}
    patch = yaml.safe_load((tape_path.parent / tape["patchboard"]).read_text())
    comps = {c["id"]: c for c in patch["components"]}
    out = {}
    for law, (summer, kp, kr, _, _) in LAWS.items():
        g = {}
        for w in comps[summer]["inputs"]:
            src, gain = (w["from"], w.get("gain", 1)) if isinstance(w, dict) else (w, 1)
            g[src] = gain
        eng = []
        for pot in (kp, kr):
            x = comps[pot]["input"]
            eng.append(pots[pot] * g[pot] * scale[summer] / scale[x])
        out[law] = (eng[0], eng[1])
    return out


def main(report: str) -> None:
    r = json.loads(Path(report).read_text())
    tape = Path(r["tape"])
    for title, values in (("start", r["start"]["values"]), ("optimum", r["optimum_dialled"])):
        print(f"{title}:")
        for law, (kp, kr) in gains(tape, {**values}).items():
            _, _, _, err, rate = LAWS[law]
            print(f"  {law.split()[0]} = {kp:.3g} {err} + {kr:.3g} {rate}")


if __name__ == "__main__":
    main(sys.argv[1])
