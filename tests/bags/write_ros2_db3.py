#!/usr/bin/python3
"""A ROS 2 SQLite bag (rosbag2's .db3 storage, its Humble schema) written with Python's sqlite3
from the CDR bytes Foxglove's serializer made (write_ros2_mcap.mjs DIR cdr -> scans_cdr.json):
write_ros2_db3.py DIR -> DIR/scans.db3."""
import base64
import json
import os
import sqlite3
import sys

out = sys.argv[1]
messages = json.load(open(os.path.join(out, 'scans_cdr.json')))
path = os.path.join(out, 'scans.db3')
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
print('scans.db3: %d messages' % len(messages))
