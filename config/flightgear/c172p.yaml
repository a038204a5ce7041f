# The FlightGear link for the c172p (JSBSim flight model, KAP140 autopilot): flight.launch aircraft:=c172p.
# Read by the flightgear_bridge node through the checking loader (an unknown key or a value out of range stops the
# node naming it). docs/flightgear.md says how to fly; another aircraft: copy this file and the protocol files and
# change the autopilot's lock properties (FlightGear's generic autopilot uses /autopilot/locks/*).
flightgear:
  protocol:                        # in the package's flightgear/Protocol/, or absolute paths; the same files go
    output: active_yoke-out.xml    #   into FlightGear's $FG_ROOT/Protocol/
    input: active_yoke-in.xml
    autopilot: active_yoke-in-ap.xml   # '' = no autopilot release link (an override then only stops the back-drive)
  properties:                      # which <node> of the output file is which quantity; '' = the aircraft has none
    airspeed_kt: /velocities/airspeed-kt
    qbar_psf: /fdm/jsbsim/aero/qbar-psf        # without it q = 1/2 rho0 V_ias^2
    stall_warning: /sim/alarms/stall-warning
    ap_pitch_engaged: /autopilot/KAP140/locks/pitch-axis
    ap_roll_engaged: /autopilot/KAP140/locks/roll-axis
    elevator: /controls/flight/elevator
    aileron: /controls/flight/aileron
    elevator_trim: /controls/flight/elevator-trim
    on_ground: /gear/gear[0]/wow
    paused: /sim/freeze/master
    pitch_deg: /orientation/pitch-deg          # attitude, recorded on /flightgear/attitude
    roll_deg: /orientation/roll-deg
  network:
    listen_host: 127.0.0.1         # where FlightGear's --generic=socket,out,...,HOST,PORT,udp sends
    listen_port: 5701
    flightgear_host: 127.0.0.1     # where FlightGear's --generic=socket,in,... links listen
    elevator_port: 5702
    autopilot_port: 5703
  link:
    stale_time: 1.0                # [s] no valid datagram for this long: the link is stale, the feel fades to safe
    smoothing_time: 0.3            # [s] first-order lag on q, airspeed, the autopilot's target and the trim
    override_release_time: 0.5     # [s] the autopilot's pitch lock is sent off this long after a pilot override
    override_hold_time: 2.0        # [s] and then until FlightGear has reported it off this long (the KAP140 re-asserts it)
  axis:
    travel: 0.35                   # [rad] yoke angle at full elevator (the profile's travel to its soft stop)
    pull_sign: 1                   # +1: theta_y > 0 is a pull (nose up, negative FlightGear elevator)
  rates:
    publish: 50.0                  # [Hz] force-feel inputs published (FlightGear sends 8-20 Hz)
    send: 30.0                     # [Hz] elevator datagrams sent (match fgfs --generic=socket,in,HZ,...)
