"""The data preprocessor (seed 000 §5.1, §5.3; the "DATA PREPROCESSOR" of §4.1).

It reduces raw vehicle data - a reference trajectory, mass and inertias,
aerodynamic derivatives against Mach, surface and jet data - to the
time-varying coefficients ``K1 ... K25`` of the small-perturbation equations
of motion at every data update point (one row per ``update_interval``, by
straight-line interpolation of the trajectory, seed §5.3), as a coefficient
table the problem file and ``synth gains`` read.

The equations the coefficients belong to (angles in degrees, rates in deg/s;
the seed's Eqs. 4.1-16 to 4.1-20 with the simplifications of §4.3: flight-path
speed perturbation ``v = 0``, reference sideslip 0, APS forces neglected against
APS moments; the seed's own numbering of the K's is garbled in the OCR, so the
numbering here is this module's)::

    alpha' = K1 alpha + q + K2 de
    q'     = K3 alpha + K4 q + K5 de + K6 u_y
    beta'  = K7 beta + K8 p + K9 r + K10 phi + K11 dr
    p'     = K12 beta + K13 p + K14 r + K15 da + K16 dr + K22 u_x + K24 u_z
    r'     = K17 beta + K18 p + K19 r + K20 da + K21 dr + K23 u_x + K25 u_z
    phi'   = p,   psi' = r

with ``u_x, u_y, u_z`` in {-1, 0, +1} the roll, pitch and yaw jet commands.
The defining formulas (``qS = qbar S``; derivatives per radian; the primed
lateral derivatives fold the product of inertia in, Eqs. 4.1-13 to 4.1-15)::

    K1 = -qS C_L_alpha/(m V)        K2 = -qS C_L_de/(m V)
    K3 = qS c C_m_alpha/I_y         K4 = qS c^2 C_m_q/(2 V I_y)     K5 = qS c C_m_de/I_y
    K6 = (180/pi) T_y l_y/I_y
    K7 = qS C_Y_beta/(m V)   K8 = sin alpha0   K9 = -cos alpha0   K10 = g cos gamma0/V
    K11 = qS C_Y_dr/(m V)
    L_x = qS b C_l_x/I_x, N_x = qS b C_n_x/I_z   (x = beta, da, dr; for p, r: b^2/(2V))
    D = 1 - I_xz^2/(I_x I_z):   L'_x = (L_x + (I_xz/I_x) N_x)/D,   N'_x = (N_x + (I_xz/I_z) L_x)/D
    K12..K16 = L'_beta, L'_p, L'_r, L'_da, L'_dr;   K17..K21 = N'_beta, N'_p, N'_r, N'_da, N'_dr
    K22, K23 = (180/pi)(T_x l_x/I_x)/D * (1, I_xz/I_z)        roll jets on p, r
    K24, K25 = (180/pi)(T_z l_z/I_z)/D * (I_xz/I_x, 1)        yaw jets on p, r

Besides ``K1..K25`` the table carries the trajectory at the update points
(``h V qbar mach alpha0 gamma0``) and the requested closed-loop characteristics
for ``synth gains`` (``omega_sp``: ``omega_sp^2 = -K3 + K_alpha_design |K5|``,
a bandwidth that grows with elevon power so that the gains stay practical).

A vehicle file (YAML, ``kind: vehicle_data``) names ``trajectory`` (CSV with
``t h V qbar mach alpha0 gamma0``), ``update_interval``, ``length``, ``mass``
(``m S b c I_x I_y I_z I_xz g``, each ``{value, unit, source}``), ``aero``
(a ``mach`` list and one list per derivative), ``surfaces``, ``jets`` (thrust,
arm per axis; ``isp_s``; ``valve_delay_s``), ``design`` and ``output``
(``csv:``, default ``coefficients.csv`` next to the file).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, TableError
from ..yamlio import Node, load_yaml, read_input_text

G0 = 9.80665
MASS_KEYS = ("m", "S", "b", "c", "I_x", "I_y", "I_z", "I_xz", "g")
AERO_KEYS = ("C_L_alpha", "C_L_de", "C_m_alpha", "C_m_q", "C_m_de", "C_Y_beta", "C_Y_dr",
             "C_l_beta", "C_l_p", "C_l_r", "C_n_beta", "C_n_p", "C_n_r", "C_l_da", "C_n_da",
             "C_l_dr", "C_n_dr")
TRAJECTORY_COLUMNS = ("t", "h", "V", "qbar", "mach", "alpha0", "gamma0")
JET_AXES = ("roll", "pitch", "yaw")
SURFACES = ("elevon", "aileron", "rudder")
DESIGN_KEYS = ("zeta_sp", "K_alpha_design", "zeta_dr", "omega_dr", "T_spiral", "T_roll")

#: What each coefficient is (the equation term it multiplies), for listings and tapes.
K_MEANING = {
    "K1": "Z_alpha: alpha' per alpha [1/s]", "K2": "Z_de: alpha' per elevon [1/s]",
    "K3": "M_alpha: q' per alpha [1/s^2]", "K4": "M_q: q' per q [1/s]",
    "K5": "M_de: q' per elevon [1/s^2]", "K6": "pitch jets: q' per command [deg/s^2]",
    "K7": "Y_beta [1/s]", "K8": "sin alpha0: beta' per p", "K9": "-cos alpha0: beta' per r",
    "K10": "g cos gamma0/V: beta' per phi [1/s]", "K11": "Y_dr [1/s]",
    "K12": "L'_beta [1/s^2]", "K13": "L'_p [1/s]", "K14": "L'_r [1/s]", "K15": "L'_da [1/s^2]",
    "K16": "L'_dr [1/s^2]", "K17": "N'_beta [1/s^2]", "K18": "N'_p [1/s]", "K19": "N'_r [1/s]",
    "K20": "N'_da [1/s^2]", "K21": "N'_dr [1/s^2]",
    "K22": "roll jets: p' per command [deg/s^2]", "K23": "roll jets: r' per command [deg/s^2]",
    "K24": "yaw jets: p' per command [deg/s^2]", "K25": "yaw jets: r' per command [deg/s^2]",
}


@dataclass
class VehicleData:
    """The raw data of one vehicle and trajectory, as read from a vehicle file."""

    file: str
    title: str
    trajectory: dict[str, np.ndarray]
    update_interval: float
    length: float
    mass: dict[str, float]
    mach: np.ndarray
    aero: dict[str, np.ndarray]
    surfaces: dict[str, dict[str, float]]
    jets: dict[str, dict[str, float]]
    isp: float
    valve_delay: float
    design: dict[str, float]
    output_csv: Path
    sources: dict[str, str] = field(default_factory=dict)

    def jet_moment(self, axis: str) -> float:
        """Control moment of one axis' jets [N m]: thrust × lever arm."""
        j = self.jets[axis]
        return j["thrust_N"] * j["arm_m"]

    def propellant_rate(self, axis: str) -> float:
        """Propellant flow while one axis' jets fire [kg/s]: T/(Isp g0)."""
        return self.jets[axis]["thrust_N"] / (self.isp * G0)


