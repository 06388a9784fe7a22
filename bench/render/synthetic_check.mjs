// The rendered check's measures on cases whose answer is known (run by
// bench/render_check.sh before the real meshes):
//  * a square and the same square moved by d along its normal, seen head-on
//    and at 75 degrees (grazing; a depth difference along the ray would read
//    d / cos 75 = 3.9 d there): the depth displacement must be d in pixels
//    at the nearest depth either square shows, d * focal / z_min;
//  * a sphere (an icosphere fine enough to stand for it: 81920 faces, its
//    own distance to the sphere under 0.03 px here) and its inscribed
//    icosphere of 320 faces: the largest distance between the two surfaces
//    in pixels at the point's depth, computed here without rendering (dense
//    samples of both visible surfaces, the sphere's distance analytic, the
//    polyhedron's by brute force over its faces);
// each within half a pixel; and an empty frame (the camera looking away)
// must make render.mjs fail, and so must an exception thrown in the page (a
// job with throw_in_page).
//   node synthetic_check.mjs     prints one line per case; exits 1 on a miss
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { triangleDistance2 } from './mesh_distance.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const W = 1024, H = 768, FOV = 60, EYE = 3;  // eye at (0, 0, EYE) looking at the origin
const FOCAL = H / (2 * Math.tan((FOV * Math.PI) / 360));
const TOLERANCE = 0.5;

// vdpm decode's PLY (what render.mjs reads): float positions, int faces, a leaf each.
function writePly(file, positions, indices) {
  const nv = positions.length / 3, nf = indices.length / 3;
  const header = `ply\nformat binary_little_endian 1.0\nelement vertex ${nv}\nproperty float x\nproperty float y\n` +
      `property float z\nelement face ${nf}\nproperty list uchar int vertex_indices\nproperty int leaf\nend_header\n`;
  const body = Buffer.alloc(nv * 12 + nf * 17);
  let at = 0;
  for (const x of positions) at = body.writeFloatLE(x, at);
  for (let f = 0; f < nf; ++f) {
    at = body.writeUInt8(3, at);
    for (let k = 0; k < 3; ++k) at = body.writeInt32LE(indices[3 * f + k], at);
    at = body.writeInt32LE(0, at);
  }
  fs.writeFileSync(file, Buffer.concat([Buffer.from(header), body]));
}

// A square of side 1.6 about the origin, its normal (0, sin a, cos a) toward
// the eye, moved by `offset` along that normal; a grid of 16 x 16 quads.
function square(angle, offset) {
  const n = [0, Math.sin(angle), Math.cos(angle)], v = [0, Math.cos(angle), -Math.sin(angle)];
  const positions = [], indices = [], cells = 16;
  for (let i = 0; i <= cells; ++i)
    for (let j = 0; j <= cells; ++j) {
      const s = -0.8 + (1.6 * i) / cells, t = -0.8 + (1.6 * j) / cells;
      positions.push(s + offset * n[0], t * v[1] + offset * n[1], t * v[2] + offset * n[2]);
    }
  const at = (i, j) => i * (cells + 1) + j;
  for (let i = 0; i < cells; ++i)
    for (let j = 0; j < cells; ++j) indices.push(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1));
  return { positions, indices, n, nearest: EYE - (0.8 * Math.sin(angle) + offset * Math.cos(angle)) };
}

// The unit icosphere: the icosahedron, each face split in four `levels`
// times, new vertices pushed out to the sphere; faces counter-clockwise
// seen from outside.
function icosphere(levels) {
  const t = (1 + Math.sqrt(5)) / 2;
  let vs = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
            [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]].map((p) => p.map((x) => x / Math.hypot(...p)));
  let fs_ = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
             [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
             [8, 6, 7], [9, 8, 1]];
  for (let l = 0; l < levels; ++l) {
    const mid = new Map(), next = [];
    const middle = (a, b) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!mid.has(key)) {
        const p = [0, 1, 2].map((k) => vs[a][k] + vs[b][k]), len = Math.hypot(...p);
        mid.set(key, vs.push(p.map((x) => x / len)) - 1);
      }
      return mid.get(key);
    };
    for (const [a, b, c] of fs_) {
      const ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.push([a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]);
    }
    fs_ = next;
  }
  return { positions: vs.flat(), indices: fs_.flat() };
}

