// The sketch page in a real browser: Debian's chromium, headless, driven by
// npm's playwright-core (which downloads no browser of its own), against a
// posesketch-serve this script starts on a database it is given. It loads
// the page, poses the figure by dragging joints with the mouse and with
// touch, watches the results change, pages through them, plays a result,
// searches like it, downloads its range as BVH and imports that with
// posesketch-load; keyboard posing, presets, mirror, undo, options, the
// query text; no script error and no Content-Security-Policy violation;
// the layout on a phone. Screenshots and the timings go to --artifacts.
//
//   node sketch_page_test.mjs --playwright DIR --serve BIN --load BIN --db DB --artifacts DIR
//                             [--latency-only] [--expect-top t_pose] [--screenshot FILE]
//
// Prints one line per check and "N passed, N failed"; exits 1 on a failure.
// It reports the drag-to-results times but holds them to no goal: with
// --latency-only it only drags, and checks the goal (p95 under 50 ms), the
// benchmark's use on a large database (bench/page_latency.sh). With
// --screenshot FILE it only takes the README's picture: arms up, the first
// result playing (scripts/readme-screenshot.sh).
import { spawn, execFileSync } from 'node:child_process';
import { mkdirSync, writeFileSync, rmSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import readline from 'node:readline';

const args = {};
for (let i = 2; i < process.argv.length; i++) {
  const a = process.argv[i];
  if (!a.startsWith('--')) throw new Error(`unexpected argument ${a}`);
  const key = a.slice(2);
  if (key === 'latency-only') args[key] = true;
  else args[key] = process.argv[++i];
}
if (args.screenshot && !args.artifacts) args.artifacts = path.dirname(args.screenshot);
for (const need of ['playwright', 'serve', 'db', 'artifacts']) {
  if (!args[need]) throw new Error(`--${need} is needed`);
}
const require = createRequire(path.join(args.playwright, 'node_modules', 'index.js'));
const { chromium } = require('playwright-core');
mkdirSync(args.artifacts, { recursive: true });

let passed = 0, failed = 0;
function check(ok, what, detail = '') {
  if (ok) passed++;
  else failed++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ` (${detail})` : ''}`);
  return ok;
}

function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(args.serve, [args.db, '--port', '0', '--quiet'], { stdio: ['ignore', 'pipe', 'inherit'] });
    const lines = readline.createInterface({ input: child.stdout });
    const timer = setTimeout(() => reject(new Error('posesketch-serve printed no URL in 30 s')), 30000);
    lines.on('line', (line) => {
      const m = line.match(/open (http:\/\/[^ ]+)/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1] }); }
    });
    child.on('exit', (code) => reject(new Error(`posesketch-serve exited with ${code}`)));
  });
}

function stopServer(child) {
  return new Promise((resolve) => {
    child.removeAllListeners('exit');
    child.on('exit', (code, signal) => resolve(code ?? signal));
    child.kill('SIGTERM');
  });
}

function percentile(values, p) {
  if (!values.length) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
}

// Client coordinates of a point of the figure (x right, y up).
async function figurePoint(page, x, y) {
  return page.evaluate(([fx, fy]) => {
    const svg = document.getElementById('editor');
    const p = new DOMPoint(fx, -fy).matrixTransform(svg.getScreenCTM());
    return { x: p.x, y: p.y };
  }, [x, y]);
}

async function jointPoint(page, role) {
  return page.evaluate((r) => {
    const h = document.querySelector(`.handle[data-role="${r}"]`);
    const b = h.getBoundingClientRect();
    return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
  }, role);
}

// Drags a joint to a point of the figure in `steps` mouse moves, a frame apart.
async function drag(page, role, x, y, steps = 12) {
  const from = await jointPoint(page, role);
  const to = await figurePoint(page, x, y);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(from.x + ((to.x - from.x) * i) / steps, from.y + ((to.y - from.y) * i) / steps);
    await page.waitForTimeout(16);
  }
  await page.mouse.up();
}

// The results settled: nothing in flight and nothing waiting.
async function settled(page) {
  await page.waitForFunction(() => {
    const s = window.posesketch;
    return s && s.searches > 0 && document.querySelectorAll('#results .card').length > 0;
  });
  await page.waitForTimeout(150);
}

const firstCard = (page) => page.evaluate(() => {
  const c = document.querySelector('#results .card');
  return c ? c.querySelector('.clip').textContent + ' ' + c.querySelector('.frames').textContent : '';
});
const sketchJson = (page) => page.evaluate(() => document.getElementById('json-text').textContent);
const angles = (page) => page.evaluate(() => JSON.stringify(window.posesketch.state.figure.angles));

async function main() {
  const { child, url } = await startServer();
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // playwright gives the browser a new, empty profile directory of its own.
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  const problems = [];
  try {
    const context = await browser.newContext({ viewport: { width: 1440, height: 960 }, acceptDownloads: true, hasTouch: true });
    const page = await context.newPage();
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
    await page.goto(url);
    await settled(page);
    check(true, 'the page loads and shows results for the standing figure');
    if (args.screenshot) {
      await page.setViewportSize({ width: 1440, height: 900 });
      await page.click('button[data-preset="arms_up"]');
      await settled(page);
      await page.click('#results .card >> nth=0');
      await page.waitForFunction(() => document.getElementById('strip').complete && document.getElementById('player').dataset.frame);
      await page.waitForTimeout(1200);
      await page.screenshot({ path: args.screenshot });
      check(problems.length === 0, 'no script error and no Content-Security-Policy violation', problems.join('; '));
      return;
    }
    const info = await page.textContent('#database');
    check(/clips · [\d,]+ frames/.test(info), 'the header says what the database holds', info);

    // ---- dragging, and how long the results take to follow ----
    await page.evaluate(() => {
      for (const list of [window.posesketch.timings, window.posesketch.fromOldest, window.posesketch.breakdown]) list.length = 0;
    });
    const before = await firstCard(page);
    await drag(page, 'right_elbow', -0.5, 1.56);
    await drag(page, 'right_wrist', -0.78, 1.56);
    await drag(page, 'left_elbow', 0.5, 1.56);
    await drag(page, 'left_wrist', 0.78, 1.56);
    await settled(page);
    const { timings, fromOldest, breakdown } = await page.evaluate(() => window.posesketch);
    const part = (k) => percentile(breakdown.map((b) => b[k]), 0.5);
    const latency = {
      updates: timings.length, median_ms: percentile(timings, 0.5), p95_ms: percentile(timings, 0.95),
      max_ms: Math.max(...timings),
      from_oldest_input: { median_ms: percentile(fromOldest, 0.5), p95_ms: percentile(fromOldest, 0.95) },
      median_parts_ms: { wait: part('wait'), request: part('request'), server: part('server'), draw: part('draw'), paint: part('paint') },
    };
    writeFileSync(path.join(args.artifacts, 'latency.json'), JSON.stringify({ db: args.db, ...latency, timings, fromOldest, breakdown }, null, 2));
    const m = latency.median_parts_ms;
    console.log(`drag-to-results: ${latency.updates} result lists while dragging; from the drawing's input to its ` +
      `results on screen median ${latency.median_ms.toFixed(1)} ms, p95 ${latency.p95_ms.toFixed(1)} ms, ` +
      `max ${latency.max_ms.toFixed(1)} ms; from the oldest input answered median ` +
      `${latency.from_oldest_input.median_ms.toFixed(1)} ms, p95 ${latency.from_oldest_input.p95_ms.toFixed(1)} ms; ` +
      `median parts: waiting ${m.wait.toFixed(1)}, request ${m.request.toFixed(1)} (server ${m.server.toFixed(1)}), ` +
      `drawing ${m.draw.toFixed(1)}, to the frame ${m.paint.toFixed(1)} ms`);
    check(latency.updates >= 8, 'the results update while the joints are dragged', `${latency.updates} updates`);
    // A speed goal, so the benchmark's (bench/page_latency.sh) and not the test's.
    if (args['latency-only']) {
      check(latency.p95_ms < 50, 'a drag shows its results within 50 ms (p95)', `${latency.p95_ms.toFixed(1)} ms`);
      return;
    }

    const after = await firstCard(page);
    check(after !== before, 'dragging changes the results', `${before} -> ${after}`);
    if (args['expect-top'])
      check(after.startsWith(args['expect-top'] + ' '), `a T-pose dragged into place finds ${args['expect-top']} first`, after);
    await page.screenshot({ path: path.join(args.artifacts, 'page-dragged.png') });

    // ---- touch ----
    const touchBefore = await angles(page);
    const cdp = await context.newCDPSession(page);
    const knee = await jointPoint(page, 'left_knee');
    const target = await figurePoint(page, 0.45, 0.7);
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: knee.x, y: knee.y }] });
    for (let i = 1; i <= 8; i++) {
      await cdp.send('Input.dispatchTouchEvent', {
        type: 'touchMove', touchPoints: [{ x: knee.x + ((target.x - knee.x) * i) / 8, y: knee.y + ((target.y - knee.y) * i) / 8 }],
      });
      await page.waitForTimeout(16);
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await settled(page);
    const touched = JSON.parse(await angles(page));
    check(await angles(page) !== touchBefore && touched.left_knee > -60, 'a touch drag turns the thigh',
      `left thigh at ${touched.left_knee.toFixed(0)}°`);
    await page.click('#undo');
    await settled(page);
    check(await angles(page) === touchBefore, 'undo takes the touch drag back');

    // ---- paging ----
    const first = await page.evaluate(() => [...document.querySelectorAll('#results .card')].map((c) => c.dataset.rank));
    check(first[0] === '1' && first.length === 12, 'the first page holds results 1 to 12', first.join(','));
    await page.click('#next');
    await page.waitForFunction(() => document.querySelector('#results .card')?.dataset.rank === '13');
    check(true, 'Next shows results from 13 on');
    check(!(await page.isDisabled('#prev')), 'Previous is offered on page 2');
    await page.click('#prev');
    await page.waitForFunction(() => document.querySelector('#results .card')?.dataset.rank === '1');
    check(await page.isDisabled('#prev'), 'Previous brings page 1 back');

    // ---- a result, played ----
    await page.click('#results .card >> nth=1');
    await page.waitForFunction(() => !document.getElementById('detail').hidden && document.getElementById('player').dataset.frame);
    const f1 = await page.getAttribute('#player', 'data-frame');
    await page.waitForTimeout(600);
    const f2 = await page.getAttribute('#player', 'data-frame');
    check(f1 !== f2, 'a clicked result plays', `frame ${f1} then ${f2}`);
    const facts = await page.textContent('#clip-facts');
    check(/frames at \d+ fps/.test(facts) && facts.includes('joints'), "the clip's details are shown");
    const lines = await page.evaluate(() => document.querySelectorAll('#player line.bone').length);
    check(lines === 10, 'the player draws the ten bones', `${lines}`);
    await page.waitForTimeout(300);
    await page.screenshot({ path: path.join(args.artifacts, 'page-playing.png') });

    // ---- download the range, import it ----
    const selected = await page.evaluate(() => window.posesketch.state.selected);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
    const name = download.suggestedFilename();
    const saved = path.join(args.artifacts, name);
    await download.saveAs(saved);
    check(name.endsWith(`_${selected.start_frame}-${selected.end_frame}.bvh`), 'the download is named after the clip and range', name);
    if (args.load) {
      const imported = path.join(args.artifacts, 'downloaded.db');
      for (const f of [imported, imported + '-wal', imported + '-shm']) if (existsSync(f)) rmSync(f);
      let out = '';
      try {
        out = execFileSync(args.load, [imported, saved], { encoding: 'utf8' });
      } catch (e) {
        out = String(e.stdout || e.message);
      }
      const frames = selected.end_frame - selected.start_frame + 1;
      check(out.includes('imported 1,') && out.includes(`(${frames} frames`), 'the downloaded BVH imports with posesketch-load',
        out.trim());
    }

    // ---- search like this ----
    const drawingBefore = await sketchJson(page);
    await page.click('#like-this');
    await page.waitForFunction((d) => document.getElementById('json-text').textContent !== d, drawingBefore);
    await settled(page);
    const top = await page.evaluate(() => window.posesketch.state.results[0]);
    check(top.clip_id === selected.clip_id && top.start_frame <= selected.best_frame && selected.best_frame <= top.end_frame,
      "'search like this' finds the result's own frame first", `${top.clip} ${top.start_frame}-${top.end_frame}`);
    await page.keyboard.press('Escape');
    check(await page.isHidden('#detail'), 'Escape closes the clip');

    // ---- a motion: arms out, then arms up ----
    await page.click('button[data-preset="t_pose"]');
    await settled(page);
    await page.click('#then');
    check((await page.locator('#steps .step').count()) === 2 && (await page.textContent('#drawing-title')) === 'Pose 2 of 2',
      "'Then…' adds a second pose to draw");
    await page.click('button[data-preset="arms_up"]');
    await page.waitForFunction(() => window.posesketch.state.results.length > 0 && window.posesketch.state.results[0].frames);
    await page.waitForTimeout(150);
    const motion = await page.evaluate(() => window.posesketch.state.results[0]);
    check(motion.clip === 'arms_raised' && motion.frames.length === 2 && motion.frames[0] < motion.frames[1],
      'two poses find the clip that lifts its arms, in order', `${motion.clip} frames ${motion.frames}`);
    check((await page.textContent('#sql-text')).includes('FROM sketch_sequence('), 'the SQL shows sketch_sequence');
    const thumbs = await page.evaluate(() => document.querySelectorAll('#results .card')[0].querySelectorAll('.thumb').length);
    check(thumbs === 2, 'a sequence card shows each pose', `${thumbs}`);
    await page.click('#results .card >> nth=0');
    await page.waitForFunction(() => window.posesketch.player.poses &&
      window.posesketch.player.poses.data.range.first === window.posesketch.state.selected.start_frame);
    const range = await page.evaluate(() => window.posesketch.player.poses.data.range);
    check(range.first === motion.start_frame && range.last === motion.end_frame,
      'playback holds the whole occurrence, from the first pose to the last', `${range.first}-${range.last}`);
    const marks = await page.evaluate(() => document.querySelectorAll('#timeline .best').length);
    check(marks === 2, 'the timeline marks each pose', `${marks}`);
    const seen = new Set();
    for (let i = 0; i < 30; i++) {
      seen.add(Number(await page.getAttribute('#player', 'data-frame')));
      await page.waitForTimeout(50);
    }
    check([...seen].some((f) => f > motion.frames[0]) && seen.size > 5, 'the occurrence plays', `${seen.size} frames`);
    await page.screenshot({ path: path.join(args.artifacts, 'page-sequence.png') });
    await page.keyboard.press('Escape');
    await page.click('#drop-step');
    await page.waitForFunction(() => window.posesketch.state.results.length > 0 && !window.posesketch.state.results[0].frames);
    check((await page.locator('#steps .step').count()) === 1, "'Remove pose' goes back to one drawing");

    // ---- keyboard, presets, mirror, options, the query ----
    await page.click('button[data-preset="standing"]');
    await settled(page);
    const standing = await sketchJson(page);
    await page.focus('.handle[data-role="left_wrist"]');
    for (let i = 0; i < 6; i++) await page.keyboard.press('ArrowRight');
    const keyed = JSON.parse(await angles(page));
    check(keyed.left_wrist > -60, 'arrow keys turn the focused joint', `left forearm at ${keyed.left_wrist.toFixed(0)}°`);
    const drawingOf = async () => JSON.parse('{' + (await sketchJson(page)).slice(1, -1).replace(/\n/g, '') + '}');
    const turned = await drawingOf();
    await page.click('#mirror');
    const mirrored = await drawingOf();
    const near = (p, q) => Math.abs(p[0] - q[0]) < 2e-3 && Math.abs(p[1] - q[1]) < 2e-3;
    // An asymmetric pose (one forearm raised), so that a mirror doing nothing would show.
    check(near(mirrored.right_wrist, [-turned.left_wrist[0], turned.left_wrist[1]]) &&
      near(mirrored.left_wrist, [-turned.right_wrist[0], turned.right_wrist[1]]), 'mirror swaps left and right',
      `left wrist ${turned.left_wrist} -> right wrist ${mirrored.right_wrist}`);
    await page.keyboard.press('Control+z');
    check(near((await drawingOf()).left_wrist, turned.left_wrist), 'Ctrl+Z takes the mirror back');
    await page.keyboard.press('Control+z');
    check(await sketchJson(page) === standing, 'Ctrl+Z takes a run of key presses back at once');
    await page.click('button[data-preset="t_pose"]');
    const tpose = await drawingOf();
    check(Math.abs(tpose.right_wrist[1] - tpose.right_shoulder[1]) < 1e-6, 'the T-pose preset holds the arms level');
    await page.click('button[data-preset="arms_up"]');
    await page.click('button[data-preset="walking"]');
    await page.click('#reset');
    check(await sketchJson(page) === standing, 'reset goes back to standing');
    await page.selectOption('#rank', 'paper');
    await settled(page);
    const sql = await page.textContent('#sql-text');
    check(sql.includes(`'{"rank":"paper"}'`) && sql.includes('FROM sketch_search('), 'the SQL shows the options chosen');
    check((await page.textContent('#tolerance-value')) === '10°', 'the paper ranking brings its own tolerance');
    await page.fill('#min-frames', '5');
    await page.dispatchEvent('#min-frames', 'change');
    await settled(page);
    const shortest = await page.evaluate(() => Math.min(...window.posesketch.state.results.map((r) => r.frame_count)));
    check(shortest >= 5, 'minimum frames reaches the search', `shortest ${shortest}`);
    await page.selectOption('#rank', 'shape');
    await page.fill('#min-frames', '1');
    await page.dispatchEvent('#min-frames', 'change');
    await page.click('summary:has-text("The query")');
    await settled(page);
    await page.click('#results .card >> nth=0');
    await page.waitForFunction(() => document.getElementById('player').dataset.frame);
    await page.waitForTimeout(400);
    await page.screenshot({ path: path.join(args.artifacts, 'page.png'), fullPage: true });

    // ---- a phone ----
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(overflow <= 0, 'nothing runs off a phone screen sideways', `${overflow}px`);
    await page.screenshot({ path: path.join(args.artifacts, 'page-phone.png'), fullPage: false });

    check(problems.length === 0, 'no script error and no Content-Security-Policy violation', problems.join('; '));
  } finally {
    await browser.close();
    const status = await stopServer(child);
    check(status === 0, 'posesketch-serve stops cleanly on SIGTERM', `exit ${status}`);
    console.log(`${passed} passed, ${failed} failed`);
  }
}

main().then(() => process.exit(failed ? 1 : 0), (e) => {
  console.error(e);
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
});
