runtape: 1
name: digital attitude loop (PD law, aero/jet blending, performance index)
description: |
  A sampled-data control loop: the digital program reads the ADC trunks
  adc_th, adc_w at every 1 s interrupt, computes u = -(kp·theta + kd·w),
  blends it between the aerodynamic surface and the reaction jets by the
  dynamic pressure qbar(t) (a coefficient table, also fed to the analog side
  through the DAC 'eff'), writes both DACs at once and keeps the performance
  index J = Σ (theta² + 0.1 u²)·Δt.  Paced at 1000× real time.
patchboard: ../patchboards/digital_attitude.yaml
time_scale: 1000
pots: {pa: 0.5, pj: 0.4, pdist: 0.2}
ics: {th: 0.4, negw: 0.0}
dacs:
  eff:
    time: [0, 25, 50, 75, 100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 395]
    values: [0.2293, 0.2637, 0.3246, 0.4199, 0.5501, 0.7026, 0.8507, 0.9597, 1, 0.9597, 0.8507, 0.7026, 0.5501, 0.4199, 0.3246, 0.2345]
digital:
  tasks:
    - {program: pd_control, label: law, measure: adc_th, rate: adc_w, kp: 0.1, kd: 0.7,
       limit: 1.0, output: u}
    - {program: blend, label: blend, input: u, schedule: eff, low: 0.3, high: 0.7,
       high_output: daero, low_output: djet}
    - {program: performance_index, label: index, terms: {adc_th: 1.0, u: 0.1}, output: J}
    - {program: logger, label: log, signals: [adc_th, adc_w, u, blend.w, J]}
  slow_task_ms: 0
  slow_every: 1
pace:
  mode: paced
  time_scale: 1000
  drop_factor: 2
run:
  length: 395.0
  step: 0.01
  method: rk4
  interrupt: 1.0
  record: [th, w, daero, djet, eff]
  record_every: 10
output: ../out/digital_attitude
