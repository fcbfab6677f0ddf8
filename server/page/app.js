// The sketch page: pose a stick figure, watch the motions come up.
//
// Every change of the drawing (a drag, a key, a preset, mirror, undo) asks
// the server's POST /api/search again. At most one search is in flight; a
// change made meanwhile is sent when it returns, so the results follow a
// drag as fast as the server answers (about a millisecond for the search
// itself) and never pile up, and an answer to an older drawing is never
// shown over a newer one. Clicking a result plays its range with the frames
// around it (GET /api/clips/ID/poses), shows the clip, and offers "search
// like this" and the range as BVH.
//
// "Then…" adds the pose that follows (up to three): with two or more the
// page asks POST /api/sequence, each result is one occurrence of the poses
// in order, and playing it shows the whole occurrence.

import { DRAGGABLE, Figure, PRESETS, label, side } from './figure.js';
import { clear, el, escapeText, figureMarkup, overlayOnto, viewBoxOf } from './draw.js';

const PAGE_SIZE = 12;
const MIN_INTERVAL_MS = 16;   // between two searches: no more than a screen shows
const KEY_STEP_DEG = 5;
const MOST_STEPS = 3;
const PART_LABELS = [
  ['right_arm', 'R arm', 'right'], ['left_arm', 'L arm', 'left'],
  ['right_leg', 'R leg', 'right'], ['left_leg', 'L leg', 'left'], ['torso', 'torso', 'centre'],
];

const $ = (id) => document.getElementById(id);

const state = {
  figure: new Figure(),
  steps: null,   // the motion's poses, state.figure among them; set below
  current: 0,
  undo: [],
  offset: 0,
  options: { rank: 'shape', tolerance: null, minFrames: 1, maxGap: 1 },
  selected: null,
  results: [],
};

// What tests and the curious can read, per result list shown: the time
// from the input that made its drawing (the last one the request carried)
// to the frame that shows its results; the time from the oldest input it
// answers (inputs made while a search was in flight wait for it); and where
// the time went (waiting to be sent, the request, the server's part of it,
// drawing the results, the frame).
const timings = [], fromOldest = [], breakdown = [];
window.posesketch = { timings, fromOldest, breakdown, searches: 0, state };

// ---- the drawing ---------------------------------------------------------------

const editor = $('editor');
let dragging = null;   // { role, pointerId, before }

function pushUndo(figure = state.figure) {
  const last = state.undo[state.undo.length - 1];
  if (last && last.equals(figure)) return;
  state.undo.push(figure.clone());
  if (state.undo.length > 100) state.undo.shift();
  $('undo').disabled = false;
}

function setFigure(figure, { undoable = true } = {}) {
  if (undoable) pushUndo();
  state.figure = figure;
  state.steps[state.current] = figure;
  changed();
}

function changed(inputAt = performance.now()) {
  state.steps[state.current] = state.figure;
  renderSteps();
  renderEditor();
  renderQuery();
  state.offset = 0;
  search(inputAt);
}

function editorPoint(event) {
  const m = editor.getScreenCTM();
  if (!m) return null;
  const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(m.inverse());
  return { x: p.x, y: -p.y };
}

function nearestJoint(p, within = 0.3) {
  const joints = state.figure.joints();
  let best = null, bestDistance = within;
  for (const role of DRAGGABLE) {
    const d = Math.hypot(joints[role].x - p.x, joints[role].y - p.y);
    if (d < bestDistance) { best = role; bestDistance = d; }
  }
  return best;
}