// Largest distance between the unit sphere and the inscribed polyhedron,
// in pixels at the point's depth, over what both frames show: the
// polyhedron's front faces (inside the sphere, so covered in both), and the
// sphere's front cap where the ray from the eye meets the polyhedron.
function sphereExpectation(poly) {
  const nf = poly.indices.length / 3, tri = new Float64Array(nf * 9), planes = [];
  for (let f = 0; f < nf; ++f)
    for (let k = 0; k < 3; ++k)
      for (let j = 0; j < 3; ++j) tri[9 * f + 3 * k + j] = poly.positions[3 * poly.indices[3 * f + k] + j];
  const corner = (f, k) => [tri[9 * f + 3 * k], tri[9 * f + 3 * k + 1], tri[9 * f + 3 * k + 2]];
  for (let f = 0; f < nf; ++f) {
    const [a, b, c] = [0, 1, 2].map((k) => corner(f, k));
    const u = [0, 1, 2].map((k) => b[k] - a[k]), v = [0, 1, 2].map((k) => c[k] - a[k]);
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]], len = Math.hypot(...n);
    planes.push({ n: n.map((x) => x / len), d: (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len, a, b, c });
  }
  let best = 0;
  // Polyhedron to sphere: 1 - |p| on front faces.
  const steps = 40;
  for (const { n, a, b, c } of planes) {
    if (n[2] * EYE - (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) <= 0) continue;
    for (let i = 0; i <= steps; ++i)
      for (let j = 0; i + j <= steps; ++j) {
        const s = i / steps, t = j / steps, r = 1 - s - t;
        const p = [0, 1, 2].map((k) => r * a[k] + s * b[k] + t * c[k]);
        best = Math.max(best, ((1 - Math.hypot(...p)) * FOCAL) / (EYE - p[2]));
      }
  }
  // Sphere to polyhedron: a Fibonacci lattice on the front cap (q.(E - q) > 0).
  const samples = 200000, golden = Math.PI * (3 - Math.sqrt(5));
  for (let i = 0; i < samples; ++i) {
    const z = 1 / EYE + ((1 - 1 / EYE) * (i + 0.5)) / samples, r = Math.sqrt(1 - z * z);
    const q = [r * Math.cos(golden * i), r * Math.sin(golden * i), z];
    // The ray E + t (q - E) meets the convex polyhedron when its slab is not empty.
    const dir = [q[0], q[1], q[2] - EYE];
    let lo = 0, hi = Infinity;
    for (const { n, d } of planes) {
      const at = n[2] * EYE - d, along = n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2];
      if (Math.abs(along) < 1e-15) { if (at > 0) { lo = Infinity; break; } continue; }
      const t = -at / along;
      if (along < 0) lo = Math.max(lo, t);
      else hi = Math.min(hi, t);
    }
    if (!(lo <= hi)) continue;
    let d2 = Infinity;
    for (let f = 0; f < nf; ++f) d2 = Math.min(d2, triangleDistance2(tri, f, q[0], q[1], q[2]));
    best = Math.max(best, (Math.sqrt(d2) * FOCAL) / (EYE - q[2]));
  }
  return best;
}

function render(jobs, dir) {
  const file = path.join(dir, 'jobs.json');
  fs.writeFileSync(file, JSON.stringify(jobs));
  const run = spawnSync(process.execPath, [path.join(here, 'render.mjs'), file], { encoding: 'utf8' });
  return { status: run.status, stderr: run.stderr, results: run.stdout.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l)) };
}

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'vdpm-synthetic-'));
let failed = false;
try {
  const camera = { eye: [0, 0, EYE], target: [0, 0, 0], fov: FOV };
  const cases = [];
  for (const degrees of [0, 75]) {
    const offset = 0.01, a = square((degrees * Math.PI) / 180, 0), b = square((degrees * Math.PI) / 180, offset);
    const name = `square at ${degrees} degrees`;
    writePly(path.join(dir, `${degrees}.a.ply`), a.positions, a.indices);
    writePly(path.join(dir, `${degrees}.b.ply`), b.positions, b.indices);
    cases.push({ name, files: [`${degrees}.a.ply`, `${degrees}.b.ply`], expected: (offset * FOCAL) / Math.min(a.nearest, b.nearest) });
  }
  const sphere = icosphere(6), poly = icosphere(2);
  writePly(path.join(dir, 'sphere.ply'), sphere.positions, sphere.indices);
  writePly(path.join(dir, 'poly.ply'), poly.positions, poly.indices);
  cases.push({ name: 'sphere and its 320-face polyhedron', files: ['sphere.ply', 'poly.ply'], expected: sphereExpectation(poly) });
  const run = render(cases.map((c) => ({ compare: c.files.map((f) => path.join(dir, f)), camera, width: W, height: H })), dir);
  if (run.status !== 0 || run.results.length !== cases.length) {
    console.log(`synthetic: render.mjs failed (exit ${run.status}): ${run.stderr.trim()}`);
    failed = true;
  } else {
    cases.forEach((c, i) => {
      const got = run.results[i].depth_px, ok = Math.abs(got - c.expected) <= TOLERANCE;
      console.log(`synthetic ${c.name}: depth displacement ${got.toFixed(3)} px, expected ${c.expected.toFixed(3)} ` +
                  `(silhouette ${run.results[i].silhouette_px.toFixed(2)} px)  ${ok ? 'ok' : 'FAIL'}`);
      failed ||= !ok;
    });
  }
  const empty = render([{ compare: [path.join(dir, 'sphere.ply'), path.join(dir, 'poly.ply')],
                          camera: { eye: [0, 0, EYE], target: [0, 0, 2 * EYE], fov: FOV }, width: W, height: H }], dir);
  const emptyOk = empty.status === 1 && /empty frame/.test(empty.stderr);
  console.log(`synthetic empty frame: render.mjs exit ${empty.status}  ${emptyOk ? 'ok' : 'FAIL'}`);
  failed ||= !emptyOk;
  // And an exception thrown in the page.
  const thrown = render([{ throw_in_page: 'synthetic page error' }], dir);
  const thrownOk = thrown.status === 1 && /page error: synthetic page error/.test(thrown.stderr);
  console.log(`synthetic page error: render.mjs exit ${thrown.status}  ${thrownOk ? 'ok' : 'FAIL'}`);
  failed ||= !thrownOk;
} finally {
  fs.rmSync(dir, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
