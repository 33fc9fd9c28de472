"""The component vocabulary of the analog console.

Each entry says what one element computes, in machine units (MU, −1…+1), which
inputs ("ports") it has, which numeric parameters it takes and how they map to
the parameter array the kernel reads (``p``), and how much memory it keeps
between steps (``m``).  Everything numeric is *data* (a slot in ``p``): changing
a pot, a DAC value, a limit or a relay dead-band never recompiles the kernel;
only the wiring (sources and input gains 1/10) is compiled in.

Signal conventions (as on the real machine):

=============  =====================================================  ==========
type           output                                                 overload?
=============  =====================================================  ==========
integrator     ``IC − (rate/β)·∫ Σ gᵢ·inᵢ dt`` (inverting); optional    watched
               logic control ports ``hold`` (freeze), ``reset`` (to
               IC while 1), ``load`` + ``load_value`` (on a rising
               edge of ``load`` the output takes ``load_value``)
summer         ``−Σ gᵢ·inᵢ`` (inverting)                               watched
inverter       ``−in`` (a summer with one input of gain 1)             watched
pot            ``k·in``, 0 ≤ k ≤ 1, quantised to the pot resolution    –
dac            ``c·in`` (multiplying DAC) or ``c`` with no input;      –
               ``c`` written by the digital side, held between
               interrupts, quantised to ``bits``; ``hold: linear``:
               ramps from each table row to the next (first-order
               hold, the ramp meets every row at its update point)
adc            ``in`` (a trunk the digital side samples)               –
multiplier     ``x·y``                                                 watched
divider        ``x/y``                                                 watched
sqrt           ``√max(in, 0)``                                         watched
dfg            piecewise-linear ``f(in)`` through breakpoints,         watched
               constant beyond the end points
limiter        ``min(max(in, lo), hi)``                                watched
deadband       ``in − d`` above d, ``in + d`` below −d, else 0         watched
comparator     logic 1 when ``Σ gᵢ·inᵢ > +hysteresis`` … 0 when        –
               ``< −hysteresis`` (sampled once per step; with
               ``locate: true`` the step is split at the crossing)
switch         ``a`` when ``control`` is logic 1, else ``b``            –
relay          ``M·s``, s ∈ {−1, 0, +1}: three-level bang-bang with    –
               dead-band d and hysteresis h (reaction jets); or
               two-level (``levels: 2``) with hysteresis h;
               ``locate: true`` as for the comparator
track_hold     follows ``input`` while ``control`` is 1, holds it       watched
               while 0
delay          ``in(t − T)``, T in problem seconds (T ≥ one step),     watched
               read at every stage time: 4-point Lagrange (cubic)
               interpolation of the step samples, error O(h⁴)
reference      ``value`` (default +1 MU)                               –
function       ``f(t)/scale``: a safe expression of problem time t     watched
               (sin cos … step ramp pulse pulses, ``table(t)``) or a
               table (inline or CSV, linear or cubic), at every stage
abs, sign      ``|in|``, ``sign(in)`` (port ``input``)                   watched/–
min, max       ``min(a, b)``, ``max(a, b)``                            watched
and, or, not   logic of logic inputs (> 0.5 is 1)                      –
flipflop       set/reset memory (reset wins), ``ic`` 0 or 1            –
monostable     1 for ``width`` problem s after a rising edge           –
edge           1 for one step at a rising (``rising: 1``) or           –
               falling (``rising: 0``) edge of ``input``
noise          ``amplitude·N(0,1)``, a new seeded sample every         –
               ``interval`` problem seconds (counter-based: the same
               seed gives the same sequence whatever the run split)
=============  =====================================================  ==========

Discontinuous and memory elements (comparator, relay, track_hold, noise and
the logic elements and, or, not, flipflop, monostable, edge) are *sampled once
per integration step, at the step start* (and at a located switching instant);
their outputs are held through the Runge–Kutta stages of that step (hysteresis
and edge memory is updated there).  Memoryless nonlinearities (limiter,
deadband, dfg, switch given its held control, multiplier, divider, sqrt, abs,
sign, min, max), ``function`` sources, linear-hold DACs and delays are evaluated
at every stage, at the stage's own problem time.
"""
from __future__ import annotations