function renderEditor() {
  const joints = state.figure.joints();
  let layer = editor.querySelector('.drawing');
  if (!layer) {
    el('line', { x1: -1.3, y1: -0.02, x2: 1.3, y2: -0.02, class: 'ground' }, editor);
    layer = el('g', { class: 'drawing' }, editor);
    const handles = el('g', { class: 'handles' }, editor);
    for (const role of DRAGGABLE) {
      const h = el('circle', {
        r: 0.05, class: `handle ${side(role)}`, tabindex: 0, role: 'slider',
        'aria-label': label(role), 'data-role': role, 'aria-valuemin': -180, 'aria-valuemax': 180,
      }, handles);
      el('title', {}, h).textContent = `${label(role)}: drag, or arrow keys`;
      h.addEventListener('keydown', (e) => turnByKey(e, role));
    }
  }
  layer.innerHTML = figureMarkup(joints, { width: 7, headRadius: 0.085, cls: 'posed' });
  for (const h of editor.querySelectorAll('.handle')) {
    const role = h.dataset.role;
    h.setAttribute('cx', joints[role].x);
    h.setAttribute('cy', -joints[role].y);
    h.setAttribute('aria-valuenow', Math.round(state.figure.angles[role]));
    h.setAttribute('aria-valuetext', `${label(role)} at ${Math.round(state.figure.angles[role])} degrees`);
    h.classList.toggle('active', dragging !== null && dragging.role === role);
  }
}

let keyUndoAt = 0;
// An arrow key moves the joint that way: of the two turns of its bone by a
// step, the one that carries the joint farther in the arrow's direction.
function turnByKey(event, role) {
  const direction = { ArrowUp: [0, 1], ArrowDown: [0, -1], ArrowLeft: [-1, 0], ArrowRight: [1, 0] }[event.key];
  if (!direction) return;
  event.preventDefault();
  const step = (event.shiftKey ? 3 : 1) * KEY_STEP_DEG;
  const before = state.figure.joints()[role];
  const moved = (delta) => {
    const f = state.figure.clone();
    f.turn(role, delta);
    const p = f.joints()[role];
    return { f, gain: (p.x - before.x) * direction[0] + (p.y - before.y) * direction[1] };
  };
  const a = moved(step), b = moved(-step);
  const best = a.gain >= b.gain ? a : b;
  if (best.gain <= 1e-9) return;  // the bone already points that way
  // One undo step for a run of key presses.
  if (performance.now() - keyUndoAt > 800) pushUndo();
  keyUndoAt = performance.now();
  state.figure = best.f;
  changed();
  editor.querySelector(`.handle[data-role="${role}"]`).focus();
}

editor.addEventListener('pointerdown', (event) => {
  const p = editorPoint(event);
  if (!p) return;
  const target = event.target.closest && event.target.closest('.handle');
  const role = target ? target.dataset.role : nearestJoint(p);
  if (!role) return;
  event.preventDefault();
  editor.setPointerCapture(event.pointerId);
  dragging = { role, pointerId: event.pointerId, before: state.figure.clone() };
  editor.classList.add('dragging');
  renderEditor();
});

editor.addEventListener('pointermove', (event) => {
  if (!dragging || event.pointerId !== dragging.pointerId) {
    if (!dragging) editor.classList.toggle('near', !!nearestJoint(editorPoint(event) || { x: 99, y: 99 }));
    return;
  }
  const p = editorPoint(event);
  if (p && state.figure.pointAt(dragging.role, p)) changed(event.timeStamp || performance.now());
});

function endDrag(event) {
  if (!dragging || event.pointerId !== dragging.pointerId) return;
  if (!dragging.before.equals(state.figure)) pushUndo(dragging.before);
  dragging = null;
  editor.classList.remove('dragging');
  renderEditor();
}
editor.addEventListener('pointerup', endDrag);
editor.addEventListener('pointercancel', endDrag);

function undo() {
  const previous = state.undo.pop();
  $('undo').disabled = state.undo.length === 0;
  if (!previous) return;
  state.figure = previous;
  changed();
}

