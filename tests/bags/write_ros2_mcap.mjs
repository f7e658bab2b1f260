// Writes a ROS 2 bag in MCAP with Foxglove's own writer (@mcap/core) and ROS 2 CDR serializer
// (@foxglove/rosmsg2-serialization), never Cairn's: the messages of scans.bag, as
// write_ros1_bags.py dumped them in scans.json, in the ROS 2 types rosbag2 records.
//   node write_ros2_mcap.mjs DIR COMPRESSION CHUNKED [BAG]  (none|zstd|lz4, yes|no) -> DIR/BAG_COMPRESSION[_flat].mcap
//   node write_ros2_mcap.mjs DIR cdr [BAG]   -> DIR/BAG_cdr.json: the same messages' CDR bytes (base64),
//                                              for write_ros2_db3.py's SQLite bag
// BAG: scans (default; scans.json) or ranges (ranges.json: sensor_msgs/Range).
//   node write_ros2_mcap.mjs DIR COMPRESSION CHUNKED scans even|odd -> DIR/scans_COMPRESSION_even.mcap:
//        the even-numbered /points messages and every transform, or only the odd-numbered /points
//        (two recordings whose messages interleave in time).
import fs from "node:fs";
import path from "node:path";
import { McapWriter } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";

const [dir, compression] = process.argv.slice(2);
const chunked = compression === "cdr" ? "yes" : process.argv[4];
const bag = (compression === "cdr" ? process.argv[4] : process.argv[5]) || "scans";
const part = compression === "cdr" ? undefined : process.argv[6];
const SEP = "\n================================================================================\n";
const TIME = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec";
const HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id";
const DEFINITIONS = {
  "sensor_msgs/msg/PointCloud2": [
    "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n" +
      "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense",
    HEADER, TIME,
    "MSG: sensor_msgs/PointField\nuint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\n" +
      "uint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count",
  ].join(SEP),
  "sensor_msgs/msg/Range": [
    "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\n" +
      "float32 min_range\nfloat32 max_range\nfloat32 range",
    HEADER, TIME,
  ].join(SEP),
  "tf2_msgs/msg/TFMessage": [
    "geometry_msgs/TransformStamped[] transforms",
    "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform",
    HEADER, TIME,
    "MSG: geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z",
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w",
  ].join(SEP),
};
const TF = "tf2_msgs/msg/TFMessage";
const TYPES = bag === "ranges"
  ? { "/sonar": "sensor_msgs/msg/Range", "/tf": TF, "/tf_static": TF }
  : { "/points": "sensor_msgs/msg/PointCloud2", "/tf": TF, "/tf_static": TF };
// JSON has no inf or NaN: write_ros1_bags.py writes them as strings.
const number = (v) => (v === "inf" ? Infinity : v === "-inf" ? -Infinity : v === "nan" ? NaN : v);

function ros2(topic, m) {
  if (TYPES[topic] === "tf2_msgs/msg/TFMessage")
    return {
      transforms: m.transforms.map((t) => ({
        header: t.header,
        child_frame_id: t.child_frame_id,
        transform: {
          translation: { x: t.translation[0], y: t.translation[1], z: t.translation[2] },
          rotation: { x: t.rotation[0], y: t.rotation[1], z: t.rotation[2], w: t.rotation[3] },
        },
      })),
    };
  if (TYPES[topic] === "sensor_msgs/msg/Range") return { ...m, range: number(m.range) };
  return { ...m, data: Uint8Array.from(m.data) };
}

class FileWritable {
  constructor(file) { this.fd = fs.openSync(file, "w"); this.pos = 0n; }
  async write(buffer) { fs.writeSync(this.fd, buffer); this.pos += BigInt(buffer.byteLength); }
  position() { return this.pos; }
  close() { fs.closeSync(this.fd); }
}

if (compression === "cdr") {
  const scenario = JSON.parse(fs.readFileSync(path.join(dir, `${bag}.json`), "utf8"));
  const out = scenario.map(({ topic, time, message }) => ({
    topic, type: TYPES[topic], time_ns: (BigInt(time.sec) * 1000000000n + BigInt(time.nanosec)).toString(),
    data: Buffer.from(new MessageWriter(parse(DEFINITIONS[TYPES[topic]], { ros2: true })).writeMessage(ros2(topic, message))).toString("base64"),
  }));
  fs.writeFileSync(path.join(dir, `${bag}_cdr.json`), JSON.stringify(out));
  console.log(`${bag}_cdr.json: ${out.length} messages`);
  process.exit(0);
}
await zstd.isLoaded;
const compressChunk =
  compression === "zstd" ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) })
  : compression === "lz4" ? (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4.compress(data)) })
  : undefined;
const name = `${bag}_${compression}${chunked === "no" ? "_flat" : ""}${part ? "_" + part : ""}.mcap`;
const file = new FileWritable(path.join(dir, name));
const writer = new McapWriter({ writable: file, useChunks: chunked !== "no", chunkSize: 256 * 1024, compressChunk });
await writer.start({ profile: "ros2", library: "cairn-test (@mcap/core 2.2.2)" });
const channels = {}, serializers = {};
for (const [topic, type] of Object.entries(TYPES)) {
  const schemaId = await writer.registerSchema({ name: type, encoding: "ros2msg", data: new TextEncoder().encode(DEFINITIONS[type]) });
  channels[topic] = await writer.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
  serializers[topic] = new MessageWriter(parse(DEFINITIONS[type], { ros2: true }));
}
let points = 0;
const scenario = JSON.parse(fs.readFileSync(path.join(dir, `${bag}.json`), "utf8")).filter(({ topic }) => {
  if (!part) return true;
  if (topic !== "/points") return part === "even";
  return (points++ % 2 === 0) === (part === "even");
});
let sequence = 0;
for (const { topic, time, message } of scenario) {
  const t = BigInt(time.sec) * 1000000000n + BigInt(time.nanosec);
  await writer.addMessage({ channelId: channels[topic], sequence: sequence++, logTime: t, publishTime: t,
                            data: serializers[topic].writeMessage(ros2(topic, message)) });
}
await writer.end();
file.close();
console.log(`${name}: ${scenario.length} messages`);
