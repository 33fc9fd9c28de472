"""The reference workload of the benchmark harness (``../shared/benchmarks/reference-workload.md``),
transcribed: the model, its coefficient tables and scaling, the relays and the limiter, the
spec's check figures, and the patch/tape/CSV that ``benchmarks/make_reference.py`` writes."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

STATE_NAMES = ("du", "alpha", "q", "theta", "beta", "p", "r", "phi", "psi", "dh")
XMAX = np.array([200.0, 0.2, 0.2, 0.2, 0.1, 0.2, 0.2, 0.5, 0.5, 20000.0])
X0 = np.array([0.0, 0.02, 0.0, 0.05, 0.01, 0.02, 0.0, 0.1, -0.05, 0.0])
UMAX = np.array([1.0, 1.0, 1.0, 0.2, 1.0])
A_ENTRIES = [
    (0, 0, -0.02, "aero"), (0, 1, 2.0, "aero"), (0, 3, -9.8, "kin"), (0, 9, 1e-4, "aero"),
    (1, 0, -1e-4, "aero"), (1, 1, -0.5, "aero"), (1, 2, 1.0, "kin"), (1, 3, 1e-3, "kin"),
    (1, 9, 1e-6, "aero"),
    (2, 0, 1e-4, "aero"), (2, 1, -4.0, "aero"), (2, 2, -0.3, "aero"), (2, 5, 0.05, "kin"),
    (3, 2, 1.0, "kin"), (3, 6, 0.02, "kin"),
    (4, 1, 0.02, "kin"), (4, 4, -0.3, "aero"), (4, 5, 0.3, "kin"), (4, 6, -0.95, "kin"),
    (4, 7, 1.4e-3, "kin"),
    (5, 2, 0.02, "kin"), (5, 4, -3.0, "aero"), (5, 5, -0.4, "aero"), (5, 6, 0.2, "aero"),
    (6, 2, -0.02, "kin"), (6, 4, 2.5, "aero"), (6, 5, -0.05, "aero"), (6, 6, -0.3, "aero"),
    (7, 2, 0.01, "kin"), (7, 5, 1.0, "kin"), (7, 6, 0.1, "kin"),
    (8, 2, 0.01, "kin"), (8, 6, 1.0, "kin"),
    (9, 1, -1.0, "vel"), (9, 3, 1.0, "vel"),
]
B_ENTRIES = [
    (2, 0, 0.06, "jet"), (2, 3, -1.5, "aero"), (2, 4, 0.04, "dist"),
    (5, 1, 0.08, "jet"), (5, 2, 0.01, "jet"), (5, 4, 0.03, "dist"),
    (6, 1, 0.01, "jet"), (6, 2, 0.05, "jet"),
]
N_TABLE_ROWS = 396          # t = 0 … 395 s
REF_LENGTH = 395.0
DEG = math.pi / 180.0
#: relay r: (attitude state, rate state, k [s], deadband [deg], hysteresis [deg])
RELAYS = (("pitch", 3, 2, 1.0, 0.5, 0.1), ("roll", 7, 5, 0.8, 1.0, 0.2), ("yaw", 8, 6, 1.0, 0.5, 0.1))
LIMIT = 0.05                # flap saturation, rad
LIMITER_GAINS = (2.0, 0.5)  # on alpha and q
#: the spec's check figures
SPEC_SWITCHES = {"rk4": (3840, 2117, 506), "euler": (3910, 2140, 512)}
SPEC_BOUND = 0.52
SPEC_LIMITER_SATURATED = 2
#: the workload as a tape under runtapes/ (written by benchmarks/make_reference.py)
REFERENCE_TAPE = "reentry_ref.yaml"

def coefficient_names() -> list[str]:
    return ([f"a_{r}_{c}" for r, c, _, _ in A_ENTRIES] + [f"b_{r}_{c}" for r, c, _, _ in B_ENTRIES])

def coefficient_tables() -> tuple[np.ndarray, np.ndarray]:
    """(t[396], c_phys[396, 43]) drawn exactly as the spec says (rng 12345, in order)."""
    rng = np.random.default_rng(12345)
    t = np.arange(N_TABLE_ROWS, dtype=float)
    qbar = 0.2 + 0.8 * np.exp(-((t - 200.0) / 110.0) ** 2)
    vel = 7000.0 - 15.0 * t
    cols = []
    for _, _, base, kind in A_ENTRIES + B_ENTRIES:
        ramp = rng.uniform(-0.2, 0.2)
        amp = rng.uniform(0.0, 0.1)
        per = rng.uniform(30.0, 200.0)
        ph = rng.uniform(0.0, 2.0 * np.pi)
        per2 = rng.uniform(40.0, 90.0) if kind == "dist" else None
        wig = 1.0 + ramp * t / 395.0 + amp * np.sin(2.0 * np.pi * t / per + ph)
        if kind == "aero":
            c = base * qbar * wig
        elif kind == "kin":
            c = base * wig
        elif kind == "vel":
            c = base * vel * wig
        elif kind == "jet":
            c = base * (1.0 + 0.3 * t / 395.0)
        else:
            c = base * (np.sin(2.0 * np.pi * t / per + ph) + 0.5 * np.sin(2.0 * np.pi * t / per2) + ramp)
        cols.append(c)
    return t, np.array(cols).T.copy()

def coefficient_scales() -> np.ndarray:
    """scale[j]: physical coefficient → machine-unit coefficient (XMAX/UMAX ratios)."""
    return np.array([XMAX[c] / XMAX[r] for r, c, _, _ in A_ENTRIES]
                    + [UMAX[c] / XMAX[r] for r, c, _, _ in B_ENTRIES])

def batch_factors(n_runs: int = 64) -> np.ndarray:
    """(n_runs, 5) multipliers of (k_pitch, k_roll, k_yaw, limiter alpha gain, limiter q gain);
    run 0 nominal, runs 1… from default_rng(12346) U(0.5, 1.5)."""
    rng = np.random.default_rng(12346)
    f = np.ones((n_runs, 5))
    f[1:] = rng.uniform(0.5, 1.5, size=(n_runs - 1, 5))
    return f

def reference_pot_settings(factors: np.ndarray | None = None) -> dict[str, float]:
    """Pot settings for the relay rate gains and the limiter gains (optionally scaled)."""
    f = np.ones(5) if factors is None else np.asarray(factors, dtype=float)
    out = {}
    for i, (name, att, rate, k, _, _) in enumerate(RELAYS):
        kk = k * f[i] * XMAX[rate] / XMAX[att]     # e in MU of the attitude
        out[f"k_{name}"] = kk / 10.0 if name == "pitch" else kk
    out["g_alpha"] = LIMITER_GAINS[0] * f[3] * XMAX[1] / UMAX[3] / 10.0
    out["g_q"] = LIMITER_GAINS[1] * f[4] * XMAX[2] / UMAX[3] / 10.0
    return out

def reference_design() -> dict:
    """The patch (as a mapping), the DAC scales and the gain choice, from the spec.

    Sign conventions: integrator out = IC − ∫Σgᵢinᵢ, so each integrator's inputs must
    sum to −ẋₘ: every DAC term carries −cₘ (its tape scale includes −1), except the flap
    term whose input (the limiter on an inverting summer) is already −u₃.  A relay fed with
    −e (a summer's output) takes the opposite state of one fed with +e, so its output
    ``M·s`` with M = 1 is u = −M·s_true directly.  A scaled coefficient whose largest
    magnitude exceeds 1 (DAC full scale) goes in on input gain 10 with its scale ÷ 10.
    """
    _, table = coefficient_tables()
    scale = coefficient_scales()
    names = coefficient_names()
    peak = np.abs(table * scale).max(axis=0)
    comps: list[dict] = []
    inputs: dict[int, list[dict]] = {i: [] for i in range(10)}
    dac_scale: dict[str, float] = {}
    dacs: list[dict] = []
    u_src = {0: "jet_pitch", 1: "jet_roll", 2: "jet_yaw", 3: "flap", 4: "u4"}
    for j, (row, col, base, kind) in enumerate(A_ENTRIES + B_ENTRIES):
        is_b = j >= len(A_ENTRIES)
        gain = 10 if peak[j] > 1.0 else 1
        sign = 1.0 if (is_b and col == 3) else -1.0
        src = u_src[col] if is_b else STATE_NAMES[col]
        dac_scale[names[j]] = sign * scale[j] / gain
        dacs.append({"id": names[j], "type": "dac", "input": src, "bits": 32,
                     "realises": f"{'B' if is_b else 'A'}[{row},{col}] ({kind}, base {base:g})"
                                 f" x {'UMAX' if is_b else 'XMAX'}[{col}]/XMAX[{row}]"
                                 + (" / 10 (gain 10)" if gain == 10 else "")})
        inputs[row].append({"from": names[j], "gain": gain})
    for i, name in enumerate(STATE_NAMES):
        comps.append({"id": name, "type": "integrator", "ic": float(X0[i] / XMAX[i]), "rate": 1,
                      "inputs": inputs[i], "represents": f"x{i} = {name} / {XMAX[i]:g}"})
    comps.append({"id": "u4", "type": "reference", "value": 1.0, "represents": "u4 = 1"})
    pots = reference_pot_settings()
    for name, att, rate, k, d, hy in RELAYS:
        a, r = STATE_NAMES[att], STATE_NAMES[rate]
        comps.append({"id": f"k_{name}", "type": "pot", "setting": pots[f"k_{name}"], "resolution": 0.0,
                      "input": r, "realises": f"k = {k:g} s x XMAX[{r}]/XMAX[{a}]"
                                             + (" / 10 (gain 10)" if name == "pitch" else "")})
        comps.append({"id": f"e_{name}", "type": "summer",
                      "inputs": [{"from": a, "gain": 1},
                                 {"from": f"k_{name}", "gain": 10 if name == "pitch" else 1}],
                      "represents": f"-e = -({a} + k {r}) in MU of {a}"})
        comps.append({"id": f"jet_{name}", "type": "relay", "input": f"e_{name}",
                      "deadband": d * DEG / XMAX[att], "hysteresis": hy * DEG / XMAX[att],
                      "magnitude": 1.0, "levels": 3,
                      "represents": f"u = -M s ({name} jets), d = {d:g} deg, h = {hy:g} deg"})
    comps.append({"id": "g_alpha", "type": "pot", "setting": pots["g_alpha"], "resolution": 0.0,
                  "input": "alpha", "realises": "2.0 x XMAX[alpha]/UMAX[3] / 10 (gain 10)"})
    comps.append({"id": "g_q", "type": "pot", "setting": pots["g_q"], "resolution": 0.0,
                  "input": "q", "realises": "0.5 x XMAX[q]/UMAX[3] / 10 (gain 10)"})
    comps.append({"id": "flap_cmd", "type": "summer",
                  "inputs": [{"from": "g_alpha", "gain": 10}, {"from": "g_q", "gain": 10}],
                  "represents": "-(2.0 alpha + 0.5 q) / UMAX[3]"})
    lim = LIMIT / UMAX[3]
    comps.append({"id": "flap", "type": "limiter", "input": "flap_cmd", "low": -lim, "high": lim,
                  "represents": "-u3 = -sat(2.0 alpha + 0.5 q, +-0.05 rad) / 0.2"})
    comps.extend(dacs)
    patch = {"patchboard": "reentry_ref",
             "description": "Reference workload (../shared/benchmarks/reference-workload.md): 10-state "
                            "LTV re-entry small-perturbation model, 43 multiplying DACs, 3 reaction-jet "
                            "relays, 1 flap limiter. Generated by benchmarks/make_reference.py - do not "
                            "edit.",
             "components": comps}
    return {"patch": patch, "dac_scale": dac_scale, "names": names, "gains":
            {n: (10 if peak[j] > 1.0 else 1) for j, n in enumerate(names)}}

def reference_tape(method: str = "rk4", csv_name: str = "reentry_ref_tables.csv",
                   patchboard: str = "../patchboards/reentry_ref.yaml") -> dict:
    design = reference_design()
    step = 1e-3 if method == "rk4" else 1e-4
    return {
        "runtape": 1,
        "name": "reentry_ref" + ("" if method == "rk4" else "_euler"),
        "description": "The fixed benchmark reference workload (RK4, h = 1 ms, 395 intervals of 1 s). "
                       "Generated by benchmarks/make_reference.py - do not edit.",
        "patchboard": patchboard,
        "time_scale": 1,
        "pots": reference_pot_settings(),
        "ics": {n: float(X0[i] / XMAX[i]) for i, n in enumerate(STATE_NAMES)},
        "dacs": {n: {"csv": csv_name, "column": n, "scale": float(design["dac_scale"][n])}
                 for n in design["names"]},
        "run": {"length": REF_LENGTH, "step": step, "method": method, "interrupt": 1.0,
                "record": list(STATE_NAMES) + ["flap", "jet_pitch", "jet_roll", "jet_yaw"],
                "record_every": int(round(1.0 / step)), "kernel": "straight",
                "overload": {"threshold": 1.0, "policy": "flag"}},
        "pace": {"mode": "unpaced", "time_scale": 1000},
        "output": "../out/reentry_ref",
    }

def _plain(obj):
    """numpy scalars → Python numbers, recursively (for yaml.safe_dump)."""
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj

def write_reference_files(root: str | Path) -> list[Path]:
    """Write patchboards/reentry_ref.yaml, runtapes/reentry_ref.yaml and the coefficient CSV."""
    import yaml

    from ..report.files import write_text
    root = Path(root)
    design = reference_design()
    t, table = coefficient_tables()
    names = design["names"]
    lines = [",".join(["t"] + names)]
    for i in range(len(t)):
        lines.append(",".join([repr(float(t[i]))] + [repr(float(v)) for v in table[i]]))
    out = []
    out.append(write_text(root / "runtapes" / "reentry_ref_tables.csv", "\n".join(lines) + "\n"))
    head = "# Generated by benchmarks/make_reference.py from ../shared/benchmarks/reference-workload.md\n"
    out.append(write_text(root / "patchboards" / "reentry_ref.yaml",
                          head + yaml.safe_dump(_plain(design["patch"]), sort_keys=False, width=110)))
    out.append(write_text(root / "runtapes" / "reentry_ref.yaml",
                          head + yaml.safe_dump(_plain(reference_tape()), sort_keys=False, width=110)))
    return out