function buildToolbar() {
  const presets = $('presets');
  for (const [name, preset] of Object.entries(PRESETS)) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = preset.label;
    b.dataset.preset = name;
    b.addEventListener('click', () => setFigure(new Figure(preset.angles)));
    presets.appendChild(b);
  }
  $('mirror').addEventListener('click', () => setFigure(state.figure.mirrored()));
  $('undo').addEventListener('click', undo);
  $('reset').addEventListener('click', () => setFigure(new Figure()));
  document.addEventListener('keydown', (e) => {
    const typing = e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement;
    if ((e.ctrlKey || e.metaKey) && e.key === 'z' && !typing) { e.preventDefault(); undo(); }
    else if (e.key === 'Escape') closeDetail();
    else if ((e.key === 'm' || e.key === 'M') && !typing && !e.ctrlKey && !e.metaKey) setFigure(state.figure.mirrored());
  });
}

// ---- the motion: one pose, then the next ------------------------------------------

const sequence = () => state.steps.length > 1;

function renderSteps() {
  const list = $('steps');
  list.innerHTML = state.steps.map((f, i) => {
    const figure = f.sketch();
    return `<li>${i ? '<span class="then-arrow" aria-hidden="true">→</span>' : ''}` +
      `<button type="button" class="step${i === state.current ? ' current' : ''}" data-step="${i}"` +
      ` aria-pressed="${i === state.current}" aria-label="Pose ${i + 1}">` +
      `<svg viewBox="${viewBoxOf([figure], 0.15, 0.8)}" aria-hidden="true">${figureMarkup(figure, { width: 3 })}</svg>` +
      `${i + 1}</button></li>`;
  }).join('');
  $('then').disabled = state.steps.length >= MOST_STEPS;
  $('drop-step').hidden = !sequence();
  $('drawing-title').textContent = sequence() ? `Pose ${state.current + 1} of ${state.steps.length}` : 'Pose the figure';
  $('results-title').textContent = sequence() ? 'Motions: these poses, in order' : 'Motions like it';
}

function selectStep(i) {
  state.current = i;
  state.figure = state.steps[i];
  // Undo belongs to one pose.
  state.undo = [];
  $('undo').disabled = true;
  changed();
}

function buildSteps() {
  state.steps = [state.figure];
  $('steps').addEventListener('click', (e) => {
    const b = e.target.closest('.step');
    if (b) selectStep(Number(b.dataset.step));
  });
  // The next pose starts as a copy of the one before it: change what moves.
  $('then').addEventListener('click', () => {
    if (state.steps.length >= MOST_STEPS) return;
    state.steps.push(state.steps[state.steps.length - 1].clone());
    selectStep(state.steps.length - 1);
  });
  $('drop-step').addEventListener('click', () => {
    if (!sequence()) return;
    state.steps.splice(state.current, 1);
    selectStep(Math.min(state.current, state.steps.length - 1));
  });
}

// ---- options and the query -------------------------------------------------------

function defaultTolerance() {
  return state.options.rank === 'paper' ? 10 : 20;
}

// Only what differs from sketch_search's defaults, as a user would write it.
function searchOptions() {
  const o = {};
  if (state.options.rank !== 'shape') o.rank = state.options.rank;
  if (state.options.tolerance !== null && state.options.tolerance !== defaultTolerance())
    o.tolerance_deg = state.options.tolerance;
  if (state.options.minFrames > 1) o.min_frames = state.options.minFrames;
  if (sequence() && state.options.maxGap !== 1) o.max_gap_s = state.options.maxGap;
  return o;
}

