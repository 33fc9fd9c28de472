patchboard: digital attitude loop with aero/jet blending
description: |
  A pitch-attitude plant on the analog side, closed through the digital side:
      theta' = w,   w' = G_a·qbar(t)·d_aero + G_j·d_jet + m_dist
  with G_a = 0.5 (pot 'pa'), G_j = 0.4 (pot 'pj') and a small constant
  disturbance moment.  The digital program samples theta and w through the ADC
  trunks, computes a sampled-data PD law u, blends it between the aerodynamic
  surface (weight rising with the dynamic pressure qbar) and the reaction jets,
  and writes the two DACs 'daero' and 'djet' at every interrupt.  The dynamic
  pressure qbar(t) is a coefficient table fed through the multiplying DAC
  'eff'.  Integrators at rate ×1000 for a 1000× time scale.
components:
  - id: negw
    type: integrator
    rate: 1000
    ic: 0.0
    inputs: [pa, pj, pdist]
    note: "-w = -∫ (G_a·qbar·d_aero + G_j·d_jet + m) dt"
  - id: th
    type: integrator
    rate: 1000
    ic: 0.4
    inputs: [negw]
    note: "theta = ∫ w dt"
  - id: w
    type: inverter
    inputs: [negw]
  - id: daero
    type: dac
    bits: 16
    realises: "aerodynamic surface command (digital program)"
  - id: eff
    type: dac
    input: daero
    bits: 16
    realises: "qbar(t)·d_aero (table-driven multiplying DAC)"
  - id: pa
    type: pot
    setting: 0.5
    input: eff
    realises: "G_a"
  - id: djet
    type: dac
    bits: 16
    realises: "reaction-jet command (digital program)"
  - id: pj
    type: pot
    setting: 0.4
    input: djet
    realises: "G_j"
  - id: ref
    type: reference
    value: 0.01
  - id: pdist
    type: pot
    setting: 0.2
    input: ref
    realises: "disturbance moment 0.002"
  - id: adc_th
    type: adc
    input: th
    bits: 16
  - id: adc_w
    type: adc
    input: w
    bits: 16
