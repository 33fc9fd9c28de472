# The blending logic of seed 000 (Eq. 4.2-24, Fig. 4.2-7, §7.2) on a command that drives every
# surface past its limit, in a full 395 s run: the reentry study's problem (reentry.yaml, taken
# over whole by 'extends') with the §6.2 schedule kept (elevons throughout, rudder and aileron
# on at 220 s, APS off at 240 s) and the 1 deg pulses replaced by saturating commands (the
# *_sat columns of commands.csv, written by make_commands.py, which says how each is sized):
#   pitch: alpha_c = +20 deg on [20, 30) s and -20 deg on [225, 235) s - with |K_alpha| = 1.4
#          an elevon command of 28 deg against the 20 deg limit;
#   roll:  phi_c = 30 deg on [221, 231) s (a bank-reversal-sized command) - K_phi_a = 0.85 at
#          221 s: 26 deg of aileron command against the 15 deg limit;
#   yaw:   a yaw-rate command r_c = 3 deg/s on [232, 236) s, in the rudder law
#          (delta_rc = -K_RR (r - r_c)) and in the yaw jets' switching line
#          (E_z = kpz (psi - psi_c) + krz (r - r_c), psi_c = the integral of r_c, 12 deg) - the
#          rudder law of reentry.yaml is a yaw damper with no command of its own; K_RR = -10.5 at
#          232 s: 32 deg of rudder command against the 15 deg limit.
# The lateral commands fall between 220 s and 240 s, where both the surfaces and the jets act
# (the region seed §4.2 studies the two logics in).  The blending logic is on (blend = 1):
#   hybridsim tape build runtapes/reentry/reentry_saturating.yaml      # single-control-system logic
#   hybridsim tape build runtapes/reentry/reentry_saturating.yaml --set mixed=1 \
#       -o runtapes/reentry/built/reentry_saturating_mixed.yaml        # mixed logic (same patch)
#   hybridsim run runtapes/reentry/built/reentry_saturating.yaml
#   python runtapes/reentry/study.py --saturating --figures runtapes/reentry/figures   # both, table + figure
# Full scales are widened for the larger motion (a to 15 deg, phi to 25 deg, ...): the maxima
# of a 395 s digital simulation of both logics, with margin.  STAND-IN vehicle data (vehicle.yaml).
problem: 1
extends: reentry.yaml
name: booster reentry, saturating commands, aero/APS blending (seed 000 Eq. 4.2-24, §7.2)
description: >-
  Pitch commands of 20 deg (at 20 s and 225 s), a 30 deg bank command (221 s) and a 3 deg/s
  yaw-rate command (232 s): each surface command about 1.4 to 2 times its limit; the
  blending logic (single or mixed) decides what the jets do.  Schedule of reentry.yaml
  (aileron and rudder on at 220 s, APS off at 240 s); stand-in data (vehicle.yaml).
patchboard: ../../patchboards/reentry/reentry_saturating_auto.yaml
states:
  a:   {unit: deg,   ic: 0.0, max: 15.0, label: "angle of attack perturbation"}
  q:   {unit: deg/s, ic: 0.0, max: 5.0, label: "pitch rate"}
  b:   {unit: deg,   ic: 0.0, max: 5.0, label: "sideslip"}
  p:   {unit: deg/s, ic: 0.0, max: 6.0, label: "roll rate"}
  r:   {unit: deg/s, ic: 0.0, max: 3.0, label: "yaw rate"}
  phi: {unit: deg,   ic: 0.0, max: 25.0, label: "bank angle perturbation"}
  psi: {unit: deg,   ic: 0.0, max: 15.0, label: "heading perturbation"}
constants:
  blend: 1.0
  mixed: 0.0
coefficients:
  alpha_c: {csv: commands.csv, column: alpha_c_sat, time_column: t}
  phi_c: {csv: commands.csv, column: phi_c_sat, time_column: t}
  r_c: {csv: commands.csv, column: r_c_sat, time_column: t}
  psi_c: {csv: commands.csv, column: psi_c_sat, time_column: t}
define:
  ea:   {expr: "alpha_c - a", max: 25.0}
  ephi: {expr: "phi_c - phi", max: 35.0}
  ey:   {expr: "kry*q - kpy*ea", max: 40.0}
  ex:   {expr: "krx*p - kpx*ephi", max: 40.0}
  ez:   {expr: "kpz*(psi - psi_c) + krz*(r - r_c)", max: 40.0}
  # the surface commands at full scales that hold them past their limits whatever the logic (the
  # patch then does not depend on the selectors: single and mixed give the same bytes)
  dec:  {expr: "K_alpha*ea - K_q*q", max: 50.0}
  dan:  {expr: "KBA*b + KPA*p - KPHA*(phi_c - phi)", max: 50.0}
  dnr:  {expr: "KRR*(r - r_c)", max: 50.0}
  uy:   {expr: "-aps_on*ey*(1 - blend_e + blend_e*sat)", max: 40.0}
  ux:   {expr: "-aps_on*ex*(1 - blend_a*lat_on + blend_a*lat_on*sata)", max: 40.0}
  uz:   {expr: "-aps_on*ez*(1 - blend_r*lat_on + blend_r*lat_on*satr)", max: 40.0}
# J as in reentry.yaml, in seconds, with the errors' new full scales (ea 25 deg, ephi 35 deg per
# MU: weights 625 and 1225 for a1 = a2 = 1/(1 deg)^2) - J_error here is dominated by the commands'
# size, not by the jets; the study reports it per axis beside the propellant.  (An 'optimize:'
# section replaces the base file's whole: the parameters are reentry.yaml's.)
optimize:
  parameters:
    - {pot: kpy, low: 0.03, high: 0.6, grid: 7}
    - {pot: kry, low: 0.05, high: 1.0, grid: 6}
    - {pot: kpz, low: 0.05, high: 1.0, grid: 6}
    - {pot: krz, low: 0.05, high: 1.0, grid: 6}
    - {pot: kpx, low: 0.05, high: 1.0, grid: 6}
    - {pot: krx, low: 0.02, high: 0.5, grid: 6}
  passes:
    - {name: pitch, parameters: [kpy, kry]}
    - {name: yaw, parameters: [kpz, krz]}
    - {name: roll, parameters: [kpx, krx]}
  gradient: {max_iter: 6, tol: 1.0e-4, step: 2.0e-2}
  index:
    - {integral: "ea**2", weight: 625.0}
    - {integral: "ephi**2", weight: 1225.0}
    - {final: "wy", weight: 89.51}
    - {final: "wx", weight: 89.51}
    - {final: "wz", weight: 89.51}
tape: built/reentry_saturating.yaml
output: ../../out/reentry_saturating