function buildOptions() {
  const tolerance = $('tolerance');
  const show = () => {
    tolerance.value = state.options.tolerance ?? defaultTolerance();
    $('tolerance-value').textContent = `${tolerance.value}°`;
  };
  $('rank').addEventListener('change', (e) => {
    state.options.rank = e.target.value;
    if (state.options.tolerance === defaultTolerance()) state.options.tolerance = null;
    show();
    changed();
  });
  tolerance.addEventListener('input', () => {
    state.options.tolerance = Number(tolerance.value);
    show();
    changed();
  });
  $('min-frames').addEventListener('change', (e) => {
    const n = Math.round(Number(e.target.value));
    state.options.minFrames = Number.isFinite(n) && n >= 1 ? Math.min(n, 100000) : 1;
    e.target.value = state.options.minFrames;
    changed();
  });
  $('max-gap').addEventListener('change', (e) => {
    const s = Number(e.target.value);
    state.options.maxGap = Number.isFinite(s) && s > 0 ? Math.min(s, 60) : 1;
    e.target.value = state.options.maxGap;
    changed();
  });
  show();
  for (const b of document.querySelectorAll('.copy')) {
    b.addEventListener('click', async () => {
      const text = $(b.dataset.copy).textContent;
      try {
        await navigator.clipboard.writeText(text);
        b.textContent = 'Copied';
      } catch {
        const range = document.createRange();
        range.selectNodeContents($(b.dataset.copy));
        const selection = window.getSelection();
        selection.removeAllRanges();
        selection.addRange(range);
        b.textContent = 'Selected: Ctrl+C';
      }
      setTimeout(() => { b.textContent = 'Copy'; }, 1500);
    });
  }
}

function sketchText(sketch) {
  const entries = Object.entries(sketch).map(([role, [x, y]]) => `"${role}": [${x}, ${y}]`);
  const lines = [];
  for (let i = 0; i < entries.length; i += 3) lines.push(entries.slice(i, i + 3).join(', '));
  return '{' + lines.join(',\n ') + '}';
}

function renderQuery() {
  const options = searchOptions();
  const quoted = (text) => `'${text.replace(/'/g, "''")}'`;
  if (sequence()) {
    const json = '[' + state.steps.map((f) => sketchText(f.sketch())).join(',\n ') + ']';
    $('json-text').textContent = json;
    const args = Object.keys(options).length ? `${quoted(json)},\n  ${quoted(JSON.stringify(options))}` : quoted(json);
    $('sql-text').textContent =
      '.load build/posesketch\n' +
      'SELECT s.rank, c.name, s.start_frame, s.end_frame, s.frames, s.score\n' +
      `FROM sketch_sequence(${args}) AS s\n` +
      'JOIN clips AS c USING (clip_id)\n' +
      `ORDER BY s.rank LIMIT ${PAGE_SIZE};`;
    return;
  }
  const json = sketchText(state.figure.sketch());
  $('json-text').textContent = json;
  const args = Object.keys(options).length ? `${quoted(json)},\n                   ${quoted(JSON.stringify(options))}` : quoted(json);
  $('sql-text').textContent =
    '.load build/posesketch\n' +
    'SELECT s.rank, c.name, s.start_frame, s.end_frame, s.matched_parts, s.score, s.best_frame\n' +
    `FROM sketch_search(${args.replace(/\n /g, '\n                    ')}) AS s\n` +
    'JOIN clips AS c USING (clip_id)\n' +
    `ORDER BY s.rank LIMIT ${PAGE_SIZE};`;
}

// ---- searching -----------------------------------------------------------------

let inFlight = false, pending = null, lastSent = 0, sent = 0, shown = 0, timer = 0;

function search(inputAt = performance.now()) {
  pending = { oldestAt: pending ? pending.oldestAt : inputAt, inputAt };
  pump();
}

async function pump() {
  if (inFlight || !pending || timer) return;
  const wait = lastSent + MIN_INTERVAL_MS - performance.now();
  if (wait > 0) {
    timer = setTimeout(() => { timer = 0; pump(); }, wait);
    return;
  }
  const { inputAt, oldestAt } = pending;
  pending = null;
  inFlight = true;
  lastSent = performance.now();
  const seq = ++sent;
  const many = sequence();
  const drawing = many ? state.steps.map((f) => f.sketch()) : state.figure.sketch();
  const body = { [many ? 'sketches' : 'sketch']: drawing, options: searchOptions(), offset: state.offset, count: PAGE_SIZE };
  try {
    const response = await fetch(many ? '/api/sequence' : '/api/search', {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
    });
    const data = await response.json();
    if (seq > shown) {
      shown = seq;
      if (!response.ok) showStatus(data.error || `search failed (${response.status})`, true);
      else renderResults(data, drawing, { inputAt, oldestAt, sentAt: lastSent, answeredAt: performance.now() });
    }
  } catch (error) {
    showStatus(`the server cannot be reached (${error.message})`, true);
  } finally {
    inFlight = false;
    pump();
  }
}

