// Validates a glTF file with Khronos' glTF-Validator and prints its report as JSON on stdout:
//   node validate.mjs FILE.glb
// Exit 0 when the report was made (the caller reads numErrors), 2 on usage or I/O errors.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: node validate.mjs FILE.glb');
  process.exit(2);
}
const bytes = new Uint8Array(readFileSync(file));
const report = await validator.validateBytes(bytes, {
  uri: file,
  maxIssues: 200,
  // A .glb holds everything: refuse to fetch anything else.
  externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
});
console.log(JSON.stringify({
  validatorVersion: report.validatorVersion,
  numErrors: report.issues.numErrors,
  numWarnings: report.issues.numWarnings,
  numInfos: report.issues.numInfos,
  numHints: report.issues.numHints,
  messages: report.issues.messages,
  info: report.info,
}));