def _finite(node: Node, key: str, what: str, positive: bool = False) -> float:
    v = node.number(key, positive=positive)
    if abs(v) > 1e15:
        raise node.error(key, f"'{key}' is {v:g}", f"{what} of a plausible size")
    return v


def _value(node: Node, key: str, what: str, positive: bool = True) -> tuple[float, str]:
    spec = node.get(key)
    if key not in node:
        raise node.error(None, f"missing key '{key}'", f"{what}: {{value: number, source: text}}")
    if isinstance(spec, dict):
        spec.unknown_keys({"value", "unit", "source"}, f"'{key}'")
        src = spec.need("source", str, "where the number came from (a seed section, or 'chosen')")
        spec.text("unit")        # a name (kg, m^2): a list or mapping there is an error
        return _finite(spec, "value", what, positive), src
    raise node.error(key, f"'{key}' is {spec!r}", "{value: number, unit: text, source: text}")


def _list(node: Node, key: str, n: int | None = None) -> np.ndarray:
    v = node.get(key)
    if key not in node:
        raise node.error(None, f"missing key '{key}'", "a list of numbers", TableError)
    if not isinstance(v, list) or not v:
        raise node.error(key, f"'{key}' is {v!r}", "a list of numbers", TableError)
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or abs(x) > 1e6:
            raise node.error(key, f"'{key}' holds {x!r}", "finite numbers of a plausible size", TableError)
        out.append(float(x))
    if n is not None and len(out) != n:
        raise node.error(key, f"'{key}' has {len(out)} values for {n} Mach numbers",
                         f"{n} values", TableError)
    return np.array(out)


