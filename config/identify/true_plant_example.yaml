# A simulated truth that differs from config/yoke.yaml (issue 19's example): the plant the sim backend simulates
# with `true_plant:=FILE` / `yoke_identify --true-plant FILE`; the controller, the monitor and the analysis keep
# the configured plant. Any subset of the keys.
plant:
  k: 650.0               # [N.m/rad]
  f: 3.1                 # [N.m.s/rad]
  Jm: 0.19               # [kg.m^2]
  Jy: 0.036              # [kg.m^2]
  coulomb_friction: 0.15 # motor side [N.m]
  torque_offset: 0.05    # torque sensor [N.m]
  motor_kt: 0.104        # the drive's true torque constant, motor side [N.m/A]
