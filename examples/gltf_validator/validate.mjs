// Validates glTF files with the Khronos glTF validator (npm gltf-validator).
// usage: node validate.mjs FILE.glb|FILE.gltf ...
// Prints one line per file (errors, warnings, infos and the first errors'
// codes); exits 1 if any file has a validator error or cannot be read.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

let failed = false;
for (const file of process.argv.slice(2)) {
  try {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      // No limit: with one, infos (unused materials) past it hide the errors that follow.
      maxIssues: 0,
      externalResourceFunction: (uri) =>
        Promise.resolve(new Uint8Array(fs.readFileSync(path.resolve(path.dirname(file), decodeURIComponent(uri))))),
    });
    const issues = report.issues;
    const errors = issues.messages.filter((m) => m.severity === 0);
    const first = errors.slice(0, 3).map((m) => `${m.code} at ${m.pointer ?? '?'}: ${m.message}`).join('; ');
    console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos${first ? ': ' + first : ''}`);
    if (issues.numErrors > 0) failed = true;
  } catch (e) {
    console.log(`${file}: cannot validate: ${e.message ?? e}`);
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