from dataclasses import dataclass, field

#: Input gains available on the machine's summing junctions.
MACHINE_GAINS: tuple[float, ...] = (1.0, 10.0)
#: Integrator rate (time-scale) settings.
RATE_SETTINGS: tuple[float, ...] = (1.0, 10.0, 100.0, 1000.0)
#: Servo-set pots have four decimal digits.
DEFAULT_POT_RESOLUTION = 1e-4
DEFAULT_DAC_BITS = 16


@dataclass(frozen=True)
class Param:
    """A numeric parameter of a component, stored in the kernel's ``p`` array."""

    name: str
    default: float | None  # None: required
    low: float | None = None
    high: float | None = None
    doc: str = ""


@dataclass(frozen=True)
class ComponentType:
    """What one element of the console is.

    ``summing``: the element has a summing junction (``inputs:`` list with gains).
    ``ports``: named single inputs (``input``, ``x``, ``control`` …); ``optional_ports``
    may be left unconnected.  ``feedthrough``: the output depends on the inputs
    *now* (False for integrators, delays and sources: they break algebraic loops).
    ``watched``: the output is an amplifier watched for overload.  ``sampled``:
    the element is evaluated once per step at the step start.  ``memory``: how many
    slots of ``m`` it keeps (delays add their ring buffer at set-up).
    """

    name: str
    doc: str
    summing: bool = False
    ports: tuple[str, ...] = ()
    optional_ports: tuple[str, ...] = ()
    params: tuple[Param, ...] = ()
    feedthrough: bool = True
    watched: bool = True
    sampled: bool = False
    memory: int = 0
    min_inputs: int = 0
    max_inputs: int | None = None
    table_params: tuple[str, ...] = field(default=())  # variable-length lists (dfg breakpoints)


