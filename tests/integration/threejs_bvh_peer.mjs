// A peer for tests/integration/corpus_export_test.cpp: three.js's BVHLoader
// (npm three) parses BVH files and reports, per file, its joint count
// (bones, End Sites included), its frame count, and the world position of
// every joint at the first, middle and last frame, posed from the loader's
// own animation tracks.
//
//   node threejs_bvh_peer.mjs --three DIR --out FILE.json FILE.bvh...
// DIR holds node_modules/three. FILE.json: [{file, joints, frames, poses:
// [{frame, positions: [x, y, z, ...]}]} or {file, error}].
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
let threeDir = null;
let out = null;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--three') threeDir = args[++i];
  else if (args[i] === '--out') out = args[++i];
  else files.push(args[i]);
}
if (!threeDir || !out) {
  console.error('usage: node threejs_bvh_peer.mjs --three DIR --out FILE.json FILE.bvh...');
  process.exit(2);
}
const root = join(threeDir, 'node_modules', 'three');
const { BVHLoader } = await import(pathToFileURL(join(root, 'examples/jsm/loaders/BVHLoader.js')).href);
const { Vector3 } = await import(pathToFileURL(join(root, 'build/three.module.js')).href);

const report = [];
for (const file of files) {
  try {
    const { skeleton, clip } = new BVHLoader().parse(readFileSync(file, 'utf8'));
    const bones = skeleton.bones;
    // The loader makes a position and a quaternion track for every bone but
    // the End Sites, in bone order.
    const animated = bones.filter((b) => b.name !== 'ENDSITE');
    const frames = clip.tracks.length ? clip.tracks[0].times.length : 0;
    const poses = [];
    for (const frame of [...new Set([0, Math.floor((frames - 1) / 2), frames - 1])].filter((f) => f >= 0)) {
      animated.forEach((bone, i) => {
        bone.position.fromArray(clip.tracks[2 * i].values, 3 * frame);
        bone.quaternion.fromArray(clip.tracks[2 * i + 1].values, 4 * frame);
      });
      bones[0].updateMatrixWorld(true);
      const positions = [];
      const p = new Vector3();
      for (const bone of bones) {
        bone.getWorldPosition(p);
        positions.push(p.x, p.y, p.z);
      }
      poses.push({ frame, positions });
    }
    report.push({ file, joints: bones.length, frames, poses });
  } catch (e) {
    report.push({ file, error: String(e && e.message ? e.message : e) });
  }
}
writeFileSync(out, JSON.stringify(report));
