#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (src/*/fuzz/corpus/), from
which libFuzzer and the CI smoke runs (tools/fuzz/smoke_main.cpp) mutate.
Run from the repository root after changing a seed: python3 tools/fuzz/make_corpus.py"""
import glob
import json
import os
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def x25(data, crc=0xFFFF):
    for b in data:
        t = b ^ (crc & 0xFF)
        t = (t ^ (t << 4)) & 0xFF
        crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xFFFF
    return crc


def frame(msgid, extra, payload, sysid=1, compid=1, seq=0):
    """a MAVLink 2 frame (payload truncated of trailing zeros, first byte kept)"""
    p = bytes(payload).rstrip(b"\0") or bytes(payload[:1])
    head = bytes([0xFD, len(p), 0, 0, seq, sysid, compid, msgid & 0xFF, (msgid >> 8) & 0xFF, msgid >> 16])
    crc = x25(head[1:] + p)
    crc = x25(bytes([extra]), crc)
    return head + p + struct.pack("<H", crc)


def write(target, name, data):
    d = os.path.join(ROOT, target, "fuzz", "corpus")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


heartbeat = frame(0, 50, struct.pack("<IBBBBB", 0, 2, 12, 0, 3, 3), 255, 190)
# COMMAND_LONG: params 1..7, command, target system, target component, confirmation
arm = frame(76, 152, struct.pack("<7fHBBB", 1, 0, 0, 0, 0, 0, 0, 400, 1, 1, 0), 255, 190, 1)
# HIL_ACTUATOR_CONTROLS: time_usec, flags, controls[16], mode, ...
hil = frame(93, 47, struct.pack("<QQ16fB", 4000, 1, *([0.6] * 4 + [0.0] * 12), 128), 1, 1, 2)

# mavlink: a stream of frames (first byte: chunking and signing choice)
write("src/mavlink", "frames", b"\x10" + heartbeat + arm + hil)
write("src/mavlink", "frames_signed_path", b"\x11" + heartbeat * 3)

# router: records [link | op << 2][len][bytes]: a GCS heartbeat, the vehicles' heartbeats, a command to vehicle 2
def rec(link, data):
    return bytes([link, len(data)]) + data


hb2 = frame(0, 50, struct.pack("<IBBBBB", 0, 2, 12, 0, 3, 3), 2, 1)
hb3 = frame(0, 50, struct.pack("<IBBBBB", 0, 2, 12, 0, 3, 3), 3, 1)
cmd2 = frame(76, 152, struct.pack("<7fHBBB", 1, 0, 0, 0, 0, 0, 0, 400, 2, 1, 0), 255, 190, 1)
write("src/router", "heartbeats_and_a_command",
      rec(0, heartbeat) + rec(1, hb2) + rec(2, hb3) + rec(0, cmd2) + rec(3, hb2) + bytes([0xFD, 0]) + rec(0, cmd2))

# runtime: scenarios (those without a world), faults, servo packets, PX4 link bytes
for path in sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.yaml"))):
    text = open(path, "rb").read()
    if b"world" not in text:
        write("src/runtime", "scenario_" + os.path.basename(path), b"S" + text)
for i, fault in enumerate([
        {"fault": "gps_jump", "offset_m": [0, 15, 0], "for": 10},
        {"fault": "thrust_loss", "motor": 2, "scale": 0.6, "at": 30},
        {"fault": "imu_bias", "gyro_deg_s": [0, 0, 3], "accel_m_s2": [0.2, 0, 0]},
        {"fault": "wind_gust", "wind_m_s": [0, 8, 0], "for": 3}]):
    write("src/runtime", "fault_%d.json" % i, b"F" + json.dumps(fault).encode())
servo = struct.pack("<HHI16H", 18458, 400, 1, *([1500] * 4 + [0] * 12))
servo2 = struct.pack("<HHI16H", 18458, 400, 2, *([1600] * 4 + [0] * 12))
write("src/runtime", "servo_packets", b"A" + servo + servo2 + servo2)
write("src/runtime", "px4_link", b"H" + hil + heartbeat + hil)

# autopilot: a parameter file, and records [len][msgid][flags][payload]
write("src/autopilot", "params", b"P# hilsim-autopilot parameters\nMC_ROLL_P 6.5\nMIS_TAKEOFF_ALT 10\nCOM_ARM_WO_GPS 0\n")


def record(msgid, payload, flags=0x12):
    return bytes([len(payload), msgid, flags]) + payload


arm_payload = struct.pack("<7fHBBB", 1, 0, 0, 0, 0, 0, 0, 400, 1, 1, 0)
takeoff = struct.pack("<7fHBBB", 0, 0, 0, float("nan"), float("nan"), float("nan"), 10, 22, 1, 1, 0)
count = struct.pack("<HBBB", 2, 1, 1, 0)  # MISSION_COUNT: count, target, type
item = struct.pack("<4fiifHHBBBBBB", 0, 1, 0, float("nan"), 473977420, 85455940, 10, 0, 16, 1, 1, 6, 0, 1, 0)
param_set = struct.pack("<f2B16sB", 4.5, 1, 1, b"MC_ROLL_P", 9)
write("src/autopilot", "arm_takeoff", b"M" + record(76, arm_payload) + record(76, takeoff) + record(0, bytes(9)))
write("src/autopilot", "mission_upload", b"M" + record(44, count) + record(73, item) + record(73, item, 0x32))
write("src/autopilot", "param_set", b"M" + record(21, bytes([1, 1])) + record(23, param_set))

# web control API: first byte picks the target (0 sim, 1 fault, 2 drive)
for i, (target, body) in enumerate([
        (0, {"action": "pause"}), (0, {"action": "step", "seconds": 0.5}), (0, {"action": "speed", "value": 4}),
        (1, {"vehicle": 0, "fault": "gps_loss"}), (1, {"vehicle": "alpha", "fault": "motor_failure", "motor": 2}),
        (1, {"vehicle": 0, "fault": "baro_drift", "rate_m_s": 0.5, "for": 5}), (1, {"vehicle": 0, "fault": "clear"}),
        (2, {"object": "cart", "v_north": 1, "v_east": 0, "v_up": 0, "yaw_rate_deg_s": 10})]):
    write("src/web", "request_%d" % i, bytes([target]) + json.dumps(body).encode())

# camera UDP frames: a chunk header from the protocol is the camera tests' to give; random datagrams suffice
write("src/camera_client", "datagrams", bytes(range(256)) + b"\xff\x00\xff" + bytes(64))
