#!/usr/bin/python3
"""A ROS 2 SQLite bag (rosbag2's .db3 storage, its Humble schema) written with Python's sqlite3
from the CDR bytes Foxglove's serializer made (write_ros2_mcap.mjs DIR cdr -> scans_cdr.json):
write_ros2_db3.py DIR -> DIR/scans.db3, and DIR/split/ the same messages as a rosbag2 bag directory:
split_0.db3 and split_1.db3 (the first and second half) named by its metadata.yaml;
write_ros2_db3.py DIR ranges -> DIR/ranges.db3 from ranges_cdr.json."""
import base64
import json
import os
import sqlite3
import sys

out = sys.argv[1]
bag = sys.argv[2] if len(sys.argv) > 2 else 'scans'
messages = json.load(open(os.path.join(out, bag + '_cdr.json')))


def write(path, messages):
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    db.executescript('''
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                    serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,
                      data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
INSERT INTO schema VALUES (3, 'humble');
''')
    ids = {}
    for m in messages:
        if m['topic'] not in ids:
            ids[m['topic']] = len(ids) + 1
            db.execute('INSERT INTO topics VALUES (?, ?, ?, ?, ?)', (ids[m['topic']], m['topic'], m['type'], 'cdr', ''))
        db.execute('INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)',
                   (ids[m['topic']], int(m['time_ns']), base64.b64decode(m['data'])))
    db.commit()
    db.close()


write(os.path.join(out, bag + '.db3'), messages)
if bag != 'scans':
    print('%s.db3: %d messages' % (bag, len(messages)))
    sys.exit(0)
split = os.path.join(out, 'split')
os.makedirs(split, exist_ok=True)
half = len(messages) // 2
write(os.path.join(split, 'split_0.db3'), messages[:half])
write(os.path.join(split, 'split_1.db3'), messages[half:])
t = [int(m['time_ns']) for m in messages]
with open(os.path.join(split, 'metadata.yaml'), 'w') as f:
    f.write('''rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: %d
  starting_time:
    nanoseconds_since_epoch: %d
  message_count: %d
  topics_with_message_count: []
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - split_0.db3
    - split_1.db3
  files: []
''' % (max(t) - min(t), min(t), len(messages)))
print('scans.db3 and split/: %d messages' % len(messages))
