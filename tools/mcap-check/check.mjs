// Checks a `wmsim export --mcap` file with the reference MCAP library (@mcap/core):
//   - the indexed reader opens it (Footer, summary and its CRC) and reads every message through the
//     chunk indexes with the chunks' CRCs validated; the streaming reader reads it front to back
//     with CRCs validated, finding the messages stored in log-time order; the DataEnd record's CRC
//     matches the data section;
//   - every channel is JSON with a jsonschema schema; every message parses as JSON and is valid
//     under its channel's schema (ajv);
//   - schemas named foxglove.* are the ones @foxglove/schemas publishes, to the byte of their JSON;
//   - the message count of every channel matches the run folder's CSV rows, and the Statistics
//     record's counts match what was read;
//   - /scene has an entity truth/NAME for every object of truth.csv (robots, ball, opponents), and
//     each /estimates/OBSERVER/opponents message holds the observer's opponent-track rows of
//     estimates.csv at its time.
// Usage: node tools/mcap-check/check.mjs FILE.mcap RUN_DIR    (exit 0: all checks pass)
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import { FileHandleReadable } from "@mcap/nodejs";
import * as foxglove from "@foxglove/schemas/jsonschema.js";
import { crc32 } from "@foxglove/crc";
import Ajv from "ajv";
import { open, readFile } from "node:fs/promises";
import { existsSync } from "node:fs";
import { join } from "node:path";

const [file, runDir] = process.argv.slice(2);
if (!file || !runDir) {
  console.error("usage: node check.mjs FILE.mcap RUN_DIR");
  process.exit(2);
}

const failures = [];
const fail = (msg) => {
  if (failures.length < 50) failures.push(msg);
};

// ---- The run folder's tables (no quoting in wmsim's CSV files).
async function csv(name) {
  const path = join(runDir, name);
  if (!existsSync(path)) return undefined;
  const lines = (await readFile(path, "utf8")).split("\n").filter((l) => l.length > 0);
  const header = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const cells = l.split(",");
    return Object.fromEntries(header.map((h, i) => [h, cells[i]]));
  });
}
const count = (map, key, n = 1) => map.set(key, (map.get(key) ?? 0) + n);

const expected = new Map(); // topic -> message count
const truth = await csv("truth.csv");
if (!truth) {
  console.error(`${runDir}: no truth.csv`);
  process.exit(2);
}
expected.set("/tf", truth.length);
const estimates = await csv("estimates.csv");
const errors = await csv("errors.csv");
const sensors = await csv("sensors.csv");
const messages = await csv("messages.csv");
// The team: every robot that observes, senses or sends; the other objects of truth.csv but the
// ball are opponents.
const team = new Set();
for (const r of estimates ?? []) team.add(r.observer);
for (const r of errors ?? []) team.add(r.observer);
for (const r of sensors ?? []) team.add(r.robot);
for (const r of messages ?? []) team.add(r.sender).add(r.receiver);
const truthObjects = new Set(truth.map((r) => r.object));
const isTrack = (object) => object.startsWith("opponent:");
const hasOpponents = [...truthObjects].some((o) => o !== "ball" && !team.has(o)) || (estimates ?? []).some((r) => isTrack(r.object));
// Opponent tracks: one message per estimate time of each observer, holding that time's track rows.
const trackRows = new Map(); // `${observer},${log time ns}` -> rows
const ns = (t) => BigInt(Math.round(Number(t) * 1e9));
if (estimates) {
  const times = new Set();
  const observerTimes = new Set();
  for (const r of estimates) {
    times.add(Number(r.t));
    if (hasOpponents && !observerTimes.has(`${r.observer},${r.t}`)) {
      observerTimes.add(`${r.observer},${r.t}`);
      count(expected, `/estimates/${r.observer}/opponents`);
    }
    if (isTrack(r.object)) {
      count(trackRows, `${r.observer},${ns(r.t)}`);
      continue;
    }
    const object = r.object === "self" ? r.observer : r.object;
    count(expected, `/estimates/${r.observer}/${object}`);
  }
  expected.set("/scene/estimates", times.size); // one scene of ghosts per estimate time
}
let tracksChecked = 0;
expected.set("/scene", 1); // the static scene
const particles = await csv("particles.csv");
if (particles) {
  let last = "";
  for (const r of particles) {
    const filter = r.filter === "self" ? r.observer : r.filter;
    const key = `${r.t},${r.observer},${filter}`;
    if (key !== last) count(expected, `/particles/${r.observer}/${filter}`);
    last = key;
  }
}
for (const r of errors ?? []) count(expected, `/errors/${r.observer}/${r.target}/${r.quantity}`);
for (const r of sensors ?? []) count(expected, `/sensors/${r.robot}`);
if (messages) expected.set("/messages", messages.length);
// Each robot's inbox at each of its truth times, when the run kept its messages; and, to check
// its content, the messages delivered to each robot (sent time, latency).
const delivered = new Map(); // robot -> [[sent_t, latency]]
if (messages) {
  for (const r of truth) if (team.has(r.object)) count(expected, `/inbox/${r.object}`);
  for (const r of messages) {
    if (r.delivered !== "1" && r.delivered !== "true") continue;
    if (!delivered.has(r.receiver)) delivered.set(r.receiver, []);
    delivered.get(r.receiver).push([Number(r.sent_t), Number(r.latency)]);
  }
}
let inboxChecked = 0;

