"""Helpers for writing small problems and annotated patches in tests."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "runtapes" / "problems"

OSC_PATCH = """\
patchboard: test oscillator
components:
  - {id: v, type: integrator, inputs: [kx, kc], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: pot, setting: 0.5, input: x, realises: "w2"}
  - {id: kc, type: pot, setting: 0.5, input: v, realises: "c"}
  - {id: kv, type: pot, setting: 0.5, input: negv}
"""

OSC_PROBLEM = """\
problem: 1
name: test oscillator
patchboard: patch.yaml
states:
  x: {{unit: m, ic: 0.8, max: 1.0}}
  v: {{unit: m/s, ic: 0.0, max: {vmax}}}
constants: {{w2: {w2}, c: {c}}}
equations:
  x: "v"
  v: "-w2*x - c*v"
time_scale: {beta}
run: {{length: {length}, step: 0.002, interrupt: 0.1, method: rk4, record_every: 5}}
scaling: {{rates: {rates}}}
static_check: {{ics: test, tolerance: 0.001}}
dynamic_check: {{tolerance: 0.1}}
"""


def write_osc(tmp: Path, *, w2=1.0, c=0.2, vmax=1.0, beta=100, length=6.0, rates="auto",
              patch=OSC_PATCH) -> Path:
    tmp.mkdir(parents=True, exist_ok=True)
    (tmp / "patch.yaml").write_text(patch)
    p = tmp / "problem.yaml"
    p.write_text(OSC_PROBLEM.format(w2=w2, c=c, vmax=vmax, beta=beta, length=length, rates=rates))
    return p
