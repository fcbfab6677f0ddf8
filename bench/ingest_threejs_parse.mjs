// Baseline for bench/ingest.sh: how fast three.js's BVHLoader parses the same
// files. Each file is read into a string first (not timed); only
// new BVHLoader().parse(text) is timed, repeated, and the median run reported.
//
//   node ingest_threejs_parse.mjs --three DIR [--repeat N] FILE...
// DIR holds node_modules/three. Prints one JSON line.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
let threeDir = null;
let repeat = 3;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--three') threeDir = args[++i];
  else if (args[i] === '--repeat') repeat = Math.max(1, parseInt(args[++i], 10));
  else files.push(args[i]);
}
if (!threeDir || files.length === 0) {
  console.error('usage: node ingest_threejs_parse.mjs --three DIR [--repeat N] FILE...');
  process.exit(2);
}

const threeRoot = join(threeDir, 'node_modules', 'three');
const { BVHLoader } = await import(pathToFileURL(join(threeRoot, 'examples/jsm/loaders/BVHLoader.js')).href);
const version = JSON.parse(readFileSync(join(threeRoot, 'package.json'), 'utf8')).version;

const texts = files.map((f) => readFileSync(f, 'utf8'));
const bytes = files.reduce((n, f, i) => n + Buffer.byteLength(texts[i], 'utf8'), 0);

const runs = [];
const cpuRuns = [];
let frames = 0;
const failures = [];
for (let r = 0; r < repeat; ++r) {
  frames = 0;
  let seconds = 0;
  let cpu = 0;
  for (let i = 0; i < texts.length; ++i) {
    const loader = new BVHLoader();
    const cpuStart = process.cpuUsage();
    const start = process.hrtime.bigint();
    let result;
    try {
      result = loader.parse(texts[i]);
    } catch (e) {
      if (r === 0) failures.push(`${files[i]}: ${e.message}`);
      continue;
    }
    seconds += Number(process.hrtime.bigint() - start) / 1e9;
    const used = process.cpuUsage(cpuStart);  // all threads: V8's GC helpers too
    cpu += (used.user + used.system) / 1e6;
    frames += result.clip.tracks.length ? result.clip.tracks[0].times.length : 0;
    result = null;
  }
  runs.push(seconds);
  cpuRuns.push(cpu);
}
const medianOf = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
};
const median = medianOf(runs);
console.log(JSON.stringify({
  three: version, node: process.version, files: files.length, failures, frames, bytes,
  seconds: median, runs, cpu_seconds: medianOf(cpuRuns), frames_per_second: frames / median, mb_per_second: bytes / 1e6 / median,
  max_rss_mb: process.memoryUsage().rss / 1e6,
}));
