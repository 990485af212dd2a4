#!/usr/bin/env python3
"""Writes the fuzz targets' seed inputs and dictionaries from the repository's files.

usage: make_seeds.py OUT_DIR PLUGIN_DIR

OUT_DIR/NAME/ gets one seed per repository file that NAME's parser reads, in that target's input
format (a selector byte first where the target has one: tests/fuzz/*_fuzz.cpp), and OUT_DIR/NAME.dict
the keywords of its syntax, so libFuzzer starts from real documents instead of empty ones.
"""
import glob
import json
import struct
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def read(path):
    with open(os.path.join(ROOT, path), 'rb') as f:
        return f.read()


def write_seeds(out, name, seeds):
    folder = os.path.join(out, name)
    os.makedirs(folder, exist_ok=True)
    for i, data in enumerate(seeds):
        with open(os.path.join(folder, 'seed_%03d' % i), 'wb') as f:
            f.write(data)


def write_dict(out, name, words):
    with open(os.path.join(out, name + '.dict'), 'w') as f:
        for w in sorted(set(words)):
            escaped = ''.join(c if ' ' <= c <= '~' and c not in '\\"' else '\\x%02X' % ord(c)
                              for c in w)
            f.write('"%s"\n' % escaped)


def graph_seeds():
    seeds = []
    files = glob.glob(os.path.join(ROOT, 'scenes', '*.yaml')) + glob.glob(
        os.path.join(ROOT, 'scenes', '*.xml')) + glob.glob(
            os.path.join(ROOT, 'tests', 'unit', 'graph', 'graphs', '**', '*.*'), recursive=True)
    for path in sorted(files):
        text = open(path, 'rb').read()
        seeds.append(bytes([1 if path.endswith('.xml') else 0]) + text)
    seeds.append(b'\x00rate=3\ntopic=chatter\n\x00' + read('scenes/example.yaml'))
    seeds.append(b'\x01rate=3\n\x00' + read('scenes/example.xml'))
    seeds.append(b'\x00include:\n  - file: inc.yaml\n    args: {rate: 2}\n  - file: inc.xml\n')
    seeds.append(b'\x01<graph>\n  <include file="inc.xml"><arg name="topic" value="t"/></include>\n'
                 b'  <include file="self.yaml"/>\n</graph>\n')
    words = ['args', 'default', 'description', 'include', 'file', 'processes', 'name',
             'components', 'type', 'parameters', 'remaps', 'restart', 'max_restarts',
             'on-failure', 'never', '$(arg ', ')', '<graph>', '</graph>', '<process', '</process>',
             '<component', '</component>', '<param', '<remap', '<include', '<arg', 'value=',
             'from=', 'to=', 'inc.yaml', 'inc.xml', 'self.yaml']
    return seeds, words


def scene_seeds():
    seeds = [read(p) for p in ['scenes/kitchen.yaml', 'scenes/kitchen_right_blocked.yaml',
                               'scenes/kitchen_unreachable.yaml']]
    doc = read('docs/scene-format.md').decode()
    words = re.findall(r'`([a-z_]+)`', doc) + [': [', ']', '{', '}', '- ', 'nan', '.inf', '1e308']
    return seeds, words


def urdf_seeds():
    urdfs = ['robots/armar3/armar3.urdf', 'robots/panda/panda_spherized.urdf']
    seeds = [b'\x00' + read(p) for p in urdfs]
    seeds.append(b'\x01' + read('robots/armar3/armar3.eef.yaml'))
    seeds.append(b'\x02' + read('robots/panda/panda_spherized.urdf') + b'\x00' +
                 read('robots/panda/panda.eef.yaml'))
    words = ['<robot', '<link', '<joint', '<limit', '<origin', '<axis', '<parent', '<child',
             '<inertial', '<mass', '<inertia', '<visual', '<collision', '<geometry', '<box',
             '<sphere', '<cylinder', 'size=', 'radius=', 'length=', 'xyz=', 'rpy=', 'lower=',
             'upper=', 'velocity=', 'effort=', 'revolute', 'prismatic', 'fixed', 'continuous',
             'end_effectors', 'chain', 'prefix_joints', 'tcp_link', 'hand_links',
             'contact_shapes', 'marker', 'offset', 'disabled_collisions', 'nan', 'inf', '-1']
    return seeds, words


