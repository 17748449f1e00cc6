// Validates a glTF/GLB file with the Khronos glTF-Validator (npm package
// `gltf-validator`) and prints one line "errors N warnings M infos K hints H",
// then one line per error or warning. Exit code 0 when it validated (whatever
// it found), 3 when the validator could not run.
//
// The module is looked up in GLTF_VALIDATOR_MODULE, else in target/npm (where
// .ci/run installs it), else on Node's normal module path.
'use strict';
const fs = require('fs');
const path = require('path');

function loadValidator() {
  const candidates = [
    process.env.GLTF_VALIDATOR_MODULE,
    path.join(__dirname, '..', '..', '..', 'target', 'npm', 'node_modules', 'gltf-validator'),
    'gltf-validator',
  ].filter(Boolean);
  for (const c of candidates) {
    try {
      return require(c);
    } catch (e) {
      // try the next place
    }
  }
  return null;
}

const validator = loadValidator();
if (!validator) {
  console.log('gltf-validator not found');
  process.exit(4);
}
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator
  .validateBytes(bytes, { maxIssues: 100 })
  .then((report) => {
    const i = report.issues;
    console.log(`errors ${i.numErrors} warnings ${i.numWarnings} infos ${i.numInfos} hints ${i.numHints}`);
    for (const m of i.messages) {
      if (m.severity <= 1) {
        console.log(`${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''} ${m.message}`);
      }
    }
  })
  .catch((e) => {
    console.error(`validator failed: ${e}`);
    process.exit(3);
  });
