#!/usr/bin/env node
// Validates .glb/.gltf files with the Khronos glTF validator (npm gltf-validator,
// validateBytes). Prints one JSON line per file:
//   {"file", "errors", "warnings", "infos", "hints", "messages": [first 20 errors/warnings]}
// Exit code: 0 when every file has 0 errors and 0 warnings, 1 otherwise, 2 on usage/IO trouble.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function main(files) {
  if (files.length === 0) {
    console.error('usage: validate_gltf.js FILE.glb...');
    return 2;
  }
  let status = 0;
  for (const file of files) {
    let bytes;
    try {
      bytes = new Uint8Array(fs.readFileSync(file));
    } catch (e) {
      console.error(`${file}: cannot read: ${e.message}`);
      return 2;
    }
    const report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,
      externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
    });
    const issues = report.issues;
    const messages = issues.messages
      .filter((m) => m.severity <= 1)
      .slice(0, 20)
      .map((m) => `${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    console.log(JSON.stringify({
      file,
      errors: issues.numErrors,
      warnings: issues.numWarnings,
      infos: issues.numInfos,
      hints: issues.numHints,
      messages,
    }));
    if (issues.numErrors !== 0 || issues.numWarnings !== 0) status = 1;
  }
  return status;
}

main(process.argv.slice(2)).then((code) => process.exit(code), (e) => {
  console.error(e && e.stack ? e.stack : String(e));
  process.exit(2);
});
