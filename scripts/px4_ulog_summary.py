#!/usr/bin/env python3
"""What PX4's own flight log says of a simulator: the hover thrust its
estimator learned, the estimator's innovations and test ratios, and the home
moves, over a window of the flight. For docs/fidelity.md, side by side across
simulators (the ULog format is PX4's documented log format; read here with
the standard library and numpy only).

usage: px4_ulog_summary.py LOG.ulg [--from-takeoff S] [--window S]
  --from-takeoff: the window opens S seconds after the vehicle first climbs
                  past 0.5 m (default 15); --window: its length (default 90)
Prints one JSON line.
"""
import argparse
import json
import struct
import sys

import numpy as np

SCALARS = {'int8_t': 'b', 'uint8_t': 'B', 'int16_t': 'h', 'uint16_t': 'H', 'int32_t': 'i', 'uint32_t': 'I',
           'int64_t': 'q', 'uint64_t': 'Q', 'float': 'f', 'double': 'd', 'bool': '?', 'char': 'c'}


def read_ulog(path, topics):
    """{topic: [record dict]} for instance 0 of each wanted topic"""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:7] != b'ULog\x01\x12\x35':
        sys.exit(f'{path}: not a ULog file')
    formats, subs, out = {}, {}, {t: [] for t in topics}

    def flat(fmt):
        fields = []
        for type_, name in formats[fmt]:
            count = 1
            if '[' in type_:
                type_, n = type_.split('[')
                count = int(n[:-1])
            if type_ in SCALARS:
                fields.append((name, type_, count))
            else:  # a nested message: its fields, once per element
                for k in range(count):
                    prefix = f'{name}[{k}]' if count > 1 else name
                    fields += [(f'{prefix}.{n}', t, c) for n, t, c in flat(type_)]
        return fields

    pos = 16
    while pos + 3 <= len(data):
        size, kind = struct.unpack_from('<HB', data, pos)
        body = data[pos + 3:pos + 3 + size]
        pos += 3 + size
        if kind == ord('F'):
            name, fields = body.decode(errors='replace').split(':', 1)
            formats[name] = [tuple(f.split(' ')) for f in fields.split(';') if f]
        elif kind == ord('A'):
            multi, msg_id = struct.unpack_from('<BH', body)
            name = body[3:].decode(errors='replace')
            if name in topics and multi == 0:
                fields = flat(name)
                layout = '<' + ''.join(f'{c}s' if t == 'char' else (str(c) if c > 1 else '') + SCALARS[t]
                                       for _, t, c in fields)
                subs[msg_id] = (name, fields, struct.Struct(layout))
        elif kind == ord('D'):
            msg_id, = struct.unpack_from('<H', body)
            if msg_id not in subs:
                continue
            name, fields, layout = subs[msg_id]
            payload = body[2:].ljust(layout.size, b'\0')
            values, rec, i = layout.unpack_from(payload), {}, 0
            for n, t, c in fields:
                if c > 1 and t != 'char':
                    rec[n], i = values[i:i + c], i + c
                else:
                    rec[n], i = values[i], i + 1
            out[name].append(rec)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('log')
    ap.add_argument('--from-takeoff', type=float, default=15.0)
    ap.add_argument('--window', type=float, default=90.0)
    a = ap.parse_args()
    d = read_ulog(a.log, {'vehicle_local_position', 'estimator_status', 'estimator_innovations',
                          'hover_thrust_estimate', 'home_position', 'vehicle_status'})
    lp = d['vehicle_local_position']
    if not lp:
        sys.exit(f'{a.log}: no vehicle_local_position')
    t = np.array([r['timestamp'] for r in lp]) / 1e6
    z = np.array([r['z'] for r in lp])
    # the climb after the first arming (before it, a starting estimator's z means nothing)
    armed = [r['timestamp'] / 1e6 for r in d['vehicle_status'] if r['arming_state'] == 2]
    if not armed:
        sys.exit(f'{a.log}: the vehicle was never armed')
    climbed = np.nonzero((z < -0.5) & (t >= armed[0]))[0]
    if len(climbed) == 0:
        sys.exit(f'{a.log}: the vehicle never climbed past 0.5 m')
    t0 = t[climbed[0]] + a.from_takeoff
    t1 = t0 + a.window

    def window(topic):
        rs = d[topic]
        ts = np.array([r['timestamp'] for r in rs]) / 1e6
        return [r for r, tt in zip(rs, ts) if t0 <= tt <= t1]

    def stats(xs):
        xs = np.asarray(xs, dtype=float)
        xs = xs[np.isfinite(xs)]
        if len(xs) == 0:
            return None
        return {'rms': round(float(np.sqrt(np.mean(xs ** 2))), 4), 'p95_abs': round(float(np.percentile(np.abs(xs), 95)), 4)}

    hte = window('hover_thrust_estimate')
    es = window('estimator_status')
    ei = window('estimator_innovations')
    ratios = {k: round(float(np.median([r[k] for r in es])), 4) for k in ('vel_test_ratio', 'pos_test_ratio', 'hgt_test_ratio')} if es else {}
    innov = {}
    if ei:
        innov = {'gps_hpos_n_m': stats([r['gps_hpos'][0] for r in ei]), 'gps_hpos_e_m': stats([r['gps_hpos'][1] for r in ei]),
                 'gps_vpos_m': stats([r['gps_vpos'] for r in ei]), 'gps_vvel_m_s': stats([r['gps_vvel'] for r in ei]),
                 'baro_vpos_m': stats([r['baro_vpos'] for r in ei])}
    homes, last = [], None
    for r in d['home_position']:
        h = (round(r['alt'], 3), round(r['lat'], 7), round(r['lon'], 7))
        if h != last:
            homes.append({'t_s': round(r['timestamp'] / 1e6, 2), 'alt_m': h[0]})
            last = h
    moves_in_flight = [h for h in homes[1:] if h['t_s'] >= t[climbed[0]]]
    print(json.dumps({
        'log': a.log, 'window_s': [round(t0, 1), round(t1, 1)],
        'hover_thrust': round(float(np.median([r['hover_thrust'] for r in hte])), 4) if hte else None,
        'test_ratio_median': ratios, 'innovations': innov,
        'home_moves_in_flight': moves_in_flight,
    }))


if __name__ == '__main__':
    main()
