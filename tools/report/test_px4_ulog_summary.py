"""Tests for scripts/px4_ulog_summary.py on a ULog written here: known
topics in, known hover thrust, innovations, test ratios and home moves out."""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts', 'px4_ulog_summary.py')


def write_file(path, data):
    with open(path, 'wb') as f:
        f.write(data)


class ULogWriter:
    """the parts of PX4's ULog format the summary reads: formats (F),
    subscriptions (A) and data (D), after the 16-byte header"""

    def __init__(self):
        self.out = bytearray(b'ULog\x01\x12\x35' + b'\x01' + struct.pack('<Q', 0))
        self.ids = {}

    def message(self, kind, body):
        self.out += struct.pack('<HB', len(body), ord(kind)) + body

    def format(self, name, fields):
        self.message('F', f'{name}:{fields}'.encode())

    def subscribe(self, name, layout):
        msg_id = len(self.ids)
        self.ids[name] = (msg_id, struct.Struct('<' + layout))
        self.message('A', struct.pack('<BH', 0, msg_id) + name.encode())

    def data(self, name, *values):
        msg_id, layout = self.ids[name]
        self.message('D', struct.pack('<H', msg_id) + layout.pack(*values))


def flight_log(path):
    w = ULogWriter()
    w.format('vehicle_local_position', 'uint64_t timestamp;float z;')
    w.format('estimator_status', 'uint64_t timestamp;float vel_test_ratio;float pos_test_ratio;float hgt_test_ratio;')
    w.format('estimator_innovations', 'uint64_t timestamp;float[2] gps_hpos;float gps_vpos;float gps_vvel;float baro_vpos;')
    w.format('hover_thrust_estimate', 'uint64_t timestamp;float hover_thrust;')
    w.format('home_position', 'uint64_t timestamp;double lat;double lon;float alt;')
    w.format('unused_topic', 'uint64_t timestamp;uint8_t[3] x;')
    w.format('vehicle_status', 'uint64_t timestamp;uint8_t arming_state;')
    w.subscribe('vehicle_local_position', 'Qf')
    w.subscribe('estimator_status', 'Qfff')
    w.subscribe('estimator_innovations', 'Qfffff')
    w.subscribe('hover_thrust_estimate', 'Qf')
    w.subscribe('home_position', 'Qddf')
    w.subscribe('unused_topic', 'Q3B')
    w.subscribe('vehicle_status', 'QB')
    w.data('home_position', 1_000_000, 47.39, 8.54, 488.0)
    # 10 s on the ground, then a climb past 0.5 m at t = 11 s and a hover at 2.5 m
    for k in range(0, 1300):
        t = k * 100_000
        z = 0.0 if t < 10_000_000 else -min(2.5, (t - 10_000_000) / 2e6)
        if k < 3:
            z = -7.0  # a starting estimator's first outputs: before arming, not a climb
        w.data('vehicle_status', t, 2 if t >= 9_000_000 else 1)
        w.data('vehicle_local_position', t, z)
        w.data('unused_topic', t, 1, 2, 3)
        # innovations: +-0.2 m alternating (RMS 0.2) in the window, huge before it
        big = t < 26_000_000
        s = 1.0 if k % 2 else -1.0
        w.data('estimator_innovations', t, 5.0 if big else 0.1 * s, 0.0, 5.0 if big else 0.2 * s, 0.05, 0.3 * s)
        w.data('estimator_status', t, 0.1, 0.2, 0.05 if not big else 3.0)
        w.data('hover_thrust_estimate', t, 0.9 if big else 0.52)
    w.data('home_position', 12_000_000, 47.39, 8.54, 488.1)  # set again at takeoff detection
    write_file(path, bytes(w.out))


class SummaryTest(unittest.TestCase):
    def run_summary(self, *args):
        return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)

    def test_the_window_opens_after_the_climb_and_its_figures_are_the_logs(self):
        with tempfile.TemporaryDirectory() as d:
            log = os.path.join(d, 'f.ulg')
            flight_log(log)
            r = self.run_summary(log, '--from-takeoff', '15', '--window', '90')
            self.assertEqual(r.returncode, 0, r.stderr)
            s = json.loads(r.stdout)
            # z first below -0.5 m at t = 11.1 s (the climb is 0.5 m per second from 10 s)
            self.assertAlmostEqual(s['window_s'][0], 26.1, places=1)
            self.assertAlmostEqual(s['window_s'][1], 116.1, places=1)
            self.assertAlmostEqual(s['hover_thrust'], 0.52, places=4)
            inn = s['innovations']
            self.assertAlmostEqual(inn['gps_hpos_n_m']['rms'], 0.1, places=3)
            self.assertAlmostEqual(inn['gps_hpos_e_m']['rms'], 0.0, places=3)
            self.assertAlmostEqual(inn['gps_vpos_m']['rms'], 0.2, places=3)
            self.assertAlmostEqual(inn['gps_vvel_m_s']['rms'], 0.05, places=3)
            self.assertAlmostEqual(inn['baro_vpos_m']['rms'], 0.3, places=3)
            self.assertAlmostEqual(s['test_ratio_median']['hgt_test_ratio'], 0.05, places=4)
            self.assertAlmostEqual(s['test_ratio_median']['pos_test_ratio'], 0.2, places=4)
            # the first home (t = 1 s) was before the flight; the second, at takeoff detection, in it
            self.assertEqual(len(s['home_moves_in_flight']), 1)
            self.assertTrue(math.isclose(s['home_moves_in_flight'][0]['alt_m'], 488.1, abs_tol=1e-3))

    def test_a_log_that_never_climbs_or_is_not_a_ulog_is_refused_by_name(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, 'x.ulg')
            write_file(bad, b'not a log')
            r = self.run_summary(bad)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn('x.ulg: not a ULog file', r.stderr)
            w = ULogWriter()
            w.format('vehicle_local_position', 'uint64_t timestamp;float z;')
            w.format('vehicle_status', 'uint64_t timestamp;uint8_t arming_state;')
            w.subscribe('vehicle_local_position', 'Qf')
            w.subscribe('vehicle_status', 'QB')
            for k in range(10):
                w.data('vehicle_local_position', k * 100_000, 0.0)
                w.data('vehicle_status', k * 100_000, 2)
            ground = os.path.join(d, 'ground.ulg')
            write_file(ground, bytes(w.out))
            r = self.run_summary(ground)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn('never climbed past 0.5 m', r.stderr)


if __name__ == '__main__':
    unittest.main()
