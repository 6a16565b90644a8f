format: tablenav-drives/1
protocol: mapped
left: {sign: -1}
mapped:
  left:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 0, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x310, offset_bits: 0, bits: 16, type: signed, scale: 0.5, period_s: 0.01}
    position: {id: 0x310, offset_bits: 16, bits: 32, type: signed, endian: big, scale: 0.1}
    fault: {id: 0x310, offset_bits: 48, bits: 8, type: unsigned}
  right:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 16, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.02,
               stale_after_s: 0.05}
    heartbeat: {id: 0x18FF0001, period_s: 0.1}