// Chunks are zstd-compressed: decompressed with fzstd (pure JavaScript), checked against the size
// the chunk states.
const decompressHandlers = {
  zstd: (data, size) => {
    const out = zstdDecompress(data);
    if (BigInt(out.byteLength) !== size) fail(`a zstd chunk holds ${out.byteLength} bytes, its record says ${size}`);
    return out;
  },
};

// ---- The file through the indexed reader.
const bytes = await readFile(file);
const handle = await open(file, "r");
let reader;
try {
  reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
} catch (e) {
  console.error(`${file}: the indexed reader refuses it: ${e.message}`);
  process.exit(1);
}

// DataEnd: the record just before the summary, holding the CRC of everything before it.
{
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes[dataEnd] !== 0x0f) fail(`no DataEnd record at ${dataEnd}`);
  else if (view.getUint32(dataEnd + 9, true) !== crc32(bytes.subarray(0, dataEnd)))
    fail(`DataEnd's data section CRC ${view.getUint32(dataEnd + 9, true)} is not the data section's ${crc32(bytes.subarray(0, dataEnd))}`);
  if (reader.footer.summaryCrc === 0) fail("the Footer has no summary CRC");
}

const ajv = new Ajv({ strict: false, allErrors: false });
const validators = new Map(); // channel id -> validate
for (const [id, channel] of reader.channelsById) {
  if (channel.messageEncoding !== "json") fail(`${channel.topic}: message encoding '${channel.messageEncoding}', not json`);
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema) {
    fail(`${channel.topic}: schema ${channel.schemaId} is not in the summary`);
    continue;
  }
  if (schema.encoding !== "jsonschema") fail(`${channel.topic}: schema encoding '${schema.encoding}', not jsonschema`);
  const text = new TextDecoder().decode(schema.data);
  const parsed = JSON.parse(text);
  if (parsed.title !== schema.name) fail(`schema ${schema.name}: its title is '${parsed.title}'`);
  if (schema.name.startsWith("foxglove.")) {
    const published = foxglove[schema.name.slice("foxglove.".length)];
    if (!published) fail(`schema ${schema.name}: not among @foxglove/schemas' JSON schemas`);
    else if (JSON.stringify(published) !== text) fail(`schema ${schema.name}: not the JSON schema @foxglove/schemas publishes`);
  } else if (!schema.name.startsWith("wmsim.")) {
    fail(`schema ${schema.name}: neither foxglove.* nor wmsim.*`);
  }
  validators.set(id, ajv.compile(parsed));
}

