# The simulated bench of identify.launch (issue 19, docs/identification.md): a free yoke (no pilot) with the
# shipped scenarios' sensor imperfections, the same as yoke_identify's (potentiometer noise and steps, resolver
# counts, torque-sensor noise and steps). The hardware node's sim backend and the virtual CAN bench read it; the
# true plant comes from identify.launch's true_plant:=FILE (or this file's true_plant: key).
name: identify_sim_bench
description: "identify.launch: free yoke, bench-like sensor noise and quantization"
controller: ../controllers/pd.yaml   # required by the loader, unused (the identify node commands the yoke)
duration: 100.0   # [s], unused: the identify node ends the run
sensors:
  seed: 1
  theta_y:           # potentiometer
    noise_std: 2.0e-4  # [rad]
    quantum: 1.0e-4    # [rad]
  theta_m:           # motor resolver seen at the gear output (65536 counts/turn / n = 100)
    noise_std: 0.0     # [rad]
    quantum: 9.6e-7    # [rad]
  torque:            # torque sensor
    noise_std: 0.01    # [N.m]
    quantum: 0.005     # [N.m]
