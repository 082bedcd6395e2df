"""msbus.py - the multisteer bus frames a vehicle sends, encoded in Python from
docs/can.md alone (sections 1 and 2), as an integrator would write them: not
generated from, and sharing no code with, the C codec (core/can/ms_proto.c).

    crc = e2e_crc(data_id, payload8)         CRC-8 SAE J1850 over data ID (low, high) + bytes 1..7
    demand_frame(counter, value, kind=0, mapping=1, seq=0)  -> (0x100, bytes(8))
    speed_frame(counter, speed_mps, valid=True, seq=0)      -> (0x101, bytes(8))

Values are exact: the demand is a fraction of full lock (kind 0) or the angle
of axle 1's inner wheel in rad (kind 1), sent as round(value * 2^29); the
speed is round(speed * 2^16) m/s.  Python 3 standard library only.
"""

ID_DEMAND = 0x100
ID_SPEED = 0x101
DATA_ID = {ID_DEMAND: 0x0A01, ID_SPEED: 0x0A02, 0x300: 0x0A20}
for _axle in range(6):
    DATA_ID[0x200 + _axle] = 0x0A10 + _axle

Q29 = 1 << 29
Q16 = 1 << 16
HALF_PI_Q29 = 843314856   # pi/2 in Q2.29, rounded down (the bus range)


def crc8_j1850(data, crc=0xFF):
    """CRC-8 SAE J1850: poly 0x1D, init 0xFF, xor-out 0xFF (the xor-out is applied by the caller's last step)."""
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def crc8_j1850_check(data):
    """The catalogue form (init 0xFF, xor-out 0xFF): "123456789" -> 0x4B."""
    return crc8_j1850(data) ^ 0xFF


def e2e_crc(data_id, payload):
    """E2E CRC of an 8-byte frame: over the data ID low byte, high byte, then bytes 1..7."""
    return crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]) + bytes(payload[1:])) ^ 0xFF


def _round_half_away(x):
    """round(x), ties away from zero, for a Fraction or int (the codec's rounding)."""
    from fractions import Fraction
    x = Fraction(x)
    n = abs(x.numerator) * 2 + x.denominator
    q = n // (2 * x.denominator)
    return q if x >= 0 else -q


def _protect(can_id, payload, counter):
    payload[1] = (payload[1] & 0xF0) | (counter & 0x0F)
    payload[0] = e2e_crc(DATA_ID[can_id], payload)
    return can_id, bytes(payload)


def demand_frame(counter, value, kind=0, mapping=1, seq=0):
    """MS_DriverDemand: byte 1 bit 4 DemandKind, bit 5 Mapping; bytes 2-5 the demand
    (signed 32-bit little-endian, 2^-29 per bit); bytes 6-7 DemandSeq."""
    raw = _round_half_away(value * Q29) if not isinstance(value, int) else value * Q29
    if kind == 0 and not -Q29 <= raw <= Q29:
        raise ValueError("fraction %s outside [-1, 1]" % value)
    if kind == 1 and not -HALF_PI_Q29 <= raw <= HALF_PI_Q29:
        raise ValueError("angle %s rad outside [-pi/2, pi/2]" % value)
    p = bytearray(8)
    p[1] = (kind & 1) << 4 | (mapping & 1) << 5
    p[2:6] = (raw & 0xFFFFFFFF).to_bytes(4, "little")
    p[6:8] = (seq & 0xFFFF).to_bytes(2, "little")
    return _protect(ID_DEMAND, p, counter)


def speed_frame(counter, speed_mps, valid=True, seq=0):
    """MS_VehicleSpeed: byte 1 bit 4 SpeedValid; bytes 2-5 the speed (signed 32-bit
    little-endian, 2^-16 m/s per bit, [-100, 100]); bytes 6-7 SpeedSeq."""
    raw = _round_half_away(speed_mps * Q16) if not isinstance(speed_mps, int) else speed_mps * Q16
    p = bytearray(8)
    p[1] = (1 if valid else 0) << 4
    p[2:6] = (raw & 0xFFFFFFFF).to_bytes(4, "little")
    p[6:8] = (seq & 0xFFFF).to_bytes(2, "little")
    return _protect(ID_SPEED, p, counter)


def check_e2e(can_id, data):
    """True when a received protected frame's CRC is right."""
    return len(data) == 8 and can_id in DATA_ID and data[0] == e2e_crc(DATA_ID[can_id], data)


def cansend_text(can_id, data):
    """The frame in cansend / candump notation, e.g. 100#0620000000080000."""
    return "%03X#%s" % (can_id, bytes(data).hex().upper())