function showStatus(text, error = false) {
  const s = $('status');
  s.textContent = text;
  s.classList.toggle('error', error);
}

function fmt(n, digits = 1) {
  return Number(n).toFixed(digits);
}

function thumbnail(result, drawing) {
  const overlay = overlayOnto(drawing, result.pose);
  return `<svg class="thumb" role="img" aria-label="${escapeText(result.clip)}, frame ${result.best_frame}"` +
    ` viewBox="${viewBoxOf([result.pose, overlay], 0.1, 0.8)}">` +
    figureMarkup(overlay, { width: 6, cls: 'overlay' }) + figureMarkup(result.pose, { width: 3, depth: result.depth }) +
    '</svg>';
}

// A full match says so in one word; a partial one names what matched.
function partChips(result) {
  if (PART_LABELS.every(([name]) => result.parts.includes(name)))
    return '<span class="parts"><span class="chip whole" title="every part of the drawing matches">whole body</span></span>';
  let out = '<span class="parts">';
  for (const [name, text, s] of PART_LABELS)
    if (result.parts.includes(name)) out += `<span class="chip ${s}" title="${text} matches">${text}</span>`;
  return out + `<span class="of">${result.parts.length} of ${PART_LABELS.length}</span></span>`;
}

// What a score means, said where it is shown. A single pose's score in the
// default ranking adds the drawn lengths' mismatch (length_weight_deg) to the
// mean bone angle, so it is not a plain angle; the paper ranking and a
// sequence's poses score by the angles alone.
function scoreMeaning(sequence) {
  if (sequence) return 'the mean angle in degrees between the drawings and their poses; lower is closer';
  if (state.options.rank === 'paper') return 'the mean angle in degrees between the drawn bones and the best frame\'s; lower is closer';
  return 'the mean angle in degrees between the drawn bones and the best frame\'s, with drawn lengths weighed in; lower is closer';
}

// A sequence: each pose with its drawing laid over it, in order.
function sequenceCard(r, drawings) {
  const selected = state.selected && state.selected.clip_id === r.clip_id && state.selected.start_frame === r.start_frame;
  const thumbs = r.frames.map((frame, i) => thumbnail(
    { clip: r.clip, best_frame: frame, pose: r.poses[i], depth: r.depths[i] }, drawings[i])).join('');
  const score = r.score === null ? '–' : `score ${fmt(r.score)}`;
  return `<li><button type="button" class="card${selected ? ' selected' : ''}" data-rank="${r.rank}">` +
    `<span class="thumbs">${thumbs}</span>` +
    '<span class="meta">' +
    `<span class="rank">#${r.rank}</span><span class="clip" title="${escapeText(r.clip)}">${escapeText(r.clip)}</span>` +
    `<span class="frames">frames ${r.frames.join(' → ')}</span>` +
    `<span class="numbers" title="duration of the occurrence · ${escapeText(scoreMeaning(true))}">` +
    `${fmt(r.duration_s, 2)} s · ${score}</span>` +
    `<span class="parts"><span class="of">${r.matched_parts} parts matched over ${r.frames.length} poses</span></span>` +
    '</span></button></li>';
}

