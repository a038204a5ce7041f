# rostest: config/bench.yaml's drive and sensor module, one bus (hub) per test yoke.
master: {node_id: 127, heartbeat_ms: 50}
yokes:
  copilot:
    can_interface: unix:/tmp/active_yoke_rt_copilot.can
    receive_deadline: 0.0006
    drive: &drive
      node_id: 1
      heartbeat_ms: 100
      heartbeat_timeout: 0.3
      master_heartbeat_consumer_ms: 500
      rated_torque: 0.32
      rated_current: 3.0
      counts_per_rev: 16384
      tpdos:
        - cob_id: 0x181
          fields:
            - {key: statusword,      type: uint16, byte_offset: 0}
            - {key: torque_actual,   type: int16,  byte_offset: 2}
            - {key: position_actual, type: int32,  byte_offset: 4}
        - cob_id: 0x281
          fields:
            - {key: velocity_actual, type: int32,  byte_offset: 0}
            - {key: current_actual,  type: int16,  byte_offset: 4}
            - {key: mode_display,    type: int8,   byte_offset: 6}
      rpdos:
        - cob_id: 0x201
          fields:
            - {key: controlword,     type: uint16, byte_offset: 0}
            - {key: target_torque,   type: int16,  byte_offset: 2}
    sensor: &sensor
      node_id: 17
      heartbeat_ms: 100
      heartbeat_timeout: 0.3
      tpdos:
        - cob_id: 0x191
          fields:
            - {key: torque_sensor, type: int16, byte_offset: 0}
            - {key: potentiometer, type: int16, byte_offset: 2}
      torque_sensor: {subindex: 1, gain: 0.00125, offset: 0.0, min: -40.0, max: 40.0}
      potentiometer: {subindex: 2, gain: 0.0000625, offset: 0.0, min: -2.0, max: 2.0}
  emcy:
    can_interface: unix:/tmp/active_yoke_rt_emcy.can
    drive: *drive
    sensor: *sensor
  hbloss:
    can_interface: unix:/tmp/active_yoke_rt_hbloss.can
    drive: *drive
    sensor: *sensor
  malformed:
    can_interface: unix:/tmp/active_yoke_rt_malformed.can
    drive: *drive
    sensor: *sensor
  sdoabort:
    can_interface: unix:/tmp/active_yoke_rt_sdoabort.can
    sdo_timeout: 0.5           # the answers before the abort must not time out on a loaded host [s]
    drive: *drive
    sensor: *sensor
  sdosilence:
    can_interface: unix:/tmp/active_yoke_rt_sdosilence.can
    drive: *drive
    sensor: *sensor
  busoff:
    can_interface: unix:/tmp/active_yoke_rt_busoff.can
    drive: *drive
    sensor: *sensor
  killed:
    can_interface: unix:/tmp/active_yoke_rt_killed.can
    drive: *drive
    sensor: *sensor
