# The 6-axis verification arm's drive bus in ros2_canopen's bus.yml form (water_tank and its
# variants): `bench run water_tank --driver can --bus scenarios/bus/arm.yml`.
# Devices are named after the robot's axes, so they map by name; dcf paths are relative to this file.
options:
  dcf_path: "@BUS_CONFIG_PATH@"

master:
  node_id: 127
  driver: "ros2_canopen::MasterDriver"
  package: "canopen_master_driver"
  sync_period: 4000            # us: the scenarios' bench.control_period

defaults:
  dcf: "../../drivers/can/files/cia402_csp_drive.eds"
  driver: "ros2_canopen::Cia402Driver"
  package: "canopen_402_driver"
  period: 4                    # ms
  position_mode: 8             # cyclic synchronous position
  scale_pos_to_dev: 166886.05360752725   # counts per rad: 2^20 counts per revolution
  scale_pos_from_dev: 5.992112452678286e-06
  sdo:
    - {index: 0x605E, sub_index: 0, value: 2}   # fault reaction: slow down on the quick stop ramp
  rpdo:                        # master -> drive
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6040, sub_index: 0}   # controlword
        - {index: 0x6060, sub_index: 0}   # modes of operation
    2:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x607A, sub_index: 0}   # target position
    3:
      enabled: false
    4:
      enabled: false
  tpdo:                        # drive -> master, on every SYNC
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6041, sub_index: 0}   # statusword
        - {index: 0x6061, sub_index: 0}   # modes of operation display
    2:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6064, sub_index: 0}   # position actual value
        - {index: 0x606C, sub_index: 0}   # velocity actual value
    3:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x60F4, sub_index: 0}   # following error actual value
    4:
      enabled: false

nodes:
  shoulder_pan_joint:
    node_id: 1
  shoulder_lift_joint:
    node_id: 2
  elbow_joint:
    node_id: 3
  wrist_1_joint:
    node_id: 4
  wrist_2_joint:
    node_id: 5
  wrist_3_joint:
    node_id: 6
