patchboard: mated ascent, pitch plane, TVC + elevon blending, interface loads (annotated for the scaling program)
description: |
  Seed 000 §3 (Eq. 3-1, Fig. 3.2-1, §3.3, Fig. 3.3-1) on the stand-in vehicle of runtapes/ascent/.
  Written by hand: automatic patching patches what the equations use, and the interface loads
  (F_z1, M_y1, R_1z … R_r) are read-outs that no equation uses.  Every time-varying
  coefficient is a multiplying DAC written at every interrupt; every function of time (wind,
  trim gimbal angle, nominal interface loads) a DAC with no input, through a pot.
  Loop: alpha = theta + w/V + aw; TVC dg = -(a0 theta + a1 q); elevon command ke·dg through the
  elevon lag tau_e; drift z, normal velocity w, pitch theta, q.  Loads: the orbiter's interface
  force F_z1 and moment M_y1 from the simulated accelerations, distributed to the attachment
  points by the rows of the [A] matrix (pots), the aft resultant R_r = sqrt((R2z + R3z)^2)
  (R4y = 0 in the pitch plane) by a multiplier and a square root.
components:
  # ---- wind and angle of attack
  - {id: awd, type: dac, represents: "aw", scale: 0.25}                  # wind angle of attack aw(t), rad
  - {id: kaw, type: pot, setting: 0.5, input: awd}
  - {id: invv, type: dac, input: wi, realises: "invV"}                  # 1/V(t)
  - {id: kath, type: pot, setting: 0.5, input: th}
  - {id: nal, type: summer, inputs: [kath, {from: invv, gain: 10}, {from: kaw, gain: 10}], represents: "-alpha", scale: 0.3}
  # ---- TVC: position and rate (a0, a1), trim gimbal added for the total gimbal angle
  - {id: ka0, type: pot, setting: 0.5, input: th, realises: "a0"}
  - {id: ka1, type: pot, setting: 0.5, input: qi, realises: "a1"}
  - {id: dg, type: summer, inputs: [{from: ka0, gain: 10}, ka1], represents: "dg"}
  - {id: dg0d, type: dac, represents: "dg0"}                              # trim gimbal angle dg0(t)
  - {id: kdg0, type: pot, setting: 0.5, input: dg0d}
  - {id: kdgt, type: pot, setting: 0.5, input: dg}
  - {id: dgt, type: summer, inputs: [kdg0, kdgt], represents: "-dgT", scale: 0.2}
  # ---- elevon: blending ratio ke(t) (DAC) on the TVC signal, elevon lag tau_e
  - {id: ked, type: dac, input: dg, realises: "ke"}
  - {id: dec, type: summer, inputs: [ked], represents: "-ke*dg", scale: 0.32}
  - {id: kdec, type: pot, setting: 0.5, input: dec}
  - {id: kdee, type: pot, setting: 0.5, input: dei}
  - {id: dei, type: integrator, inputs: [{from: kdec, gain: 10}, {from: kdee, gain: 10}], represents: "de"}
  # ---- translation: w' = -kth theta - ka alpha + kxc dg - kxe de
  - {id: kthd, type: dac, input: th, realises: "kth"}
  - {id: kad, type: dac, input: nal, realises: "ka"}
  - {id: kxcd, type: dac, input: dg, realises: "kxc"}
  - {id: kxed, type: dac, input: dei, realises: "kxe"}
  - {id: nwd, type: summer, inputs: [kthd, {from: kad, gain: 10}, kxcd, kxed], represents: "-wdot"}
  - {id: kwd, type: pot, setting: 0.5, input: nwd}
  - {id: wi, type: integrator, inputs: [kwd], represents: "w"}
  - {id: kw, type: pot, setting: 0.5, input: wi}
  - {id: nzi, type: integrator, inputs: [kw], represents: "-z"}
  # ---- rotation: q' = kma alpha + kmc dg + kme de
  - {id: kmad, type: dac, input: nal, realises: "kma"}
  - {id: kmcd, type: dac, input: dg, realises: "kmc"}
  - {id: kmed, type: dac, input: dei, realises: "kme"}
  - {id: nqd, type: summer, inputs: [{from: kmad, gain: 10}, kmcd, kmed], represents: "-qdot", scale: 0.1}
  - {id: kqd, type: pot, setting: 0.5, input: nqd}
  - {id: qi, type: integrator, inputs: [{from: kqd, gain: 10}], represents: "q"}
  - {id: nq, type: inverter, inputs: [qi]}
  - {id: kq, type: pot, setting: 0.5, input: nq}
  - {id: th, type: integrator, inputs: [kq], represents: "theta"}
  # ---- orbiter interface force F_z1 and moment M_y1 (seed §3.3), nominal + perturbed
  - {id: fz1n, type: dac, represents: "FZ1n"}
  - {id: kfz1n, type: pot, setting: 0.5, input: fz1n}
  - {id: pwd, type: inverter, inputs: [nwd]}
  - {id: pqd, type: inverter, inputs: [nqd]}
  - {id: kfwd, type: pot, setting: 0.5, input: pwd, realises: "mo"}
  - {id: lood, type: dac, input: nqd, realises: "molo"}
  - {id: naod, type: dac, input: nal, realises: "Nao"}
  - {id: ned, type: dac, input: dei, realises: "Ne"}
  - {id: fz1, type: summer, inputs: [kfz1n, kfwd, lood, {from: naod, gain: 10}, {from: ned, gain: 10}], represents: "-FZ1"}
  - {id: my1n, type: dac, represents: "MY1n"}
  - {id: kmy1n, type: pot, setting: 0.5, input: my1n}
  - {id: kmqd, type: pot, setting: 0.5, input: pqd, realises: "Io"}
  - {id: naxd, type: dac, input: nal, realises: "Naoxc"}
  - {id: nexd, type: dac, input: dei, realises: "Nexe"}
  - {id: my1, type: summer, inputs: [kmy1n, {from: kmqd, gain: 10}, {from: naxd, gain: 10}, {from: nexd, gain: 10}], represents: "-MY1"}
  - {id: fx1, type: dac, represents: "FX1"}                               # nominal axial interface force
  - {id: pmy1, type: inverter, inputs: [my1]}
  - {id: kfx1, type: pot, setting: 0.5, input: fx1}
  - {id: nfx1, type: summer, inputs: [kfx1], represents: "-FX1"}
  # ---- distribution to the attachment points: rows of [A] (seed Fig. 3.3-1)
  - {id: a1zf, type: pot, setting: 0.5, input: fz1}
  - {id: a1zm, type: pot, setting: 0.5, input: pmy1}
  - {id: a1zx, type: pot, setting: 0.5, input: nfx1}
  - {id: r1z, type: summer, inputs: [{from: a1zf, gain: 10}, a1zm, a1zx], represents: "R1z"}
  - {id: a2zf, type: pot, setting: 0.5, input: fz1}
  - {id: a2zm, type: pot, setting: 0.5, input: my1}
  - {id: a2zx, type: pot, setting: 0.5, input: fx1}
  - {id: r2z, type: summer, inputs: [{from: a2zf, gain: 10}, a2zm, a2zx], represents: "R2z"}
  - {id: a3zf, type: pot, setting: 0.5, input: fz1}
  - {id: a3zm, type: pot, setting: 0.5, input: my1}
  - {id: a3zx, type: pot, setting: 0.5, input: fx1}
  - {id: r3z, type: summer, inputs: [{from: a3zf, gain: 10}, a3zm, a3zx], represents: "R3z"}
  # ---- aft resultant R_r = sqrt(R4y^2 + (R2z + R3z)^2), R4y = 0 in the pitch plane.  R2z + R3z is
  # the sum of rows R2z and R3z of [A] (in the pitch plane M_x1 = 0 and R2z, R3z are the same
  # voltage, so the sum is taken from F_z1, M_y1, F_x1 rather than from the two summers)
  - {id: aafz, type: pot, setting: 0.5, input: fz1}
  - {id: aamy, type: pot, setting: 0.5, input: my1}
  - {id: aafx, type: pot, setting: 0.5, input: fx1}
  - {id: raft, type: summer, inputs: [aafz, aamy, aafx], represents: "R2z + R3z", scale: 2500000.0}
  - {id: rsq, type: multiplier, x: raft, y: raft}
  - {id: rr, type: sqrt, input: rsq, represents: "Rr", scale: 2500000.0}
