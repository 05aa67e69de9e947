#!/usr/bin/env python3
"""Tiles a semex run folder into a larger synthetic one, for measuring `semex view` on big maps.

Usage: tile_run.py RUN_DIR COPIES OUT_DIR

The map (map.json), its grid (map.yaml + map.pgm, cropped to the seen cells), the trajectories
and the images are repeated COPIES times side by side, each copy shifted by the grid's extent
and later in time by the run's duration, with node, construct and TR ids renumbered. Images are
hard links to the originals (each copy under images/cN/), so the folder costs little disk. The
result is a valid map (semex map show, semex view read it) that stands for a large exploration;
it is not one (no TR joins two copies).
"""
import json
import math
import os
import shutil
import sys


def read_pgm(path):
    with open(path, 'rb') as f:
        raw = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; '#' comments allowed
        while raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b'#':
            pos = raw.index(b'\n', pos) + 1
            continue
        end = pos
        while not raw[end:end + 1].isspace():
            end += 1
        fields.append(raw[pos:end])
        pos = end
    assert fields[0] == b'P5', path + ': not a binary PGM'
    w, h = int(fields[1]), int(fields[2])
    pix = raw[pos + 1:pos + 1 + w * h]
    return w, h, [pix[r * w:(r + 1) * w] for r in range(h)]


def read_tum(path):
    if not os.path.exists(path):
        return []
    return [l.split() for l in open(path) if l.strip() and not l.startswith('#')]


def main():
    src, copies, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    m = json.load(open(os.path.join(src, 'map.json')))
    yaml = dict(l.split(':', 1) for l in open(os.path.join(src, 'map.yaml')) if ':' in l)
    res = float(yaml['resolution'])
    ox, oy = [float(v) for v in yaml['origin'].strip().strip('[]').split(',')[:2]]
    w, h, rows = read_pgm(os.path.join(src, yaml['image'].strip()))
    seen_rows = [r for r in range(h) if any(v != 205 for v in rows[r])]
    seen_cols = [c for c in range(w) if any(rows[r][c] != 205 for r in seen_rows)]
    r0, r1, c0, c1 = seen_rows[0], seen_rows[-1] + 1, seen_cols[0], seen_cols[-1] + 1
    tw, th = c1 - c0, r1 - r0
    x0, y0 = ox + c0 * res, oy + (h - r1) * res  # the cropped grid's lower-left corner
    cols = math.ceil(math.sqrt(copies))
    grid_rows = math.ceil(copies / cols)
    duration = max(n['stamp'] for n in m['nodes']) + 1.0
    n_ids = max(n['id'] for n in m['nodes']) + 1
    c_ids = max(c['id'] for c in m['constructs']) + 1
    t_ids = max([t['id'] for t in m['trs']] + [0]) + 1
    if os.path.exists(out):
        shutil.rmtree(out)
    os.makedirs(os.path.join(out, 'images'))
    big = {k: v for k, v in m.items() if k not in ('nodes', 'constructs', 'edges', 'trs')}
    big.update(nodes=[], constructs=[], edges=[], trs=[])
    est, gt = [], []
    for k in range(copies):
        dx, dy, dt = (k % cols) * tw * res, (k // cols) * th * res, k * duration
        node = lambda i: i + k * n_ids
        con = lambda i: i + k * c_ids if i >= 0 else i
        os.makedirs(os.path.join(out, 'images', 'c%d' % k))
        def image(p):
            if not p:
                return p
            q = p.replace('images/', 'images/c%d/' % k, 1)
            if not os.path.exists(os.path.join(out, q)):  # a TR's verification image is a node's view
                os.link(os.path.join(src, p), os.path.join(out, q))
            return q
        for n in m['nodes']:
            n = json.loads(json.dumps(n))
            n['id'], n['construct'], n['stamp'] = node(n['id']), con(n['construct']), n['stamp'] + dt
            for key in ('pose', 'odometry_pose'):
                n[key][0] += dx
                n[key][1] += dy
            for v in n['views']:
                v['image'] = image(v['image'])
            big['nodes'].append(n)
        for c in m['constructs']:
            c = json.loads(json.dumps(c))
            c['id'], c['nodes'], c['name'] = con(c['id']), [node(i) for i in c['nodes']], c['name'] + ' #%d' % k
            for r in c.get('label_history', []):
                r['node'] = node(r['node'])
            big['constructs'].append(c)
        for e in m['edges']:
            e = dict(e, **{'from': node(e['from']), 'to': node(e['to'])})
            big['edges'].append(e)
        for t in m['trs']:
            t = json.loads(json.dumps(t))
            t['id'] = t['id'] + k * t_ids
            t['midpoint'] = [t['midpoint'][0] + dx, t['midpoint'][1] + dy]
            t['endpoints'] = [[p[0] + dx, p[1] + dy] for p in t['endpoints']]
            t['constructs'] = [con(i) for i in t['constructs']]
            t['seen_from'] = [node(i) for i in t['seen_from']]
            t['closest_node'] = node(t['closest_node']) if t['closest_node'] >= 0 else -1
            for o in t['observations']:
                o['node'] = node(o['node'])
            t['far_side_image'], t['verification_image'] = image(t['far_side_image']), image(t['verification_image'])
            big['trs'].append(t)
        for rows_out, name in ((est, 'trajectory_estimated.tum'), (gt, 'trajectory_ground_truth.tum')):
            for f in read_tum(os.path.join(src, name)):
                rows_out.append(' '.join(['%.6f' % (float(f[0]) + dt), '%.6f' % (float(f[1]) + dx), '%.6f' % (float(f[2]) + dy)] + f[3:]))
    json.dump(big, open(os.path.join(out, 'map.json'), 'w'))
    for rows_out, name in ((est, 'trajectory_estimated.tum'), (gt, 'trajectory_ground_truth.tum')):
        if rows_out:
            open(os.path.join(out, name), 'w').write('# timestamp tx ty tz qx qy qz qw\n' + '\n'.join(rows_out) + '\n')
    W, H = cols * tw, grid_rows * th
    canvas = [bytearray(b'\xcd' * W) for _ in range(H)]
    for k in range(copies):
        cx, cy = k % cols, k // cols
        for r in range(th):
            canvas[H - (cy + 1) * th + r][cx * tw:(cx + 1) * tw] = rows[r0 + r][c0:c1]
    with open(os.path.join(out, 'map.pgm'), 'wb') as f:
        f.write(b'P5\n%d %d\n255\n' % (W, H) + b''.join(bytes(r) for r in canvas))
    open(os.path.join(out, 'map.yaml'), 'w').write(
        'image: map.pgm\nmode: trinary\nresolution: %g\norigin: [%.6f, %.6f, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' % (res, x0, y0))
    print('%s: %d nodes, %d TRs, %d constructs, grid %d x %d' % (out, len(big['nodes']), len(big['trs']), len(big['constructs']), W, H))


if __name__ == '__main__':
    main()
