// The page data read, checked and normalised: the JSON block, {columns, rows} tables, the
// trace's columns, the trajectory with its timeline and centre of mass, and the world it ran
// in. Nothing here draws. Format: docs/REPORT.md.

export function isNum(v) { return typeof v === 'number' && Number.isFinite(v); }
export function isVec(v, n) { return Array.isArray(v) && v.length === n && v.every(isNum); }

export function readData() {
  const el = document.getElementById('gaitevo-data');
  if (!el) throw new Error('the page has no data block');
  const text = el.textContent.trim();
  if (/^@@[A-Z_]+@@$/.test(text)) throw new Error('the template was never filled with data');
  const data = JSON.parse(text);
  if (data === null || typeof data !== 'object' || Array.isArray(data)) throw new Error('the data is not a JSON object');
  return data;
}

// A {columns, rows} table checked for shape; returns one array per column.
export function checkTable(t, what) {
  if (!t || !Array.isArray(t.columns) || !Array.isArray(t.rows)) throw new Error(`${what} has no columns and rows`);
  if (t.rows.length === 0) throw new Error(`${what} has no rows`);
  const n = t.columns.length;
  const cols = t.columns.map(() => []);
  t.rows.forEach((row, i) => {
    if (!Array.isArray(row) || row.length !== n) throw new Error(`${what} row ${i + 1} has ${Array.isArray(row) ? row.length : 0} values, expected ${n}`);
    for (let c = 0; c < n; c++) cols[c].push(row[c]);
  });
  return cols;
}

export function findColumn(columns, patterns) {
  for (const p of patterns) {
    const i = columns.findIndex((c) => p.test(c));
    if (i >= 0) return i;
  }
  return -1;
}

// ---------------------------------------------------------------------------------------
// The trace's columns: "time_s", per actuated axis "<axis>_angle_rad" and "<axis>_output",
// foot contacts "<side>_contact" (0/1). Names are matched loosely.
function sideOf(name) {
  if (/^(l|left)[_.]/i.test(name) || /[_.](l|left)$/i.test(name)) return 'L';
  if (/^(r|right)[_.]/i.test(name) || /[_.](r|right)$/i.test(name)) return 'R';
  return null;
}
function baseOf(name) {
  return name.replace(/^(l|left|r|right)[_.]/i, '').replace(/[_.](l|left|r|right)$/i, '');
}

// The angle and output columns of one axis (-1: none), skipping columns already used.
function axisColumns(columns, axis, used) {
  const found = { angle: -1, out: -1, angleUnit: 'rad', axis };
  columns.forEach((c, i) => {
    if (used.has(i) || !c.startsWith(axis)) return;
    const rest = c.slice(axis.length);
    if (/^_(out|output|act|activation)$/.test(rest)) found.out = i;
    else if (/^(_angle|_angle_rad|_rad|_q)?$/.test(rest)) found.angle = i;
    else if (/^(_angle_deg|_deg)$/.test(rest)) { found.angle = i; found.angleUnit = 'deg'; }
  });
  return found;
}

// Joint name -> {L: {angle, out, angleUnit, axis}, R: {...}}.
function jointGroups(columns, axisNames, used) {
  const groups = new Map();
  const names = axisNames && axisNames.length ? axisNames
    : [...new Set(columns.map((c) => c.replace(/_(angle|angle_rad|angle_deg|rad|deg|out|output|target|cmd)$/, '')))]
      .filter((c) => sideOf(c) && !/contact/.test(c));
  for (const axis of names) {
    const cols = axisColumns(columns, axis, used);
    if (cols.angle < 0 && cols.out < 0) continue;
    if (cols.angle >= 0) used.add(cols.angle);
    if (cols.out >= 0) used.add(cols.out);
    const base = baseOf(axis);
    if (!groups.has(base)) groups.set(base, {});
    groups.get(base)[sideOf(axis) || 'L'] = cols;
  }
  return groups;
}

