# Three-axis phase plane of the reentry study (seed 000 Fig. 6.2-1, Eqs. 4.1-4 to 4.1-6):
# roll, pitch and yaw jets on one rigid body, roll and yaw coupled through I_xz, each axis
# with its minimum-time switching curve (single torque level, Appendix E) designed on its
# principal inertia.  5 deg attitude errors on all three axes.
#   hybridsim synth phaseplane runtapes/reentry/phaseplane_5deg.yaml
# Inertias: seed 6.2's hypothetical vehicle (I_x = 2.007e6, I_y = 1.41e7, I_z = 1.33e7,
# I_xz = 0.2e6).  Torques = thrust x lever arm and Isp: the stand-in jets of vehicle.yaml
# (roll 2000 N x 6 m, pitch and yaw 3000 N x 25 m, Isp 290 s; chosen), so propellant is in N.
kind: phase_plane_axes
title: reentry jets, 5 deg errors
inertia: {x: 2.007e6, y: 1.41e7, z: 1.33e7, xz: 2.0e5}
torques: {x: 12000.0, y: 75000.0, z: 75000.0}
arms: {x: 6.0, y: 25.0, z: 25.0}
isp: 290.0
dead_band: 0.0087          # rad, 0.5 deg on each switching function (as the one-axis example)
hysteresis: 0.0017         # rad, 0.1 deg
rate_dead_band: 0.0001     # rad/s
delay: 0.0
compensate: false
switching: parabola
initial: {x: 0.08727, y: 0.08727, z: 0.08727}     # 5 deg
run: {t_end: 60, dt: 0.01}
output:
  settings: ../../out/reentry/phaseplane_5deg.json
  plot: figures/phaseplane_5deg.png
