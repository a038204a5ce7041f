# The bench's CAN side (issue 10, docs/can.md): one bus per yoke, a CiA 402 servo drive in cyclic synchronous
# torque mode and a CiA 401 analogue input module (torque sensor, potentiometer) on each.
# Loaded by active_yoke::loadBenchConfig (src/core/config/bench_config.cpp). SI units; each value names its unit.
# Unknown keys are an error. The drive's own limits 0x6072 / 0x6073, 0x6007 = quick stop and its consumer of
# the master's heartbeat 0x1016 are written at start-up from config/yoke.yaml (safety.hard_torque_clamp) and
# the values below; startup_sdo lists what a particular drive model needs on top (another drive: edit here).

master:
  node_id: 127                 # the hardware node's own node ID: its heartbeat is 0x77F [-]
  heartbeat_ms: 50             # the master's heartbeat producer period [ms]

yokes:
  pilot:
    can_interface: can0        # SocketCAN interface, or unix:<path> for a can_hub (sim_can.launch overrides it)
    bitrate: 1000000           # what `ip link set can0 type can bitrate` was given; for the bus-load estimate [bit/s]
    receive_deadline: 0.0006   # TPDOs of a SYNC are collected until this long after it; the burst takes 355 us [s]
    sdo_timeout: 0.1           # per SDO response at start-up [s]
    boot_timeout: 5.0          # wait this long for the drive's and the module's first heartbeat at start-up [s]
    drive: &drive
      node_id: 1
      heartbeat_ms: 100        # the drive's heartbeat producer 0x1017 [ms]
      heartbeat_timeout: 0.3   # the master declares the drive lost after this [s] (0: three periods)
      master_heartbeat_consumer_ms: 300   # 0x1016:1: the drive quick-stops (0x6007) 300 ms after the master's last heartbeat (six 50 ms periods: room for a loaded host) [ms]
      rated_torque: 0.32       # 0x6076 / 1000: motor rated torque, motor side [N.m] (32 N.m at the yoke with n = 100)
      rated_current: 3.0       # 0x6075 / 1000: motor rated current [A]
      counts_per_rev: 16384    # position encoder counts per motor revolution (14 bit) [counts]
      velocity_per_count: 1.0  # 0x606C unit in encoder counts per second [counts/s]
      identity:                # 0x1018 the drive must answer at start-up, else it is refused (docs/can.md "Identity"); the real drive's values from its EDS or nameplate; a key left out is not checked (with eds_file: its EDS's DefaultValue is)
        vendor_id: 0x00A1E0E0  # 0x1018:01 (the virtual drive's; a real drive's is CiA-assigned to its maker) [-]
        product_code: 0x192    # 0x1018:02 [-]
        revision: 0x00010000   # 0x1018:03 [-]
      eds_file: ""             # the drive's EDS (INI), package-relative or absolute: each start-up write and mapped object is checked against it before any frame; "" = no check (the hardware node's ~eds_file overrides it; sim_can.launch gives config/eds/virtual_cia402_drive.eds)
      tpdos:                   # transmission type 1 (every SYNC); raw values, converted by the drive scalings above
        - cob_id: 0x181
          fields:
            - {key: statusword,      type: uint16, byte_offset: 0}   # 0x6041
            - {key: torque_actual,   type: int16,  byte_offset: 2}   # 0x6077 [per mille of 0x6076]
            - {key: position_actual, type: int32,  byte_offset: 4}   # 0x6064 [counts]
        - cob_id: 0x281
          fields:
            - {key: velocity_actual, type: int32,  byte_offset: 0}   # 0x606C
            - {key: current_actual,  type: int16,  byte_offset: 4}   # 0x6078 [per mille of 0x6075]
            - {key: mode_display,    type: int8,   byte_offset: 6}   # 0x6061
      rpdos:
        - cob_id: 0x201
          fields:
            - {key: controlword,     type: uint16, byte_offset: 0}   # 0x6040
            - {key: target_torque,   type: int16,  byte_offset: 2}   # 0x6071 [per mille of 0x6076]
      startup_sdo:             # drive-model specific writes {index, subindex, size [bytes], value}, in order
        - {index: 0x1800, subindex: 2, size: 1, value: 1, what: "TPDO1 transmission type = synchronous"}
        - {index: 0x1801, subindex: 2, size: 1, value: 1, what: "TPDO2 transmission type = synchronous"}
        - {index: 0x1400, subindex: 2, size: 1, value: 1, what: "RPDO1 transmission type = synchronous"}
    sensor: &sensor            # a third-party CiA 401 module: docs/can.md "A third-party CiA 401 module" (node_id, TPDO 0x280 + id, transmission type, heartbeat)
      node_id: 17
      heartbeat_ms: 100        # the module's heartbeat producer 0x1017 [ms], written to the module at start-up
      identity:                # 0x1018 the module must answer (as the drive's; a third-party module: its vendor ID and product code)
        vendor_id: 0x00A1E0E0  # 0x1018:01 [-]
        product_code: 0x191    # 0x1018:02 [-]
      heartbeat_timeout: 0.3   # [s]
      tpdos:
        - cob_id: 0x191
          fields:
            - {key: torque_sensor,  type: int16, byte_offset: 0}     # 0x6401:1 [counts]
            - {key: potentiometer,  type: int16, byte_offset: 2}     # 0x6401:2 [counts]
      torque_sensor:           # value = gain * counts + offset, valid within [min, max]
        subindex: 1
        gain: 0.00125          # 40 N.m at 32000 counts [N.m/count]
        offset: 0.0            # [N.m]
        min: -40.0             # the sensor's rated range [N.m]
        max: 40.0
      potentiometer:
        subindex: 2
        gain: 0.0000625        # 2 rad at 32000 counts [rad/count]
        offset: 0.0            # [rad]
        min: -2.0              # the potentiometer's travel [rad]
        max: 2.0
      startup_sdo: []
  copilot:
    can_interface: can1
    bitrate: 1000000
    receive_deadline: 0.0006
    sdo_timeout: 0.1
    boot_timeout: 5.0
    drive: *drive
    sensor: *sensor
