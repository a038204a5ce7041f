# test/ros/config_loading.test: torque_limit twice. rosparam load (PyYAML) silently keeps the last one; the nodes
# parse this file themselves and refuse it.
plant: {k: 800, f: 2.5, Jm: 0.16, Jy: 0.03, gear_ratio: 100}
rate_hz: 1000
motor_kt: 0.1
torque_limit: 10.0
torque_limit: 20.0
