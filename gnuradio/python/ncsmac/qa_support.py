"""Helpers of the QA tests, written from the byte tables of docs/app-protocol.md and
docs/wire-format.md (independent of the C++ codecs the blocks use)."""

import struct
import time

import pmt

APP_HEADER = struct.Struct("<4sBBHIqqH")  # magic, version, type, loop, sequence, step, sent, n
SAMPLE, UPDATE = 1, 3


def app_message(kind, loop, sequence, step, values, sent_ns=0):
    return APP_HEADER.pack(b"NCAP", 1, kind, loop, sequence, step, sent_ns, len(values)) + \
        struct.pack("<%dd" % len(values), *values)


def parse_app_message(data):
    magic, version, kind, loop, sequence, step, sent_ns, n = APP_HEADER.unpack_from(data)
    assert magic == b"NCAP" and version == 1, data
    assert len(data) == APP_HEADER.size + 8 * n, data
    values = struct.unpack_from("<%dd" % n, data, APP_HEADER.size)
    return {"type": kind, "loop": loop, "sequence": sequence, "step": step, "values": values}


def crc16_kermit(data):
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return crc


def wire_frame(kind, sequence, source, destination, payload):
    head = struct.pack("<BBHHHH", 1, kind, sequence, source, destination, len(payload))
    body = head + payload
    return body + struct.pack("<H", crc16_kermit(body))


def poll_frame(loop, sequence=0):
    return wire_frame(2, sequence, 0, loop, struct.pack("<H", loop))


def frame_type(data):
    return data[1]


def pdu(data, meta=None):
    return pmt.cons(meta if meta is not None else pmt.make_dict(),
                    pmt.init_u8vector(len(data), list(data)))


def pdu_data(message):
    return bytes(pmt.u8vector_elements(pmt.cdr(message)))


def stats(block):
    return pmt.to_python(block.stats())


def wait_until(condition, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.005)
    return condition()


def beacon_frame(frame_length_slots, slot_us, slot_index, schedule, sequence=0):
    payload = struct.pack("<HIQH", frame_length_slots, slot_us, slot_index, len(schedule)) + \
        struct.pack("<%dH" % len(schedule), *schedule)
    return wire_frame(1, sequence, 0, 0xFFFF, payload)


def data_frame(loop, update_sequence, step, state, sequence=0):
    payload = struct.pack("<HIqB", loop, update_sequence, step, len(state)) + \
        struct.pack("<%dd" % len(state), *state)
    return wire_frame(3, sequence, loop, 0, payload)


def ack_frame(loop, update_sequence, step, sequence=0):
    return wire_frame(4, sequence, 0, loop, struct.pack("<HIq", loop, update_sequence, step))


def every_frame_type():
    """One frame of each type and size class of docs/wire-format.md, by name (the 1024-slot
    beacon is the longest frame the format allows: 2076 bytes)."""
    return {
        "beacon_rr_20_slots": beacon_frame(20, 10_000, 40, [1 + k % 4 for k in range(20)]),
        "beacon_no_schedule": beacon_frame(20, 10_000, 60, []),
        "beacon_1024_slots": beacon_frame(1024, 10_000, 2048, [1 + k % 15 for k in range(1024)]),
        "poll": poll_frame(3, 0xBEEF),
        "data_scalar": data_frame(2, 7, 123, [0.5]),
        "data_pendulum": data_frame(4, 9, -5, [1.0, -2.0, 3.5e-3, float("nan")]),
        "data_16_states": data_frame(1, 2**32 - 1, 2**40, [k / 3 for k in range(16)]),
        "ack": ack_frame(4, 9, -5, 0x1234),
    }
