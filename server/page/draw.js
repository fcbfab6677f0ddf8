// Stick figures as SVG, drawn the way pose_svg draws them (core/figure_svg.h),
// so that the page, the pictures of SQL and the query read alike: the
// performer's right limbs orange, the left blue, the centre line and the
// lines to hips and shoulders grey, the head a ring, a drawing laid over a
// pose in green. Lines farther from the viewer are drawn first and fainter.
// Joints come as {role: [x, y]} or {role: {x, y}}, y up.

const NS = 'http://www.w3.org/2000/svg';

// [from, to, kind]: kind "bone" for the ten bones a search compares, "link"
// for the lines to shoulders and hips.
export const STROKES = [
  ['pelvis', 'neck', 'bone'], ['neck', 'head', 'bone'],
  ['neck', 'right_shoulder', 'link'], ['neck', 'left_shoulder', 'link'],
  ['pelvis', 'right_hip', 'link'], ['pelvis', 'left_hip', 'link'],
  ['right_shoulder', 'right_elbow', 'bone'], ['right_elbow', 'right_wrist', 'bone'],
  ['left_shoulder', 'left_elbow', 'bone'], ['left_elbow', 'left_wrist', 'bone'],
  ['right_hip', 'right_knee', 'bone'], ['right_knee', 'right_ankle', 'bone'],
  ['left_hip', 'left_knee', 'bone'], ['left_knee', 'left_ankle', 'bone'],
];

export function el(tag, attrs = {}, parent = null) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (parent) parent.appendChild(e);
  return e;
}

export function point(p) {
  return Array.isArray(p) ? { x: p[0], y: p[1] } : p;
}

function sideOf(from, to) {
  const role = to.startsWith('right_') || to.startsWith('left_') ? to : from;
  if (to.endsWith('_shoulder') || to.endsWith('_hip')) return 'centre';
  return role.startsWith('right_') ? 'right' : role.startsWith('left_') ? 'left' : 'centre';
}

// The box around some figures' joints, with a margin, as an SVG viewBox
// (y flipped: SVG's y grows down the page).
export function viewBoxOf(figures, margin = 0.12, aspect = null) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const joints of figures)
    for (const p of Object.values(joints)) {
      const q = point(p);
      x0 = Math.min(x0, q.x); x1 = Math.max(x1, q.x);
      y0 = Math.min(y0, q.y); y1 = Math.max(y1, q.y);
    }
  if (!Number.isFinite(x0)) return '-1 -2 2 2';
  let w = x1 - x0, h = y1 - y0;
  const size = Math.max(w, h, 1e-6);
  const m = size * margin;
  x0 -= m; y0 -= m; w += 2 * m; h += 2 * m;
  if (aspect) {  // width / height of the box the picture fills
    if (w / h < aspect) { x0 -= (h * aspect - w) / 2; w = h * aspect; }
    else { y0 -= (w / aspect - h) / 2; h = w / aspect; }
  }
  return `${x0} ${-(y0 + h)} ${w} ${h}`;
}

// A drawing moved and scaled onto a pose, as pose_svg lays its "sketch"
// over a frame: its pelvis on the pose's, its drawn bones as long in all as
// the pose's same bones.
export function overlayOnto(drawing, pose) {
  let drawn = 0, posed = 0;
  for (const [from, to] of STROKES) {
    if (!drawing[from] || !drawing[to] || !pose[from] || !pose[to]) continue;
    const a = point(drawing[from]), b = point(drawing[to]), c = point(pose[from]), d = point(pose[to]);
    drawn += Math.hypot(b.x - a.x, b.y - a.y);
    posed += Math.hypot(d.x - c.x, d.y - c.y);
  }
  const k = drawn > 0 ? posed / drawn : 1;
  const o = point(drawing.pelvis), p = point(pose.pelvis);
  const out = {};
  for (const [role, q] of Object.entries(drawing)) {
    const r = point(q);
    out[role] = { x: p.x + (r.x - o.x) * k, y: p.y + (r.y - o.y) * k };
  }
  return out;
}

// The SVG markup of one figure, a <g> to set as some element's innerHTML
// (one parse by the browser instead of an element at a time: a page of
// results is drawn on every step of a drag). options: width (px), depth
// ({role: toward the viewer}), headRadius (figure units; 0.3 of the head
// bone when not given), cls (extra class on the group).
export function figureMarkup(joints, options = {}) {
  const width = options.width || 3;
  const depth = options.depth || null;
  const items = [];
  for (const [from, to, kind] of STROKES) {
    if (!joints[from] || !joints[to]) continue;
    const d = depth ? (depth[from] + depth[to]) / 2 : 0;
    items.push({ from, to, kind, d });
  }
  if (depth) items.sort((a, b) => a.d - b.d);  // far to near
  let farthest = 0;
  for (const it of items) farthest = Math.min(farthest, it.d);
  const n = (v) => (Math.round(v * 1e4) / 1e4).toString();
  let out = `<g class="figure ${options.cls || ''}">`;
  for (const it of items) {
    const a = point(joints[it.from]), b = point(joints[it.to]);
    // The farthest line at 40%, the pelvis's depth and nearer at full strength.
    const opacity = depth && farthest < 0 && it.d < 0 ? ` stroke-opacity="${(1 - (0.6 * it.d) / farthest).toFixed(2)}"` : '';
    out += `<line x1="${n(a.x)}" y1="${n(-a.y)}" x2="${n(b.x)}" y2="${n(-b.y)}" class="${it.kind} ${sideOf(it.from, it.to)}"` +
      ` stroke-width="${it.kind === 'link' ? width * 0.6 : width}" vector-effect="non-scaling-stroke"` +
      ` stroke-linecap="round" data-from="${it.from}" data-to="${it.to}"${opacity}/>`;
  }
  if (joints.head) {
    const h = point(joints.head);
    const k = joints.neck ? point(joints.neck) : h;
    const r = options.headRadius || Math.max(0.3 * Math.hypot(h.x - k.x, h.y - k.y), 1e-3);
    out += `<circle cx="${n(h.x)}" cy="${n(-h.y)}" r="${n(r)}" class="head" stroke-width="${width * 0.8}"` +
      ' vector-effect="non-scaling-stroke"/>';
  }
  return out + '</g>';
}

// Text for markup: a clip's name, say.
export function escapeText(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
}

export function clear(node) {
  while (node.firstChild) node.removeChild(node.firstChild);
}
