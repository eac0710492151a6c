// The Khronos glTF-Validator on a .glb: prints its summary and every error, and exits 1 when
// it reports any error (warnings and hints are printed, not failed on).
// node tests/gltf/validate.js FILE.glb
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require(path.join(__dirname, '../../scripts/web/node_modules/gltf-validator'));

const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, { maxIssues: 0 }).then((report) => {
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                `${i.numHints} hints (glTF-Validator ${report.validatorVersion})`);
    for (const m of i.messages) {
        if (m.severity <= 1) {
            console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer}: ${m.message}`);
        }
    }
    process.exit(i.numErrors > 0 ? 1 : 0);
}, (error) => {
    console.log(`${file}: the validator failed: ${error}`);
    process.exit(1);
});