// Side ('L', 'R') -> index of its contact column.
function contactColumns(columns) {
  const contacts = {};
  columns.forEach((c, i) => {
    if (!/contact/i.test(c)) return;
    const s = sideOf(c.replace(/_?(foot_)?contact/i, '').replace(/^_|_$/g, '') || c) || sideOf(c);
    if (s && contacts[s] === undefined) contacts[s] = i;
  });
  return contacts;
}

export function classifyTrace(columns, axisNames) {
  const timeIdx = findColumn(columns, [/^t$/, /^time$/, /^time_s$/, /^t_s$/]);
  const groups = jointGroups(columns, axisNames, new Set([timeIdx]));
  return { timeIdx, groups, contacts: contactColumns(columns) };
}

// ---------------------------------------------------------------------------------------
// The trajectory: bodies with shapes and sizes, frames with time and poses.
export function checkTrajectory(tr) {
  if (!tr || typeof tr !== 'object') throw new Error('the trajectory (body poses per frame) is missing');
  if (!Array.isArray(tr.bodies) || tr.bodies.length === 0) throw new Error('the trajectory lists no bodies');
  if (!Array.isArray(tr.frames) || tr.frames.length === 0) throw new Error('the trajectory has no frames');
  const n = tr.bodies.length;
  tr.bodies.forEach((b, i) => {
    if (!b || !['box', 'capsule', 'sphere'].includes(b.shape)) throw new Error(`body ${i} has no known shape (box, capsule, sphere)`);
    if (!isVec(b.size, 3)) throw new Error(`body ${i} (${b.name}) has no size`);
  });
  tr.frames.forEach((f, k) => {
    if (!f || !isNum(f.t) || !Array.isArray(f.poses) || f.poses.length !== n) {
      throw new Error(`trajectory frame ${k} is malformed (needs t and ${n} poses)`);
    }
    if (!f.poses.every((p) => isVec(p, 7))) throw new Error(`trajectory frame ${k} has a bad pose`);
  });
}

