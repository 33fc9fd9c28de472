# The triangular-wave rate-command test of seed 000 §6.2 (Fig. 6.2-8): the reentry study's
# problem (reentry.yaml, taken over whole by 'extends') with the pitch and bank commands
# replaced by alternating rate pulses of 0.04 deg/s, 50 s wide - a triangular wave of attitude
# command, 2 deg peak (the columns alpha_c_tri and phi_c_tri of commands.csv, written by
# make_commands.py).  Everything else - vehicle, aero laws, jets, valve delay, schedule (rudder
# and aileron on at 220 s, APS off at 240 s), checks, pacing - is reentry.yaml's.
#   hybridsim tape build runtapes/reentry/reentry_triangle.yaml   # -> built/reentry_triangle.yaml
#   hybridsim run runtapes/reentry/built/reentry_triangle.yaml    # checks, then 395 s paced at 1000x
problem: 1
extends: reentry.yaml
name: booster reentry, triangular-wave rate-command test (seed 000 Fig. 6.2-8)
# the hand-wired patch (its signals - jets, surface rates, commands - are what the study's
# figures read by name)
patch: manual
patchboard: ../../patchboards/reentry/reentry.yaml
description: >-
  Alternating pitch and bank rate-command pulses of 0.04 deg/s, 50 s wide (a triangular
  wave of attitude command, 2 deg peak); elevons on throughout, rudder and aileron on at
  220 s, APS off at 240 s; jets through a 0.14 s valve delay.  Stand-in data (vehicle.yaml).
coefficients:
  alpha_c: {csv: commands.csv, column: alpha_c_tri, time_column: t}
  phi_c: {csv: commands.csv, column: phi_c_tri, time_column: t}
# Dynamic check 0-30 s with reentry.yaml's time tolerance (0.2 s; the reasoning is there): the
# pitch jets fire on the first ramp from ~15 s, and from 27.9 s the ramp's pitch pulses graze the
# dead-band edge and fire a little earlier or later on the machine (pointwise de 0.60 % FS at
# 27.9 s; in the tube 0.11 %, every switching within 0.021 s).  The check ends at 30 s: from
# 33 s the slow ramps (0.04 deg/s) hold the pitch switching function at the edge long enough that
# a pulse's two edges move apart (0.09 s at 35.0 s, 1.9 s at 87 s over 0-395 s), the impulse
# delivered differs and the states stay apart after it (de 1.5 % FS outside the tube at 33.4 s;
# over the whole run 2.6 %, and the roll jets switch 154 times on the machine, 152 in the
# digital simulation) - a real divergence of the grazing relay, not a shift in time.
dynamic_check: {length: 30.0, tolerance: 0.5, time_tolerance: 0.2, coefficients: stairstep}
tape: built/reentry_triangle.yaml
output: ../../out/reentry_triangle
