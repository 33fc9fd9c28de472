patchboard: relay oscillator
description: |
  An integrator in a loop with a two-level relay with hysteresis h: x ramps at ±M between
  -h and +h, a limit cycle of period 4·h/M (h = 0.5, M = 0.3: 20/3 s).  With `locate: true`
  the relay switches at the crossing inside the step, so the period is exact at any step.
components:
  - {id: x, type: integrator, ic: 0.0, inputs: [s]}
  - {id: s, type: relay, input: x, levels: 2, hysteresis: 0.5, magnitude: 0.3, locate: true}