// Frame times: the two frames around a time and the fraction between them.
export function timeline(frames) {
  const last = frames.length - 1;
  // Index of the last frame at or before time t (binary search).
  function index(t) {
    if (t <= frames[0].t) return 0;
    if (t >= frames[last].t) return last;
    let lo = 0; let hi = last;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (frames[mid].t <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  function at(t) {
    const k = index(t);
    const k2 = Math.min(k + 1, last);
    const span = frames[k2].t - frames[k].t;
    const a = span > 0 ? Math.min(1, Math.max(0, (t - frames[k].t) / span)) : 0;
    return { k, k2, a };
  }
  return { t0: frames[0].t, t1: frames[last].t, index, at };
}

export function lerp3(p, q, a) {
  return [p[0] + a * (q[0] - p[0]), p[1] + a * (q[1] - p[1]), p[2] + a * (q[2] - p[2])];
}

// Centre of mass per frame: given, or the mass-weighted mean of the body centres.
export function comPerFrame(tr) {
  return tr.frames.map((f) => {
    if (isVec(f.com, 3)) return f.com;
    let m = 0; const c = [0, 0, 0];
    f.poses.forEach((p, i) => {
      const w = isNum(tr.bodies[i].mass) && tr.bodies[i].mass > 0 ? tr.bodies[i].mass : 1;
      m += w; c[0] += w * p[0]; c[1] += w * p[1]; c[2] += w * p[2];
    });
    return c.map((v) => v / m);
  });
}

// ---------------------------------------------------------------------------------------
// The world: surfaces, static geoms, markers, polylines. One row per geom type: what it
// needs and how it is normalised (a new type is a new row here and in replay/world.js).
function unit(v) {
  const n = Math.hypot(...v);
  return v.map((x) => x / n);
}
const GEOM_TYPES = {
  plane: {
    needs: 'a non-zero normal [x, y, z] and an offset',
    ok: (g) => isVec(g.normal, 3) && Math.hypot(...g.normal) > 1e-9 && isNum(g.offset),
    // Unit normal, the offset scaled with it: the same plane.
    norm: (g) => ({ normal: unit(g.normal), offset: g.offset / Math.hypot(...g.normal) }),
  },
  box: {
    needs: 'pos [x, y, z], a non-zero quat [w, x, y, z] and a positive size [x, y, z]',
    ok: (g) => isVec(g.pos, 3) && isVec(g.quat, 4) && Math.hypot(...g.quat) > 1e-9 && isVec(g.size, 3) && g.size.every((s) => s > 0),
    norm: (g) => ({ pos: g.pos, quat: unit(g.quat), size: g.size }),
  },
  sphere: {
    needs: 'pos [x, y, z] and a positive radius',
    ok: (g) => isVec(g.pos, 3) && isNum(g.radius) && g.radius > 0,
    norm: (g) => ({ pos: g.pos, radius: g.radius }),
  },
};

const role = (x, fallback) => (typeof x.role === 'string' && x.role ? x.role : fallback);

function normGeom(g, i, skipped) {
  const type = g && GEOM_TYPES[g.type];
  if (!type) { skipped.push(`world geom ${i} has no known type (plane, box, sphere)`); return null; }
  if (!type.ok(g)) { skipped.push(`world geom ${i} (${g.type}) needs ${type.needs}`); return null; }
  return { type: g.type, ...type.norm(g), role: role(g, 'ground'), surface: Number.isInteger(g.surface) ? g.surface : 0, index: i };
}
function normMarker(m, i, skipped) {
  if (!m || !isVec(m.pos, 3)) { skipped.push(`world marker ${i} has no pos [x, y, z]`); return null; }
  return { pos: m.pos, radius: isNum(m.radius) && m.radius > 0 ? m.radius : 0.2, label: typeof m.label === 'string' ? m.label : '', index: i };
}
function normPolyline(p, i, skipped) {
  if (!p || !Array.isArray(p.points) || p.points.length < 2 || !p.points.every((q) => isVec(q, 3))) {
    skipped.push(`world polyline ${i} needs two or more points [x, y, z]`);
    return null;
  }
  return { points: p.points, role: role(p, 'course'), index: i };
}
function normList(list, what, norm, skipped) {
  if (list === undefined) return [];
  if (!Array.isArray(list)) { skipped.push(`world ${what} is not a list`); return []; }
  return list.map((x, i) => norm(x, i, skipped)).filter((x) => x !== null);
}

// The world to draw: tr.world normalised, its unusable entries named in `skipped` (the rest
// is still drawn). A trajectory without a world (older JSON) gets a ground plane z = 0.
export function worldOf(tr) {
  const w = tr.world;
  const skipped = [];
  if (w === undefined || w === null || typeof w !== 'object' || Array.isArray(w)) {
    if (w !== undefined && w !== null) skipped.push('the trajectory\'s world is not an object; drawn: a ground plane z = 0');
    const ground = { type: 'plane', normal: [0, 0, 1], offset: 0, role: 'ground', surface: 0, index: 0 };
    return { geoms: [ground], markers: [], polylines: [], fallback: true, skipped };
  }
  return {
    geoms: normList(w.geoms, 'geoms', normGeom, skipped),
    markers: normList(w.markers, 'markers', normMarker, skipped),
    polylines: normList(w.polylines, 'polylines', normPolyline, skipped),
    fallback: false,
    skipped,
  };
}

// The ground under (x, y): the highest of the world's planes that face up there (a plane is
// the boundary of a solid half-space), as its height z and normal; z = 0 and +z without one.
export function groundAt(world, x, y) {
  let best = null;
  for (const g of world.geoms) {
    if (g.type !== 'plane' || g.normal[2] < 0.05) continue;  // walls and ceilings hold nothing up
    const z = (g.offset - g.normal[0] * x - g.normal[1] * y) / g.normal[2];
    if (best === null || z > best.z) best = { z, normal: g.normal };
  }
  return best || { z: 0, normal: [0, 0, 1] };
}

// The point `lift` metres above the ground under (x, y), along the ground's normal.
export function onGround(world, x, y, lift) {
  const g = groundAt(world, x, y);
  return [x + lift * g.normal[0], y + lift * g.normal[1], g.z + lift * g.normal[2]];
}
