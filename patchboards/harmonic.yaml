patchboard: harmonic oscillator
description: |
  x'' = -omega²·x with omega = 1 rad/s, x(0) = 0.5 MU, v(0) = 0.
  Two inverting integrators and an inverter close the loop:
  v = -∫ kx·x dt (so v' = -omega²·x) and x = -∫ (-v) dt (so x' = v).
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [kx], note: "v = -∫ omega²·x dt, the velocity"}
  - {id: x, type: integrator, ic: 0.5, inputs: [negv], note: "x = -∫ (-v) dt"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: pot, setting: 1.0, input: x, note: "omega² = 1"}
