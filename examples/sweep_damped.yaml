# A run tape with a 'sweep:' section: 'hybridsim sweep examples/sweep_damped.yaml'.
# The oscillator of runtapes/damped.yaml (x'' + kc x' + kx x = 0); the ranges are chosen
# to show the spread of the overshoot with the damping and the initial displacement.
runtape: 1
name: damped oscillator sweep
patchboard: ../patchboards/damped.yaml
pots: {kx: 1.0, kc: 0.2}
ics: {x: 0.8, v: 0.0}
run: {length: 20.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v], record_every: 5}
sweep:
  mode: monte_carlo
  runs: 500
  seed: 1
  vary:
    - {pot: kc, low: 0.05, high: 0.8}
    - {ic: x, mean: 0.8, sd: 0.05}
    - {param: v.rate, values: [0.9, 1.0, 1.1]}
  results: [final, peak, min]
  index:
    - {integral: x**2}
  traces: [x]
output: ../out/sweep_damped
