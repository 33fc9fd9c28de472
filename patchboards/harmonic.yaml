patchboard: harmonic oscillator
description: |
  x'' = -omega^2 x with omega = 1 rad/s, x(0) = 0.5 MU, v(0) = 0.
  Integrator 'v' integrates -x (from the inverter) to give -v... two inverting
  integrators and an inverter close the loop.
components:
  - id: v          # out = -∫ kx  = -∫ x dt  -> represents  x' = v? see note
    type: integrator
    ic: 0.0
    inputs: [{from: kx, gain: 1}]
    note: "v = -∫ ω²·x dt : the velocity"
  - id: x
    type: integrator
    ic: 0.5
    inputs: [{from: negv, gain: 1}]
    note: "x = -∫ (-v) dt"
  - id: negv
    type: inverter
    inputs: [v]
  - id: kx
    type: pot
    setting: 1.0
    input: x
