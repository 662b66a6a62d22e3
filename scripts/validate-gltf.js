// Validates a .glb or .gltf file with the Khronos glTF validator (installed
// by scripts/install-gui-deps.sh into target/tools) and prints its report as
// JSON; exits 1 when the file has errors, 2 when the validator cannot run.
const path = require('path');
const fs = require('fs');
const tools = path.join(__dirname, '..', 'target', 'tools', 'node_modules');
let validator;
try {
  validator = require(path.join(tools, 'gltf-validator'));
} catch (e) {
  console.error('the glTF validator is not installed: run scripts/install-gui-deps.sh');
  process.exit(2);
}
const file = process.argv[2];
validator
  .validateBytes(new Uint8Array(fs.readFileSync(file)))
  .then((report) => {
    console.log(JSON.stringify(report.issues));
    process.exit(report.issues.numErrors > 0 ? 1 : 0);
  })
  .catch((e) => {
    console.error(`${file}: ${e}`);
    process.exit(1);
  });
