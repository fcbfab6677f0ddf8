// The articulated stick figure the page poses: the fifteen joints of a
// sketch (METHOD §4: x to the viewer's right, y up; the figure faces the
// viewer, so its left side is on the viewer's right), joined by bones of
// fixed lengths. A pose is the direction of every bone (degrees,
// counter-clockwise from the viewer's right); turning a bone turns every bone
// below it by as much, so dragging an elbow carries the wrist, and bending
// the torso carries the head and both arms.

export const ROLES = [
  'pelvis', 'neck', 'head',
  'right_shoulder', 'right_elbow', 'right_wrist',
  'left_shoulder', 'left_elbow', 'left_wrist',
  'right_hip', 'right_knee', 'right_ankle',
  'left_hip', 'left_knee', 'left_ankle',
];

// Each joint but the pelvis hangs from its parent at the end of a bone of this
// length (figure units: about a tenth of a person's height).
export const BONES = {
  neck: { parent: 'pelvis', length: 0.56 },
  head: { parent: 'neck', length: 0.26 },
  right_shoulder: { parent: 'neck', length: 0.19 },
  right_elbow: { parent: 'right_shoulder', length: 0.3 },
  right_wrist: { parent: 'right_elbow', length: 0.27 },
  left_shoulder: { parent: 'neck', length: 0.19 },
  left_elbow: { parent: 'left_shoulder', length: 0.3 },
  left_wrist: { parent: 'left_elbow', length: 0.27 },
  right_hip: { parent: 'pelvis', length: 0.11 },
  right_knee: { parent: 'right_hip', length: 0.46 },
  right_ankle: { parent: 'right_knee', length: 0.45 },
  left_hip: { parent: 'pelvis', length: 0.11 },
  left_knee: { parent: 'left_hip', length: 0.46 },
  left_ankle: { parent: 'left_knee', length: 0.45 },
};

// Joints a user turns by dragging. Shoulders and hips turn with the torso
// and the pelvis: a drawing's search never reads their direction.
export const DRAGGABLE = ['head', 'neck', 'right_elbow', 'right_wrist', 'left_elbow', 'left_wrist',
  'right_knee', 'right_ankle', 'left_knee', 'left_ankle'];

export const PELVIS = { x: 0, y: 1 };

export const CHILDREN = {};
for (const role of ROLES) CHILDREN[role] = [];
for (const [role, bone] of Object.entries(BONES)) CHILDREN[bone.parent].push(role);

export function side(role) {
  if (role.startsWith('right_')) return 'right';
  if (role.startsWith('left_')) return 'left';
  return 'centre';
}

export function label(role) {
  return role.replace('_', ' ');
}

export function mirrorRole(role) {
  if (role.startsWith('right_')) return 'left_' + role.slice(6);
  if (role.startsWith('left_')) return 'right_' + role.slice(5);
  return role;
}

// Bone directions of a pose by the joint each bone ends at, in degrees.
function pose(angles) {
  return { ...angles };
}

// Hanging arms a little away from the body, legs straight.
const STANDING = pose({
  neck: 90, head: 90,
  right_shoulder: 180, right_elbow: -100, right_wrist: -96,
  left_shoulder: 0, left_elbow: -80, left_wrist: -84,
  right_hip: 180, right_knee: -92, right_ankle: -91,
  left_hip: 0, left_knee: -88, left_ankle: -89,
});

export const PRESETS = {
  standing: { label: 'Standing', angles: STANDING },
  t_pose: {
    label: 'T-pose',
    angles: pose({ ...STANDING, right_elbow: 180, right_wrist: 180, left_elbow: 0, left_wrist: 0 }),
  },
  arms_up: {
    label: 'Arms up',
    angles: pose({ ...STANDING, right_elbow: 112, right_wrist: 100, left_elbow: 68, left_wrist: 80 }),
  },
  // Seen from the front a stride keeps its limbs near the vertical: the
  // swinging arm's forearm and the stepping leg's shin lean out a little.
  walking: {
    label: 'Walking stride',
    angles: pose({
      ...STANDING,
      right_elbow: -98, right_wrist: -70, left_elbow: -84, left_wrist: -92,
      right_knee: -97, right_ankle: -80, left_knee: -86, left_ankle: -91,
    }),
  },
};

export function normalise(degrees) {
  let d = degrees % 360;
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

export class Figure {
  constructor(angles = PRESETS.standing.angles) {
    this.angles = { ...angles };
  }

  clone() {
    return new Figure(this.angles);
  }

  // Joint positions, from the pelvis out.
  joints() {
    const at = { pelvis: { ...PELVIS } };
    const place = (role) => {
      for (const child of CHILDREN[role]) {
        const a = (this.angles[child] * Math.PI) / 180;
        const l = BONES[child].length;
        at[child] = { x: at[role].x + l * Math.cos(a), y: at[role].y + l * Math.sin(a) };
        place(child);
      }
    };
    place('pelvis');
    return at;
  }

  // Turns the bone ending at `role` (and everything below it) by `delta` degrees.
  turn(role, delta) {
    const visit = (r) => {
      this.angles[r] = normalise(this.angles[r] + delta);
      for (const child of CHILDREN[r]) visit(child);
    };
    visit(role);
  }

  // Points the bone ending at `role` at `point`, carrying the joints below.
  pointAt(role, point) {
    const parent = this.joints()[BONES[role].parent];
    const dx = point.x - parent.x, dy = point.y - parent.y;
    if (Math.hypot(dx, dy) < 1e-6) return false;
    const angle = (Math.atan2(dy, dx) * 180) / Math.PI;
    const delta = normalise(angle - this.angles[role]);
    if (Math.abs(delta) < 1e-9) return false;
    this.turn(role, delta);
    return true;
  }

  // METHOD §7's mirror: left and right swapped, x negated.
  mirrored() {
    const out = {};
    for (const role of Object.keys(BONES)) out[role] = normalise(180 - this.angles[mirrorRole(role)]);
    return new Figure(out);
  }

  // Every bone pointed as the same bone of a drawing (the joints of a
  // found pose, say): the directions are what a search compares; the
  // lengths stay this figure's.
  static fromJoints(joints) {
    const angles = { ...PRESETS.standing.angles };
    for (const [role, bone] of Object.entries(BONES)) {
      const a = joints[bone.parent], b = joints[role];
      if (!a || !b) continue;
      const dx = b[0] - a[0], dy = b[1] - a[1];
      if (Math.hypot(dx, dy) > 1e-9) angles[role] = (Math.atan2(dy, dx) * 180) / Math.PI;
    }
    return new Figure(angles);
  }

  // The drawing as sketch_search reads it: {"pelvis": [x, y], ...}, y up.
  sketch(decimals = 3) {
    const joints = this.joints();
    const out = {};
    const k = 10 ** decimals;
    for (const role of ROLES) {
      out[role] = [Math.round(joints[role].x * k) / k || 0, Math.round(joints[role].y * k) / k || 0];
    }
    return out;
  }

  equals(other) {
    return Object.keys(BONES).every((r) => Math.abs(normalise(this.angles[r] - other.angles[r])) < 1e-9);
  }
}
