patchboard: harmonic oscillator (annotated for the scaling program)
description: |
  x'' = -omega^2 x.  Integrator 'v' makes v from -omega^2 x (pot kx on x), 'x' makes x
  from -v.  Only the integrators say what they represent; the inverter derives it and
  the scaling program computes the pot and the integrator rates.
components:
  - {id: v, type: integrator, inputs: [kx], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: pot, setting: 0.5, input: x, realises: "omega**2"}
  - {id: kv, type: pot, setting: 0.5, input: negv}
