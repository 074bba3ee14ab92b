#!/usr/bin/env node
// Runs the Khronos glTF validator (npm package gltf-validator) on one .glb / .gltf.
//   node validate.js FILE [--allow-warnings] [--json]
// Prints a summary line and every issue (or, with --json, the validator's whole report).
// Exit status: 0 valid, 1 errors (or warnings without --allow-warnings), 2 unusable input.
'use strict';
const fs = require('fs');
const path = require('path');

const args = process.argv.slice(2);
const file = args.find((a) => !a.startsWith('--'));
const allowWarnings = args.includes('--allow-warnings');
const json = args.includes('--json');
if (!file) {
  console.error('usage: node validate.js FILE [--allow-warnings] [--json]');
  process.exit(2);
}

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed: run scripts/install-node-tools.sh');
  process.exit(2);
}

let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
validator
  .validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,  // report every issue
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const resource = path.resolve(path.dirname(file), decodeURIComponent(uri));
        fs.readFile(resource, (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
      }),
  })
  .then((report) => {
    const issues = report.issues;
    if (json) {
      console.log(JSON.stringify(report, null, 2));
    } else {
      console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                  `${issues.numInfos} infos, ${issues.numHints} hints (glTF validator ${report.validatorVersion})`);
      for (const m of issues.messages)
        console.log(`  ${severities[m.severity] || m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    const failed = issues.numErrors > 0 || (!allowWarnings && issues.numWarnings > 0);
    process.exit(failed ? 1 : 0);
  })
  .catch((error) => {
    console.error(`${file}: the validator could not read the file: ${error}`);
    process.exit(2);
  });
