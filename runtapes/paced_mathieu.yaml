runtape: 1
name: paced Mathieu equation
description: |
  x'' + c(t) x = 0, c(t) = 0.04 (1 + 0.1 cos 0.4 t): a time-varying coefficient
  brought over through a DAC as a stairstep at a 1 s update interval, paced at
  1000× real time (a 1 ms wall budget per interrupt), 395 s of problem time in
  0.395 s of wall time, as in the seed's reentry study (Section 5.3).
patchboard: ../patchboards/paced_mathieu.yaml
time_scale: 1000
pots: {kc: 0.05}
ics: {x: 0.1, v: 0.0}
dacs:
  cx: {csv: paced_mathieu.csv, column: c, scale: 20.0}
digital:
  tasks:
    - {program: logger, signals: [adc_x]}
pace:
  mode: paced
  time_scale: 1000
  drop_factor: 2
  min_time_scale: 1
run:
  length: 395.0
  step: 0.01
  method: rk4
  interrupt: 1.0
  record: [x, v, cx]
  record_every: 10
output: ../out/paced_mathieu