def codec_seeds():
    count = 0
    names = []
    for idl in sorted(glob.glob(os.path.join(ROOT, 'framework', 'msgs', '*.idl'))):
        text = open(idl).read()
        count += len(re.findall(r'^\s*struct\s+\w+\s*{', text, re.M))
        names += re.findall(r'\b([a-z_][a-z0-9_]*)\s*;', text)
    seeds = [bytes([i]) + b'{}' for i in range(max(count, 19))]
    seeds += [bytes([0]) + b'{seq: 3}', bytes([3]) + b'{name: [a, b], position: [1, 2]}']
    words = names + [': ', '[', ']', '{', '}', '.nan', '1e400', '-1', '18446744073709551616']
    return seeds, words


def elf_seeds(plugin_dir):
    seeds = []
    with tempfile.TemporaryDirectory() as tmp:
        for so in sorted(glob.glob(os.path.join(plugin_dir, '*.so'))):
            stripped = os.path.join(tmp, os.path.basename(so))
            subprocess.run(['strip', '--strip-all', '-o', stripped, so], check=True)
            data = open(stripped, 'rb').read()
            if len(data) <= 65536:  # fuzz.sh's -max_len
                seeds.append(data)
    return seeds, ['\x7fELF', 'ambidex_plugin_v2']


def mbm_seeds():
    problems = json.loads(read('scenes/mbm/panda_problems.json'))
    few = json.dumps(problems[:2]).encode()
    words = ['"scene"', '"index"', '"valid"', '"start"', '"goals"', '"finger_joints"',
             '"obstacles"', '"name"', '"type"', '"center"', '"rpy"', '"quat_xyzw"', '"size"',
             '"box"', '"cylinder"', '"sphere"', '1e999', '-0', 'null', '[]', '{}']
    return [b'\x07' + few, b'\x00' + few], words


def mcap_record(opcode, content):
    return struct.pack('<BQ', opcode, len(content)) + content


def mcap_string(text):
    data = text.encode()
    return struct.pack('<I', len(data)) + data


def recording_seeds():
    """A small unchunked MCAP file (https://mcap.dev/spec) with a Counter and a Clock channel."""
    magic = b'\x89MCAP0\r\n'
    out = magic + mcap_record(0x01, mcap_string('ambidex') + mcap_string('make_seeds.py'))
    types = [('ambidex::msgs::Counter', '/counter',
              b'\x00\x01\x00\x00' + struct.pack('<QqI', 7, 1, 500)),
             ('ambidex::msgs::Clock', '/clock', b'\x00\x01\x00\x00' + struct.pack('<qI', 2, 9))]
    for i, (name, topic, cdr) in enumerate(types, start=1):
        idl = 'module ambidex { module msgs { }; };'.encode()
        out += mcap_record(0x03, struct.pack('<H', i) + mcap_string(name) + mcap_string('omgidl') +
                           struct.pack('<I', len(idl)) + idl)
        metadata = mcap_string('durability') + mcap_string('volatile')
        out += mcap_record(0x04, struct.pack('<HH', i, i) + mcap_string(topic) + mcap_string('cdr') +
                           struct.pack('<I', len(metadata)) + metadata)
        for seq in range(2):
            out += mcap_record(0x05, struct.pack('<HIQQ', i, seq, 1000 + seq, 1000 + seq) + cdr)
    out += mcap_record(0x0F, struct.pack('<I', 0))
    out += mcap_record(0x02, struct.pack('<QQI', 0, 0, 0)) + magic
    words = ['\x89MCAP0\r\n', 'cdr', 'omgidl', 'ros2msg'] + [
        'ambidex::msgs::' + t for t in ['Counter', 'Clock', 'JointState', 'Scene', 'ObjectList',
                                        'PlanResult', 'ExecutionStatus', 'ComponentStatus']]
    return [out], words


def main():
    out, plugin_dir = sys.argv[1], sys.argv[2]
    makers = {'graph': graph_seeds, 'scene': scene_seeds, 'urdf': urdf_seeds,
              'codec': codec_seeds, 'elf': lambda: elf_seeds(plugin_dir), 'mbm': mbm_seeds,
              'recording': recording_seeds}
    for name, make in makers.items():
        seeds, words = make()
        write_seeds(out, name, seeds)
        write_dict(out, name, words)


if __name__ == '__main__':
    main()
