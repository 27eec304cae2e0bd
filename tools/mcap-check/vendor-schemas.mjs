// Writes the Foxglove JSON schemas the exporter embeds (export/schemas/foxglove.NAME.json) from
// the @foxglove/schemas package pinned in package-lock.json. Run after `npm ci` when that pin
// changes: node tools/mcap-check/vendor-schemas.mjs; check.mjs compares them on every test.
import { writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import * as schemas from "@foxglove/schemas/jsonschema.js";

export const kUsed = ["SceneUpdate", "FrameTransform", "PoseInFrame", "PosesInFrame"];
const out = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "export", "schemas");
for (const name of kUsed) {
  writeFileSync(join(out, `foxglove.${name}.json`), JSON.stringify(schemas[name]));
}
