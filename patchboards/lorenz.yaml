patchboard: Lorenz attractor
description: |
  x' = sigma(y - x), y' = x(rho - z) - y, z' = xy - beta·z with sigma = 10, rho = 28,
  beta = 8/3.  Scaled xm = x/30, ym = y/30, zm = z/60; integrators at rate ×10:
  xm' = 10(ym - xm), ym' = 28xm - 60 xm·zm - ym, zm' = 15 xm·ym - 2.667 zm.
components:
  - {id: xm, type: integrator, rate: 10, ic: 0.0333, inputs: [kxy, kxx]}
  - {id: ym, type: integrator, rate: 10, ic: 0.0333,
     inputs: [{from: kyx, gain: 10}, {from: kyxz, gain: 10}, kyy]}
  - {id: zm, type: integrator, rate: 10, ic: 0.0167, inputs: [{from: kzxy, gain: 10}, kzz]}
  - {id: negx, type: inverter, inputs: [xm]}
  - {id: negy, type: inverter, inputs: [ym]}
  - {id: kxy, type: pot, setting: 1.0, input: negy, note: "scaled coefficient sigma*Ymax/Xmax/rate"}
  - {id: kxx, type: pot, setting: 1.0, input: xm, note: "scaled coefficient sigma/rate"}
  - {id: kyx, type: pot, setting: 0.28, input: negx, note: "scaled coefficient rho*Xmax/Ymax/(10*rate)"}
  - {id: xz, type: multiplier, x: xm, y: zm}
  - {id: kyxz, type: pot, setting: 0.6, input: xz, note: "scaled coefficient Xmax*Zmax/Ymax/(10*rate)"}
  - {id: kyy, type: pot, setting: 0.1, input: ym, note: "scaled coefficient 1/rate"}
  - {id: nxy, type: multiplier, x: negx, y: ym}
  - {id: kzxy, type: pot, setting: 0.15, input: nxy, note: "scaled coefficient Xmax*Ymax/Zmax/(10*rate)"}
  - {id: kzz, type: pot, setting: 0.2667, input: zm, note: "scaled coefficient beta/rate"}