function card(r, drawing) {
  const selected = state.selected && state.selected.clip_id === r.clip_id && state.selected.start_frame === r.start_frame;
  const frames = r.start_frame === r.end_frame ? `frame ${r.start_frame}` : `frames ${r.start_frame}–${r.end_frame}`;
  const score = r.score === null ? '–' : `score ${fmt(r.score)}`;
  return `<li><button type="button" class="card${selected ? ' selected' : ''}" data-rank="${r.rank}">` +
    thumbnail(r, drawing) +
    '<span class="meta">' +
    `<span class="rank">#${r.rank}</span><span class="clip" title="${escapeText(r.clip)}">${escapeText(r.clip)}</span>` +
    `<span class="frames">${frames}</span>` +
    `<span class="numbers" title="duration of the range · ${escapeText(scoreMeaning(false))}">` +
    `${fmt(r.duration_s, 2)} s · ${score}</span>` +
    partChips(r) + '</span></button></li>';
}

// The whole list in one piece of markup: drawn on every step of a drag.
function renderResults(data, drawing, times) {
  state.results = data.results;
  const list = $('results');
  const many = Array.isArray(drawing);
  list.innerHTML = data.results.map((r) => (many ? sequenceCard(r, drawing) : card(r, drawing))).join('');
  const from = data.offset + 1, to = data.offset + data.results.length;
  const page = Math.floor(data.offset / PAGE_SIZE) + 1;
  showStatus(data.results.length
    ? `${from}–${to}${data.more ? '' : ' (all)'} · ${fmt(data.took_ms, 1)} ms on the server`
    : many ? 'No clip holds these poses in this order: try a longer time to the next pose, or a wider tolerance.'
      : 'No motion matches this drawing: try a wider tolerance, or fewer minimum frames.');
  $('page').textContent = `Page ${page}`;
  $('prev').disabled = data.offset === 0;
  $('next').disabled = !data.more;
  window.posesketch.searches++;
  list.dataset.seq = String(shown);
  const drawn = performance.now();
  requestAnimationFrame(() => {
    const now = performance.now();
    timings.push(now - times.inputAt);
    fromOldest.push(now - times.oldestAt);
    breakdown.push({
      wait: times.sentAt - times.inputAt, request: times.answeredAt - times.sentAt, server: data.took_ms,
      draw: drawn - times.answeredAt, paint: now - drawn,
    });
  });
}

function buildPager() {
  // One listener for every card, however often the list is drawn again.
  $('results').addEventListener('click', (e) => {
    const c = e.target.closest('.card');
    if (!c) return;
    const r = state.results.find((x) => String(x.rank) === c.dataset.rank);
    if (r) openDetail(r);
  });
  $('prev').addEventListener('click', () => {
    state.offset = Math.max(0, state.offset - PAGE_SIZE);
    search();
  });
  $('next').addEventListener('click', () => {
    state.offset += PAGE_SIZE;
    search();
  });
}

// ---- a result, played ------------------------------------------------------------

const player = { poses: null, index: 0, playing: true, last: 0, raf: 0, result: null };
window.posesketch.player = player;

async function getJson(url) {
  const response = await fetch(url);
  const data = await response.json();
  if (!response.ok) throw new Error(data.error || `${response.status}`);
  return data;
}

// The frames a result marks: a sequence's poses, or a single result's closest frame.
const markedFrames = (result) => result.frames || [result.best_frame];

