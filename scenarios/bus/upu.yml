# The 4-UPU pouring mechanism's drive bus in lely dcfgen's flat bus.yml form (one top-level key
# per device), as ros2_canopen's older configurations write it: `bench run pouring --driver can
# --bus scenarios/bus/upu.yml`. TPDO 2 sits on COB-IDs of its own (0x3A0 + leg), to show a numbered
# cob_id; dcf paths are relative to this file.
options:
  dcf_path: "@BUS_CONFIG_PATH@"

master:
  node_id: 127
  sync_period: 4000            # us: the scenario's bench.control_period

leg1_p:
  node_id: 1
  dcf: "../../drivers/can/files/cia402_csp_drive.eds"
  driver: "ros2_canopen::Cia402Driver"
  package: "canopen_402_driver"
  position_mode: 8
  scale_pos_to_dev: 104857600.0   # counts per m
  rpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6040, sub_index: 0}
        - {index: 0x607A, sub_index: 0}
    2: {enabled: false}
    3: {enabled: false}
    4: {enabled: false}
  tpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6041, sub_index: 0}
        - {index: 0x6064, sub_index: 0}
        - {index: 0x6061, sub_index: 0}
    2:
      enabled: true
      cob_id: 0x3A1
      transmission: 1
      mapping:
        - {index: 0x606C, sub_index: 0}
        - {index: 0x60F4, sub_index: 0}
    3: {enabled: false}
    4: {enabled: false}

leg2_p:
  node_id: 2
  dcf: "../../drivers/can/files/cia402_csp_drive.eds"
  driver: "ros2_canopen::Cia402Driver"
  package: "canopen_402_driver"
  position_mode: 8
  scale_pos_to_dev: 104857600.0   # counts per m
  rpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6040, sub_index: 0}
        - {index: 0x607A, sub_index: 0}
    2: {enabled: false}
    3: {enabled: false}
    4: {enabled: false}
  tpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6041, sub_index: 0}
        - {index: 0x6064, sub_index: 0}
        - {index: 0x6061, sub_index: 0}
    2:
      enabled: true
      cob_id: 0x3A2
      transmission: 1
      mapping:
        - {index: 0x606C, sub_index: 0}
        - {index: 0x60F4, sub_index: 0}
    3: {enabled: false}
    4: {enabled: false}

leg3_p:
  node_id: 3
  dcf: "../../drivers/can/files/cia402_csp_drive.eds"
  driver: "ros2_canopen::Cia402Driver"
  package: "canopen_402_driver"
  position_mode: 8
  scale_pos_to_dev: 104857600.0   # counts per m
  rpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6040, sub_index: 0}
        - {index: 0x607A, sub_index: 0}
    2: {enabled: false}
    3: {enabled: false}
    4: {enabled: false}
  tpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6041, sub_index: 0}
        - {index: 0x6064, sub_index: 0}
        - {index: 0x6061, sub_index: 0}
    2:
      enabled: true
      cob_id: 0x3A3
      transmission: 1
      mapping:
        - {index: 0x606C, sub_index: 0}
        - {index: 0x60F4, sub_index: 0}
    3: {enabled: false}
    4: {enabled: false}

leg4_r1:
  node_id: 4
  dcf: "../../drivers/can/files/cia402_csp_drive.eds"
  driver: "ros2_canopen::Cia402Driver"
  package: "canopen_402_driver"
  position_mode: 8
  scale_pos_to_dev: 166886.05360752725   # counts per rad
  rpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6040, sub_index: 0}
        - {index: 0x607A, sub_index: 0}
    2: {enabled: false}
    3: {enabled: false}
    4: {enabled: false}
  tpdo:
    1:
      enabled: true
      cob_id: "auto"
      transmission: 1
      mapping:
        - {index: 0x6041, sub_index: 0}
        - {index: 0x6064, sub_index: 0}
        - {index: 0x6061, sub_index: 0}
    2:
      enabled: true
      cob_id: 0x3A4
      transmission: 1
      mapping:
        - {index: 0x606C, sub_index: 0}
        - {index: 0x60F4, sub_index: 0}
    3: {enabled: false}
    4: {enabled: false}
