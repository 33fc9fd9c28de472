patchboard: Lorenz attractor (annotated for the scaling program)
description: |
  x' = sigma(y - x), y' = x(rho - z) - y, z' = xy - beta·z.
components:
  - {id: x, type: integrator, inputs: [{from: kxy, gain: 10}, {from: kxx, gain: 10}], represents: "x"}
  - {id: y, type: integrator, inputs: [{from: kyx, gain: 10}, {from: kyxz, gain: 10}, kyy], represents: "y"}
  - {id: z, type: integrator, inputs: [{from: kzxy, gain: 10}, kzz], represents: "z"}
  - {id: negx, type: inverter, inputs: [x]}
  - {id: negy, type: inverter, inputs: [y]}
  - {id: kxy, type: pot, setting: 0.5, input: negy, realises: "sigma"}
  - {id: kxx, type: pot, setting: 0.5, input: x, realises: "sigma"}
  - {id: kyx, type: pot, setting: 0.5, input: negx, realises: "rho"}
  - {id: xz, type: multiplier, x: x, y: z}
  - {id: kyxz, type: pot, setting: 0.5, input: xz}
  - {id: kyy, type: pot, setting: 0.5, input: y}
  - {id: nxy, type: multiplier, x: negx, y: y}
  - {id: kzxy, type: pot, setting: 0.5, input: nxy}
  - {id: kzz, type: pot, setting: 0.5, input: z, realises: "beta"}
