patchboard: paced Mathieu equation
description: |
  Mathieu equation x'' + c(t)·x = 0 with the time-varying coefficient
  c(t) = w0^2 (1 + eps cos(2 w0 t)), w0 = 0.2 rad/s, eps = 0.1 (parametric
  resonance: the amplitude grows about e^(eps w0 t / 4)).  c(t) is not a pot:
  the digital side brings it over through the multiplying DAC 'cx' as a
  stairstep, one new value per data update point (fast data transfer, seed
  Fig. 5.3-2).  The DAC carries 20·c (0.72…0.88 MU) and the pot 'kc' takes the
  factor 0.05 back out.  Integrators are at rate ×1000 for a 1000× time scale.
components:
  - id: v
    type: integrator
    rate: 1000
    ic: 0.0
    inputs: [kc]
    note: "v = -∫ c(t)·x dt (the velocity)"
  - id: x
    type: integrator
    rate: 1000
    ic: 0.1
    inputs: [negv]
    note: "x = ∫ v dt"
  - id: negv
    type: inverter
    inputs: [v]
  - id: cx
    type: dac
    input: x
    bits: 16
    realises: "20·c(t)·x (multiplying DAC, table-driven)"
  - id: kc
    type: pot
    setting: 0.05
    input: cx
    realises: "1/20"
  - id: adc_x
    type: adc
    input: x
    bits: 16
    note: "trunk the digital side samples at every interrupt"
