# Structured H-infinity inner controller (paper sec. 4) synthesized by active_yoke synthesize()
# from config/synth_weights.yaml, seed 1, 8 random starts + PD start; gamma = 1.11878 (paper: 1.09).
# gamma = 1.11878 at 91693.1 rad/s (PD start: 3000); loop spectral abscissa -23.5709 1/s; sampled loop spectral radius 0.976707 (stable)
# weights: wn 35 rad/s, zeta 0.7, eps 0.035 rad/s, w2_corner 900 rad/s, w2_gain 0.002 rad/N.m, w2_high 90000 rad/s; rate 1000 Hz, delay 1 samples, seed 1, starts 8
type: state_space
name: hinf_mixsens
description: "Structured H-infinity inner controller (paper sec. 4) synthesized by active_yoke synthesize()\nfrom config/synth_weights.yaml, seed 1, 8 random starts + PD start; gamma = 1.11878 (paper: 1.09)."
state_space:
    domain: continuous
    # inputs (theta_ref - theta_y [rad], theta_m [rad], C_mes [N.m]); output C_m [N.m]
    A: [[-1767.0280817375597, 1], [-933885.38453792268, 0]]
    B: [[4471.5139385336633, -4641105.6070965845, 174.08177410210192], [197923801.97401386, 2239682852.8804889, 1445504.7919676399]]
    C: [[1, 0]]
    D: [[0.02448696355603552, -2398.5741813426407, -0.55526099677892815]]
