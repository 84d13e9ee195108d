# The linear stage's drive bus (ros2_canopen bus.yml): `bench run linear_stage --driver can --bus
# scenarios/bus/stage.yml`.
master:
  node_id: 127
  sync_period: 4000            # us

nodes:
  rail:
    node_id: 1
    dcf: "../../drivers/can/files/cia402_csp_drive.eds"
    position_mode: 8
    scale_pos_to_dev: 104857600.0   # counts per m: 2^20 counts per 10 mm of feed
    rpdo:
      1:
        enabled: true
        cob_id: "auto"
        transmission: 1
        mapping:
          - {index: 0x6040, sub_index: 0}
          - {index: 0x607A, sub_index: 0}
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
        cob_id: "auto"
        transmission: 1
        mapping:
          - {index: 0x606C, sub_index: 0}
          - {index: 0x60F4, sub_index: 0}
