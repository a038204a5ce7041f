# Structured 2nd-order inner controller synthesized by active_yoke synthesizeFelt() on the paper's
# trade-off: felt error max |felt/ref - 1| over [0.1, 20] rad/s at Ja felt 0.1 minimized (0.121464, start 0.219557) subject to margin 0.53 at Ja0 1 and 0.1 and stability at Ja 0.0405 for the pilot envelope;
# sampled loop, yoke compensation on, seed 1, 4 random starts + start controller pd.
# gamma = 1779.11 at inf rad/s (PD start: 0); loop spectral abscissa -14.5969 1/s; sampled loop spectral radius 0.985508 (stable)
# weights: wn 35 rad/s, zeta 0.7, eps 0.035 rad/s, w2_corner 900 rad/s, w2_gain 0.002 rad/N.m, w2_high 90000 rad/s; rate 1000 Hz, delay 1 samples, seed 1, starts 4
type: state_space
name: hinf
description: "Structured 2nd-order inner controller synthesized by active_yoke synthesizeFelt() on the paper's\ntrade-off: felt error max |felt/ref - 1| over [0.1, 20] rad/s at Ja felt 0.1 minimized (0.121464, start 0.219557) subject to margin 0.53 at Ja0 1 and 0.1 and stability at Ja 0.0405 for the pilot envelope;\nsampled loop, yoke compensation on, seed 1, 4 random starts + start controller pd."
state_space:
    domain: continuous
    # inputs (theta_ref - theta_y [rad], theta_m [rad], C_mes [N.m]); output C_m [N.m]
    A: [[-465.00116925165008, 1], [-52801.690224573977, 0]]
    B: [[4176.3505532210111, 1740699.5521240141, 2720.804970814374], [8140048.6867553489, 253448113.0779551, 17070.536052837258]]
    C: [[1, 0]]
    D: [[88.955373283411006, -4800, 0.52326149338537697]]
