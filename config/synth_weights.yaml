# Weights of the structured H-infinity design of the inner loop (paper sec. 4, robust.md sec. 3), read by
# loadSynthWeights(). Every key is optional (defaults = the values below); unknown keys are an error.
#   W1^-1 = (s^2 + 2 zeta wn s)/(s^2 + 2 zeta wn s + wn^2), made stable: W1 = (s^2 + 2 zeta wn s + wn^2)/((s + eps)(s + 2 zeta wn))
#   W2    = w2_gain (1 + s/w2_corner)^2 / (1 + s/w2_high)^2      (2nd-order roll-off on KS = T_{theta_ref -> C_m})
# The paper gives wn = 35 rad/s and the 900 rad/s corner; zeta, eps, w2_gain and w2_high are not printed
# there and are our choices.
wn: 35.0          # bandwidth of the sensitivity template [rad/s], > 0
zeta: 0.7         # damping of the template, sets the allowed |S| peak [-], in (0, 10]
eps: 0.035        # W1 integrator moved to s = -eps (1e-3 wn) so the weight is stable [rad/s], in (0, wn)
w2_corner: 900.0  # roll-off corner [rad/s], > 0
w2_gain: 0.002    # |W2| below the corner: |KS| <= 1/w2_gain = 500 N.m/rad allowed there [rad/N.m], > 0
w2_high: 90000.0  # far poles making W2 proper [rad/s], > w2_corner
