# A wrong configured plant (issue 19): the true yoke is 40 % heavier than config/yoke.yaml says (0.042 against
# 0.03 kg.m^2); the rest as configured. yoke_identify's verdict must name the limit that no longer holds.
plant:
  Jy: 0.042              # [kg.m^2]
  coulomb_friction: 0.1  # motor side [N.m]
  torque_offset: 0.02    # torque sensor [N.m]