const got = new Map(); // topic -> count
let total = 0;
const decoder = new TextDecoder();
try {
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(m.channelId);
  const topic = channel.topic;
  count(got, topic);
  ++total;
  if (m.publishTime !== m.logTime) fail(`${topic}: publish time ${m.publishTime} is not the log time ${m.logTime}`);
  let value;
  try {
    value = JSON.parse(decoder.decode(m.data));
  } catch (e) {
    fail(`${topic}: message ${m.sequence} is not JSON: ${e.message}`);
    continue;
  }
  const validate = validators.get(m.channelId);
  if (validate && !validate(value))
    fail(`${topic}: message ${m.sequence} at ${m.logTime} ns does not match its schema: ${ajv.errorsText(validate.errors)}`);
  // An inbox waits for exactly the messages to its robot sent by then and delivered later.
  if (topic.startsWith("/inbox/") && value.waiting) {
    const t = Number(m.logTime) / 1e9;
    const want = (delivered.get(value.robot) ?? []).filter(([sent, lat]) => sent <= t + 1e-9 && t + 1e-9 < sent + lat).length;
    if (want !== value.waiting.length) fail(`${topic}: ${value.waiting.length} messages waited for at ${t} s, messages.csv says ${want}`);
    ++inboxChecked;
  }
  // The static scene shows every object of truth.csv.
  if (topic === "/scene" && value.entities) {
    const ids = new Set(value.entities.map((e) => e.id));
    for (const o of truthObjects) if (!ids.has(`truth/${o}`)) fail(`/scene: no entity truth/${o}`);
  }
  // An observer's opponent tracks are its track rows of that time.
  if (topic.startsWith("/estimates/") && topic.endsWith("/opponents") && value.tracks) {
    const want = trackRows.get(`${value.observer},${m.logTime}`) ?? 0;
    if (value.tracks.length !== want) fail(`${topic}: ${value.tracks.length} tracks at ${m.logTime} ns, estimates.csv has ${want}`);
    ++tracksChecked;
  }
  // Foxglove timestamps agree with the log time.
  if (value.timestamp && BigInt(value.timestamp.sec) * 1000000000n + BigInt(value.timestamp.nsec) !== m.logTime)
    fail(`${topic}: timestamp ${JSON.stringify(value.timestamp)} is not the log time ${m.logTime} ns`);
}
} catch (e) {
  fail(`the indexed reader stops: ${e.message}`);
}
await handle.close();

// ---- Counts.
for (const [topic, n] of expected) {
  if ((got.get(topic) ?? 0) !== n) fail(`${topic}: ${got.get(topic) ?? 0} messages, the run folder has ${n}`);
}
for (const [topic, n] of got) if (!expected.has(topic)) fail(`${topic}: ${n} messages on a channel the run folder does not explain`);
const stats = reader.statistics;
if (!stats) fail("no Statistics record in the summary");
else {
  if (Number(stats.messageCount) !== total) fail(`Statistics counts ${stats.messageCount} messages, ${total} were read`);
  if (stats.chunkCount !== reader.chunkIndexes.length) fail(`Statistics counts ${stats.chunkCount} chunks, the summary indexes ${reader.chunkIndexes.length}`);
  for (const [id, n] of stats.channelMessageCounts) {
    const topic = reader.channelsById.get(id)?.topic;
    if (Number(n) !== (got.get(topic) ?? 0)) fail(`Statistics counts ${n} messages on ${topic}, ${got.get(topic) ?? 0} were read`);
  }
}

// ---- The streaming reader, front to back, CRCs validated.
{
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  let streamed = 0;
  try {
    stream.append(bytes);
    let lastTime = -1n;
    for (let record; (record = stream.nextRecord()); ) {
      if (record.type !== "Message") continue;
      ++streamed;
      // The file holds the messages in log-time order (a player streams it front to back).
      if (record.logTime < lastTime) fail(`message at ${record.logTime} ns stored after one at ${lastTime} ns`);
      lastTime = record.logTime;
    }
    if (!stream.done()) fail("the streaming reader did not reach the end of the file");
  } catch (e) {
    fail(`the streaming reader refuses the file: ${e.message}`);
  }
  if (streamed !== total) fail(`the streaming reader read ${streamed} messages, the indexed reader ${total}`);
}

if (failures.length > 0) {
  for (const f of failures) console.error(`mcap-check: ${f}`);
  process.exit(1);
}
console.log(`mcap-check: ${file}: ${total} messages on ${reader.channelsById.size} channels in ${reader.chunkIndexes.length} chunks; CRCs, schemas and counts check${inboxChecked ? `, and ${inboxChecked} inbox states against messages.csv` : ""}${tracksChecked ? `, and ${tracksChecked} opponent-track reports against estimates.csv` : ""}`);