def read_trajectory(path: Path, length: float) -> dict[str, np.ndarray]:
    """The trajectory CSV (``#`` comment lines allowed): columns of :data:`TRAJECTORY_COLUMNS`."""
    if not path.exists():
        raise TableError(f"trajectory file '{path.name}' not found", file=str(path),
                         expected="a CSV next to the vehicle file")
    rows, header, first = [], None, 0
    # the shared reader: a regular file of at most 32 MiB, UTF-8 (a binary file was a traceback)
    for i, line in enumerate(read_input_text(path, "trajectory file", TableError).splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        cells = [c.strip() for c in s.split(",")]
        if header is None:
            header, first = cells, i
            missing = [c for c in TRAJECTORY_COLUMNS if c not in header]
            if missing:
                raise TableError(f"no column '{missing[0]}'", file=str(path), place=f"line {i}",
                                 expected="columns " + ", ".join(TRAJECTORY_COLUMNS))
            continue
        if len(cells) != len(header):
            raise TableError(f"{len(cells)} cells for {len(header)} columns", file=str(path),
                             place=f"line {i}", expected=f"{len(header)} cells")
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            raise TableError(f"a cell is not a number: {s!r}", file=str(path), place=f"line {i}",
                             expected="numbers") from None
        if not all(math.isfinite(v) for v in vals):
            raise TableError("a cell is not finite", file=str(path), place=f"line {i}",
                             expected="finite numbers")
        rows.append(vals)
    if header is None or len(rows) < 2:
        raise TableError("the trajectory has fewer than two rows", file=str(path),
                         expected="a header and at least two rows")
    data = np.array(rows)
    cols = {h: data[:, k] for k, h in enumerate(header)}
    t = cols["t"]
    if np.any(np.diff(t) <= 0):
        raise TableError("time column 't' is not increasing", file=str(path), place=f"line {first}",
                         expected="strictly increasing times")
    if t[0] > 0 or t[-1] < length - 1e-9:
        raise TableError(f"the trajectory covers {t[0]:g}..{t[-1]:g} s, not 0..{length:g} s",
                         file=str(path), expected="rows from 0 to the study's length")
    for name in ("V", "qbar", "mach"):
        if np.any(cols[name] <= 0):
            raise TableError(f"column '{name}' has a value <= 0", file=str(path),
                             expected=f"{name} > 0 everywhere")
    return {c: cols[c] for c in TRAJECTORY_COLUMNS}


def load_vehicle(path: str | Path) -> VehicleData:
    """Read and check a vehicle file (``kind: vehicle_data``)."""
    path = Path(path)
    doc = load_yaml(path, "vehicle file")
    doc.unknown_keys({"kind", "title", "trajectory", "update_interval", "length", "mass", "aero",
                      "surfaces", "jets", "design", "output"}, "a vehicle file")
    kind = doc.get_typed("kind", str, "a string")
    if kind != "vehicle_data":
        raise doc.error("kind", f"kind is {kind!r}", "kind: vehicle_data")
    length = _finite(doc, "length", "a run length", positive=True)
    interval = _finite(doc, "update_interval", "an update interval", positive=True)
    if interval > length or abs(length / interval - round(length / interval)) > 1e-9:
        raise doc.error("update_interval", f"update interval {interval:g} s does not divide {length:g} s",
                        "an interval that divides the length")
    traj = read_trajectory(path.parent / doc.need("trajectory", str, "the trajectory CSV"), length)
    sources: dict[str, str] = {}
    mnode = doc.need("mass", Node, "a mapping of mass and inertia data")
    mnode.unknown_keys(set(MASS_KEYS), "the 'mass' section")
    mass = {}
    for k in MASS_KEYS:
        mass[k], sources[k] = _value(mnode, k, k, positive=(k != "I_xz"))
    if mass["I_xz"] ** 2 >= mass["I_x"] * mass["I_z"]:
        raise mnode.error("I_xz", "I_xz^2 >= I_x I_z", "a physical inertia tensor")
    anode = doc.need("aero", Node, "aerodynamic derivatives against Mach")
    anode.unknown_keys(set(AERO_KEYS) | {"mach", "source"}, "the 'aero' section")
    sources["aero"] = anode.need("source", str, "where the derivatives came from")
    mach = _list(anode, "mach")
    if np.any(np.diff(mach) <= 0):
        raise anode.error("mach", "Mach numbers are not increasing", "strictly increasing Mach", TableError)
    aero = {k: _list(anode, k, len(mach)) for k in AERO_KEYS}
    snode = doc.need("surfaces", Node, "elevon, aileron and rudder data")
    snode.unknown_keys(set(SURFACES), "the 'surfaces' section")
    surfaces = {}
    for s in SURFACES:
        spec = snode.need(s, Node, "{max_deg, rate_deg_s, tau_s, source}")
        spec.unknown_keys({"max_deg", "rate_deg_s", "tau_s", "source"}, f"surface '{s}'")
        sources[s] = spec.need("source", str, "where the numbers came from")
        surfaces[s] = {k: _finite(spec, k, k, positive=True) for k in ("max_deg", "rate_deg_s", "tau_s")}
    jnode = doc.need("jets", Node, "roll, pitch and yaw jets, isp_s, valve_delay_s")
    jnode.unknown_keys(set(JET_AXES) | {"isp_s", "valve_delay_s"}, "the 'jets' section")
    jets = {}
    for a in JET_AXES:
        spec = jnode.need(a, Node, "{thrust_N, arm_m, source}")
        spec.unknown_keys({"thrust_N", "arm_m", "source"}, f"jets '{a}'")
        sources[f"jets.{a}"] = spec.need("source", str, "where the numbers came from")
        jets[a] = {k: _finite(spec, k, k, positive=True) for k in ("thrust_N", "arm_m")}
    isp, sources["isp"] = _value(jnode, "isp_s", "specific impulse")
    delay, sources["valve_delay"] = _value(jnode, "valve_delay_s", "valve delay")
    dnode = doc.need("design", Node, "requested closed-loop characteristics")
    dnode.unknown_keys(set(DESIGN_KEYS) | {"source"}, "the 'design' section")
    sources["design"] = dnode.need("source", str, "where the numbers came from")
    design = {k: _finite(dnode, k, k, positive=True) for k in DESIGN_KEYS}
    onode = doc.get_typed("output", Node, "a mapping {csv: path}", None)
    csv_name = "coefficients.csv"
    if onode is not None:
        onode.unknown_keys({"csv"}, "the 'output' section")
        csv_name = onode.need("csv", str, "a path")
    return VehicleData(str(path), str(doc.get("title", path.stem)), traj, interval, length, mass, mach,
                       aero, surfaces, jets, isp, delay, design, path.parent / csv_name, sources)


def coefficient_tables(vd: VehicleData) -> dict[str, np.ndarray]:
    """``t``, the trajectory, ``K1..K25`` and the requested characteristics at the update points."""
    n = int(round(vd.length / vd.update_interval))
    t = np.arange(n + 1) * vd.update_interval
    tr = {k: np.interp(t, vd.trajectory["t"], vd.trajectory[k]) for k in TRAJECTORY_COLUMNS if k != "t"}
    mach = np.clip(tr["mach"], vd.mach[0], vd.mach[-1])     # constant beyond the table's ends
    C = {k: np.interp(mach, vd.mach, v) for k, v in vd.aero.items()}
    m, S, b, c = (vd.mass[k] for k in ("m", "S", "b", "c"))
    Ix, Iy, Iz, Ixz, g = (vd.mass[k] for k in ("I_x", "I_y", "I_z", "I_xz", "g"))
    V, qS = tr["V"], tr["qbar"] * S
    a0, g0 = np.radians(tr["alpha0"]), np.radians(tr["gamma0"])
    deg = 180.0 / math.pi
    D = 1.0 - Ixz * Ixz / (Ix * Iz)
    i1, i3 = Ixz / Ix, Ixz / Iz
    K: dict[str, np.ndarray] = {"t": t, **tr}
    K["K1"] = -qS * C["C_L_alpha"] / (m * V)
    K["K2"] = -qS * C["C_L_de"] / (m * V)
    K["K3"] = qS * c * C["C_m_alpha"] / Iy
    K["K4"] = qS * c * c * C["C_m_q"] / (2.0 * V * Iy)
    K["K5"] = qS * c * C["C_m_de"] / Iy
    K["K6"] = np.full_like(t, deg * vd.jet_moment("pitch") / Iy)
    K["K7"] = qS * C["C_Y_beta"] / (m * V)
    K["K8"] = np.sin(a0)
    K["K9"] = -np.cos(a0)
    K["K10"] = g * np.cos(g0) / V
    K["K11"] = qS * C["C_Y_dr"] / (m * V)
    for first, keys in ((12, ("beta", "p", "r", "da", "dr")),):
        for j, x in enumerate(keys):
            arm = b * b / (2.0 * V) if x in ("p", "r") else b
            L = qS * arm * C[f"C_l_{x}"] / Ix
            N = qS * arm * C[f"C_n_{x}"] / Iz
            K[f"K{first + j}"] = (L + i1 * N) / D
            K[f"K{first + 5 + j}"] = (N + i3 * L) / D
    Lx = deg * vd.jet_moment("roll") / Ix
    Nz = deg * vd.jet_moment("yaw") / Iz
    K["K22"] = np.full_like(t, Lx / D)
    K["K23"] = np.full_like(t, i3 * Lx / D)
    K["K24"] = np.full_like(t, i1 * Nz / D)
    K["K25"] = np.full_like(t, Nz / D)
    d = vd.design
    K["omega_sp"] = np.sqrt(np.maximum(-K["K3"], 0.0) + d["K_alpha_design"] * np.abs(K["K5"]))
    return K


def write_coefficients(vd: VehicleData, K: dict[str, np.ndarray], path: Path | None = None) -> Path:
    """Write the table as CSV (written whole or not at all), with a header saying what it is."""
    from ..report.files import write_text
    path = Path(path or vd.output_csv)
    names = list(K)
    lines = [f"# coefficient tables of the small-perturbation equations, written by 'hybridsim preprocess'",
             f"# from {Path(vd.file).name} ({vd.title}): STAND-IN data, not the seed's GDC/B-9U vehicle.",
             f"# one row per {vd.update_interval:g} s; K1..K25 as defined in hybridsim/tape/preprocess.py",
             ",".join(names)]
    for row in zip(*(K[k] for k in names)):
        lines.append(",".join(repr(float(v)) for v in row))
    return write_text(path, "\n".join(lines) + "\n")


def preprocess(path: str | Path, out: str | Path | None = None) -> tuple[VehicleData, dict[str, np.ndarray], Path]:
    """Load a vehicle file, compute the coefficient tables and write them."""
    vd = load_vehicle(path)
    K = coefficient_tables(vd)
    bad = [k for k, v in K.items() if not np.all(np.isfinite(v))]
    if bad:
        raise InputError(f"coefficient {bad[0]} is not finite at some update point", file=vd.file,
                         expected="data that give finite coefficients")
    return vd, K, write_coefficients(vd, K, out)