async function openDetail(result) {
  state.selected = result;
  for (const c of document.querySelectorAll('.card'))
    c.classList.toggle('selected', Number(c.dataset.rank) === result.rank);
  const detail = $('detail');
  detail.hidden = false;
  document.body.classList.add('with-detail');
  $('detail-title').textContent = result.clip;
  $('download').href = `/api/clips/${result.clip_id}/bvh?first=${result.start_frame}&last=${result.end_frame}`;
  $('download').textContent = `Download BVH · frames ${result.start_frame}–${result.end_frame}`;
  player.result = result;
  try {
    const clip = await getJson(`/api/clips/${result.clip_id}`);
    if (player.result !== result) return;
    const around = Math.min(1000, Math.max(10, Math.round(1 / clip.frame_time)));
    const span = result.end_frame - result.start_frame + 1 + 2 * around;
    const step = Math.max(1, Math.ceil(span / 1500));
    const poses = await getJson(`/api/clips/${result.clip_id}/poses?first=${result.start_frame}` +
      `&last=${result.end_frame}&around=${around}&step=${step}&camera=${markedFrames(result)[0]}`);
    if (player.result !== result) return;
    renderFacts(clip, result);
    startPlayer(poses, result);
    // The same stretch as the player, as the paper shows a found segment: a strip of poses.
    $('strip').src = `/api/clips/${result.clip_id}/motion.svg?first=${poses.first}&last=${poses.last}&poses=7`;
    $('strip').alt = `${result.clip}, frames ${poses.first} to ${poses.last}, in seven poses`;
    $('strip-caption').textContent = `Frames ${poses.first}–${poses.last} in seven poses (motion_svg)`;
  } catch (error) {
    showStatus(`cannot show ${result.clip}: ${error.message}`, true);
  }
}

function closeDetail() {
  $('detail').hidden = true;
  document.body.classList.remove('with-detail');
  cancelAnimationFrame(player.raf);
  player.result = null;
  state.selected = null;
  for (const c of document.querySelectorAll('.card.selected')) c.classList.remove('selected');
}

function renderFacts(clip, result) {
  const facts = $('clip-facts');
  clear(facts);
  const add = (term, value) => {
    const dt = document.createElement('dt');
    dt.textContent = term;
    const dd = document.createElement('dd');
    dd.textContent = value;
    facts.append(dt, dd);
  };
  const span = `frames ${result.start_frame}–${result.end_frame} (${fmt(result.start_s, 2)}–${fmt(result.start_s + result.duration_s, 2)} s)`;
  if (result.frames) {
    add('Found', `${span}, the poses at ${result.frames.join(', ')}`);
    add('Matched', `${result.matched_parts} parts over ${result.frames.length} poses`);
  } else {
    add('Found', `${span}, closest at ${result.best_frame}`);
    add('Matched', result.parts.length === PART_LABELS.length ? 'the whole body'
      : result.parts.map((p) => p.replace('_', ' ')).join(', ') || 'nothing');
  }
  add('Score', result.score === null ? '–' : `${fmt(result.score)}: ${scoreMeaning(Boolean(result.frames))}`);
  add('Clip', `${clip.frame_count.toLocaleString('en')} frames at ${fmt(clip.fps, 0)} fps, ${fmt(clip.duration_s, 1)} s`);
  add('Skeleton', `${clip.skeleton.joints} joints, ${clip.skeleton.up_axis.toUpperCase()} up`);
  add('File', clip.source_path);
}

function playerFigure(flat, joints) {
  const out = {}, depth = {};
  joints.forEach((role, i) => {
    out[role] = { x: flat[3 * i], y: flat[3 * i + 1] };
    depth[role] = flat[3 * i + 2];
  });
  return { joints: out, depth };
}

