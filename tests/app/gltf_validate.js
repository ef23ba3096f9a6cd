// Validates a glTF 2.0 file with the Khronos glTF-Validator (npm package gltf-validator) and
// prints its report. Exits 0 only when there is no error and no warning (infos and hints are
// fine); 1 on either, 2 when the file or the validator cannot be loaded.
//
//   node gltf_validate.js FILE.glb|FILE.gltf [VALIDATOR_MODULE_DIR]
//
// The validator is looked up in VALIDATOR_MODULE_DIR, else $ANIMATE3D_GLTF_VALIDATOR, else
// /opt/animate3d-tools/node_modules/gltf-validator (where .ci/install-deps puts it).
'use strict';
const fs = require('fs');
const path = require('path');

const file = process.argv[2];
if (!file) {
  console.error('usage: node gltf_validate.js FILE.glb|FILE.gltf [VALIDATOR_MODULE_DIR]');
  process.exit(2);
}
const moduleDir = process.argv[3] || process.env.ANIMATE3D_GLTF_VALIDATOR ||
    '/opt/animate3d-tools/node_modules/gltf-validator';
let validator;
try {
  validator = require(path.resolve(moduleDir));
} catch (error) {
  console.error(`gltf_validate: cannot load the glTF-Validator from ${moduleDir}: ${error.message}`);
  console.error('install it with .ci/install-deps');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (error) {
  console.error(`gltf_validate: ${file}: ${error.message}`);
  process.exit(2);
}
const directory = path.dirname(path.resolve(file));
validator
    .validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 100,
      externalResourceFunction: (uri) => new Promise((resolve, reject) => {
        fs.readFile(path.join(directory, decodeURIComponent(uri)),
                    (error, data) => error ? reject(error.toString()) : resolve(new Uint8Array(data)));
      }),
    })
    .then((report) => {
      const issues = report.issues;
      console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                  `${issues.numInfos} infos, ${issues.numHints} hints (glTF-Validator ` +
                  `${report.validatorVersion})`);
      const severities = ['error', 'warning', 'info', 'hint'];
      for (const message of issues.messages)
        console.log(`  ${severities[message.severity]} ${message.code} ${message.pointer || ''}: ` +
                    message.message);
      if (report.info)
        console.log(`  ${report.info.totalVertexCount} vertices, ${report.info.animationCount} ` +
                    'animations');
      process.exit(issues.numErrors === 0 && issues.numWarnings === 0 ? 0 : 1);
    })
    .catch((error) => {
      console.error(`gltf_validate: ${file}: the validator failed: ${error}`);
      process.exit(2);
    });
