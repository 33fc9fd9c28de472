runtape: 1
name: relay oscillator (located switching)
description: limit cycle of period 4 h / M = 20/3 s, the relay switching at the located crossing.
patchboard: ../patchboards/relay_oscillator.yaml
run: {length: 40.0, step: 0.04, method: rk4, interrupt: 1.0, record: [x, s], record_every: 1}
output: ../out/relay_oscillator