function startPlayer(data, result) {
  cancelAnimationFrame(player.raf);
  const figures = data.poses.map((flat) => playerFigure(flat, data.joints));
  player.poses = { data, figures };
  player.floor = Infinity;
  for (const f of figures) player.floor = Math.min(player.floor, f.joints.left_ankle.y, f.joints.right_ankle.y);
  player.index = Math.max(0, data.frames.indexOf(result.start_frame));
  player.playing = true;
  player.last = performance.now();
  const svg = $('player');
  svg.setAttribute('viewBox', viewBoxOf(figures.map((f) => f.joints), 0.08, 1.25));
  const scrub = $('scrub');
  scrub.max = String(figures.length - 1);
  const total = data.last - data.first + 1;
  const found = $('timeline').querySelector('.found');
  found.style.left = `${(100 * (data.range.first - data.first)) / total}%`;
  found.style.width = `${(100 * (data.range.last - data.range.first + 1)) / total}%`;
  // One marker per pose of a sequence, one for a single result's closest frame.
  const timeline = $('timeline');
  for (const extra of timeline.querySelectorAll('.best.pose')) extra.remove();
  markedFrames(result).forEach((frame, i) => {
    let mark = timeline.querySelector('.best');
    if (i > 0) {
      mark = document.createElement('span');
      mark.className = 'best pose';
      timeline.insertBefore(mark, timeline.querySelector('.cursor'));
    }
    mark.style.left = `${(100 * (frame - data.first + 0.5)) / total}%`;
  });
  $('play').textContent = '❚❚';
  $('play').setAttribute('aria-label', 'Pause');
  drawPlayerFrame();
  const tick = (now) => {
    if (player.playing && player.poses) {
      const perPose = data.frame_time * data.step * 1000;
      const advance = Math.floor((now - player.last) / perPose);
      if (advance > 0) {
        player.index = (player.index + advance) % figures.length;
        player.last += advance * perPose;
        drawPlayerFrame();
      }
    }
    player.raf = requestAnimationFrame(tick);
  };
  player.raf = requestAnimationFrame(tick);
}

function drawPlayerFrame() {
  const { data, figures } = player.poses;
  const svg = $('player');
  const box = svg.viewBox.baseVal;
  const frame = data.frames[player.index];
  const inside = frame >= data.range.first && frame <= data.range.last;
  const f = figures[player.index];
  svg.innerHTML = `<line x1="${box.x}" y1="${-player.floor}" x2="${box.x + box.width}" y2="${-player.floor}" class="ground"/>` +
    figureMarkup(f.joints, { width: 5, depth: f.depth, cls: inside ? 'found' : 'context' });
  $('scrub').value = String(player.index);
  const marked = markedFrames(player.result).indexOf(frame);
  const mark = marked < 0 ? '' : player.result.frames ? ` · pose ${marked + 1}` : ' · closest';
  $('frame-label').textContent = `frame ${frame}${mark}${inside ? '' : ' · around'}`;
  $('player').dataset.frame = String(frame);
  const total = data.last - data.first + 1;
  $('timeline').querySelector('.cursor').style.left = `${(100 * (frame - data.first + 0.5)) / total}%`;
}

function buildPlayer() {
  $('play').addEventListener('click', () => {
    player.playing = !player.playing;
    player.last = performance.now();
    $('play').textContent = player.playing ? '❚❚' : '▶';
    $('play').setAttribute('aria-label', player.playing ? 'Pause' : 'Play');
  });
  $('scrub').addEventListener('input', (e) => {
    if (!player.poses) return;
    player.playing = false;
    $('play').textContent = '▶';
    $('play').setAttribute('aria-label', 'Play');
    player.index = Number(e.target.value);
    drawPlayerFrame();
  });
  $('close-detail').addEventListener('click', closeDetail);
  $('like-this').addEventListener('click', () => {
    if (!state.selected) return;
    if (state.selected.poses) {
      // Every pose of the occurrence, as the motion's drawings.
      state.steps = state.selected.poses.map((joints) => Figure.fromJoints(joints));
      selectStep(0);
      return;
    }
    setFigure(Figure.fromJoints(state.selected.pose));
  });
}

// ---- start -----------------------------------------------------------------------

async function start() {
  // On a phone the results come right below the figure: the options fold away.
  if (window.matchMedia('(max-width: 760px)').matches) document.querySelector('details.options').open = false;
  buildSteps();
  buildToolbar();
  buildOptions();
  buildPager();
  buildPlayer();
  changed();
  try {
    const info = await getJson('/api/info');
    $('database').textContent = `${info.clips.toLocaleString('en')} clips · ${info.frames.toLocaleString('en')} frames`;
  } catch (error) {
    $('database').textContent = `cannot reach the server: ${error.message}`;
  }
}

start();

