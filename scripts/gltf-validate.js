#!/usr/bin/env node
// gltf-validate.js [--fail-on error|warning] [--allow CODE]... FILE...
//
// Runs the Khronos glTF-Validator (npm package gltf-validator, installed by scripts/deps.sh into
// build/tools/, or MESOTILE_TOOLS_DIR) on each file and prints its report: one line per file with
// the counts of errors, warnings, infos and hints, then one line per issue (severity, code,
// JSON pointer, message). Exits 1 when any file has an issue at or above --fail-on (default:
// warning) whose code is not --allow'ed, 2 when the validator cannot be loaded or a file read.
//
// Used by tests/tools/gltf_validator_test.cpp on every glTF file the engine writes.
'use strict';
const fs = require('fs');
const path = require('path');

const severities = ['error', 'warning', 'info', 'hint'];  // the validator's severity 0..3

function usage(message) {
  process.stderr.write(`gltf-validate: ${message}\n` +
    'usage: gltf-validate.js [--fail-on error|warning] [--allow CODE]... FILE...\n');
  process.exit(2);
}

let failOn = 1;
const allowed = new Set();
const files = [];
const args = process.argv.slice(2);
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--fail-on') {
    const level = severities.indexOf(args[++i]);
    if (level < 0 || level > 1) usage(`--fail-on '${args[i]}' (expected: error or warning)`);
    failOn = level;
  } else if (args[i] === '--allow') {
    if (i + 1 >= args.length) usage('--allow needs an issue code, for example UNUSED_OBJECT');
    allowed.add(args[++i]);
  } else {
    files.push(args[i]);
  }
}
if (files.length === 0) usage('no files given');

const tools = process.env.MESOTILE_TOOLS_DIR || path.join(__dirname, '..', 'build', 'tools');
const module_dir = path.join(tools, 'node_modules', 'gltf-validator');
let validator;
try {
  validator = require(module_dir);
} catch (e) {
  process.stderr.write(`gltf-validate: the glTF-Validator is not installed at ${module_dir} ` +
    `(expected: run scripts/deps.sh, which installs it with npm): ${e.message}\n`);
  process.exit(2);
}

async function validate(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    process.stderr.write(`gltf-validate: cannot read ${file}: ${e.message}\n`);
    process.exit(2);
  }
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,  // all of them: a report cut short could hide the one error that matters
    // A .gltf may name .bin files and images beside it; the engine writes .glb only, but the
    // script checks any file a developer gives it.
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) => (err ? reject(err.toString()) : resolve(data)));
    }),
  });
  const issues = report.issues;
  let failing = 0;
  const lines = [];
  for (const m of issues.messages) {
    const fails = m.severity <= failOn && !allowed.has(m.code);
    if (fails) ++failing;
    lines.push(`  ${fails ? 'FAIL ' : 'ok   '}${severities[m.severity] || m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
  }
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ` +
    `${issues.numHints} hints (validator ${report.validatorVersion})${failing ? `: ${failing} failing` : ''}`);
  for (const l of lines) console.log(l);
  return failing;
}

(async () => {
  let failing = 0;
  for (const f of files) failing += await validate(f);
  process.exit(failing ? 1 : 0);
})().catch((e) => {
  // validateBytes rejects when it cannot even tell glTF from GLB: that is a broken file too.
  process.stderr.write(`gltf-validate: the validator refused the input: ${e}\n`);
  process.exit(1);
});