_T = ComponentType
COMPONENT_TYPES: dict[str, ComponentType] = {t.name: t for t in [
    _T("integrator", "inverting integrator", summing=True,
       optional_ports=("hold", "reset", "load", "load_value"),
       params=(Param("ic", 0.0, -1e3, 1e3, "initial condition, MU"),
               Param("rate", 1.0, doc="time-scale setting ×1/×10/×100/×1000")),
       feedthrough=False, min_inputs=1),
    _T("summer", "inverting summer", summing=True, min_inputs=1),
    _T("inverter", "sign changer", summing=True, min_inputs=1, max_inputs=1),
    _T("pot", "coefficient potentiometer", ports=("input",), watched=False,
       params=(Param("setting", None, 0.0, 1.0, "0 ≤ k ≤ 1"),
               Param("resolution", DEFAULT_POT_RESOLUTION, 0.0, 0.1, "setting step"))),
    _T("dac", "digital-to-analog converter (multiplying when it has an input)",
       optional_ports=("input",), watched=False,
       params=(Param("value", 0.0, -1.0, 1.0, "register value, MU"),
               Param("bits", float(DEFAULT_DAC_BITS), 2, 32, "converter resolution"))),
    _T("adc", "analog-to-digital trunk", ports=("input",), watched=False,
       params=(Param("bits", float(DEFAULT_DAC_BITS), 2, 32, "converter resolution"),)),
    _T("multiplier", "x·y", ports=("x", "y")),
    _T("divider", "x/y", ports=("x", "y")),
    _T("sqrt", "square root of a non-negative input", ports=("input",)),
    _T("dfg", "diode function generator (piecewise-linear)", ports=("input",),
       table_params=("x", "y")),
    _T("limiter", "saturation", ports=("input",),
       params=(Param("low", -1.0, doc="lower limit, MU"), Param("high", 1.0, doc="upper limit, MU"))),
    _T("deadband", "dead zone", ports=("input",),
       params=(Param("width", None, 0.0, None, "half-width d, MU"),)),
    _T("comparator", "comparator: logic 1 when the input sum is positive", summing=True,
       watched=False, sampled=True, memory=1, min_inputs=1,
       params=(Param("hysteresis", 0.0, 0.0, None, "half-width of the hysteresis band, MU"),)),
    _T("switch", "electronic switch driven by a logic signal", ports=("control", "a", "b"),
       watched=False),
    _T("relay", "bang-bang relay with dead-band and hysteresis", ports=("input",),
       watched=False, sampled=True, memory=2,
       params=(Param("deadband", 0.0, 0.0, None, "d, MU"),
               Param("hysteresis", 0.0, 0.0, None, "h, MU"),
               Param("magnitude", 1.0, -1.0, 1.0, "output M, MU"),
               Param("levels", 3.0, 2.0, 3.0, "2 (on/off in both senses) or 3 (with dead-band)"))),
    _T("track_hold", "track-and-hold", ports=("input", "control"), sampled=True, memory=1),
    _T("delay", "transport delay", ports=("input",), feedthrough=False, sampled=True,
       params=(Param("time", None, 0.0, None, "delay T, problem seconds"),
               Param("initial", 0.0, doc="output before T has elapsed, MU"))),
    _T("function", "function of problem time: expression or table, at every stage", feedthrough=False,
       params=(Param("scale", 1.0, 0.0, None, "output = f(t)/scale (problem units per MU)"),)),
    _T("abs", "absolute value", ports=("input",)),
    _T("sign", "sign (−1, 0, +1)", ports=("input",), watched=False),
    _T("min", "smaller of two inputs", ports=("a", "b")),
    _T("max", "larger of two inputs", ports=("a", "b")),
    _T("and", "logic and", ports=("a", "b"), watched=False, sampled=True, memory=1),
    _T("or", "logic or", ports=("a", "b"), watched=False, sampled=True, memory=1),
    _T("not", "logic not", ports=("input",), watched=False, sampled=True, memory=1),
    _T("flipflop", "set/reset flip-flop (reset wins)", ports=("set", "reset"), watched=False,
       sampled=True, memory=1, params=(Param("ic", 0.0, 0.0, 1.0, "state at reset, 0 or 1"),)),
    _T("monostable", "monostable: a pulse of given width on a rising edge", ports=("input",),
       watched=False, sampled=True, memory=5,
       params=(Param("width", None, 0.0, None, "pulse width, problem seconds"),)),
    _T("edge", "edge detector: 1 for one step at an edge", ports=("input",), watched=False,
       sampled=True, memory=4, params=(Param("rising", 1.0, 0.0, 1.0, "1 rising, 0 falling edge"),)),
    _T("reference", "reference voltage", watched=False, feedthrough=False,
       params=(Param("value", 1.0, -1.0, 1.0, "MU"),)),
    _T("noise", "seeded Gaussian noise generator", watched=False, feedthrough=False,
       sampled=True, memory=1,
       params=(Param("amplitude", 0.1, 0.0, 1.0, "standard deviation, MU"),
               Param("interval", None, 0.0, None, "sample-and-hold interval, problem seconds"),
               Param("seed", 1.0, 0.0, 2.0**52, "generator seed"))),
]}

#: Types whose output is a logic level (0/1) rather than an analog voltage.
LOGIC_TYPES = frozenset({"comparator", "and", "or", "not", "flipflop", "monostable", "edge"})
#: Types whose output can be NaN while every input is finite: the divider (0/0) and a function
#: of time (an expression such as sin(t)/t at t = 0).  Every other type gives a non-finite
#: output only from a non-finite input, or overflows to ±inf, which a latched peak keeps.
NAN_FROM_FINITE = frozenset({"divider", "function"})
#: Types that may carry ``locate: true`` (the step is split at their switching instant).
LOCATABLE = frozenset({"comparator", "relay"})
#: Integrator ports that take logic signals.
CONTROL_PORTS = ("hold", "reset", "load")
