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
# Dynamic check 0-25 s (pitch jets firing on the first ramp from ~15 s): from 27.9 s pitch pulses
# of the ramp graze the dead-band edge and fire at slightly different times on the machine than
# in the digital simulation (de 0.60 % FS at 27.9 s, 1.6 % at 33.6 s over 0-50 s) - the grazing
# relay of reentry.yaml's dynamic-check note, on this command.
dynamic_check: {length: 25.0, tolerance: 0.5, coefficients: stairstep}
tape: built/reentry_triangle.yaml
output: ../../out/reentry_triangle
