patchboard: Van der Pol oscillator
description: |
  x'' - mu·(1 - x²)·x' + x = 0, mu = 1.  Scaled xm = x/2.5, vm = v/3:
  xm' = 1.2·vm ;  vm' = mu·vm - mu·6.25·xm²·vm - 0.8333·xm.
  Coefficients above 1 use input gain 10 with the pot at a tenth.
components:
  - {id: xm, type: integrator, ic: 0.8, inputs: [{from: kxv, gain: 10}]}
  - {id: vm, type: integrator, ic: 0.0, inputs: [kmu, {from: knl, gain: 10}, kxx]}
  - {id: negv, type: inverter, inputs: [vm]}
  - {id: kxv, type: pot, setting: 0.12, input: negv, note: "scaled coefficient Vmax/Xmax"}
  - {id: kmu, type: pot, setting: 1.0, input: negv, note: "scaled coefficient mu"}
  - {id: x2, type: multiplier, x: xm, y: xm}
  - {id: x2v, type: multiplier, x: x2, y: vm}
  - {id: knl, type: pot, setting: 0.625, input: x2v, note: "scaled coefficient mu*Xmax**2"}
  - {id: kxx, type: pot, setting: 0.8333, input: xm, note: "scaled coefficient Xmax/Vmax"}
