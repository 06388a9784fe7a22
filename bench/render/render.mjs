// Renders meshes that `vdpm decode` wrote (binary PLY with a per-face leaf)
// in headless Chromium with three.js (software WebGL through SwiftShader).
//
//   node render.mjs JOBS.json
//
// JOBS.json is a list of jobs, each one of:
//   {"picture": OUT.png, "meshes": [PLY, ...], "camera": CAMERA, "width": W, "height": H}
//       the meshes side by side (one panel each), faces coloured by leaf;
//   {"compare": [FULL.ply, SELECTION.ply], "camera": CAMERA, "width": W, "height": H}
//       prints one JSON line of two measures of how far the selection's
//       surface lies from the full resolution's on screen:
//       * silhouette_px: the largest distance in pixels from a pixel covered
//         by one frame and not the other to the other's silhouette
//         (pixels_differing counts those pixels);
//       * depth_px, the depth criterion: for each pixel covered in both
//         frames, the surface point each frame shows there (its view-space
//         depth unprojected through the pixel's centre) and that point's
//         Euclidean distance to the other frame's whole mesh (exact, to
//         the nearest point of any face: mesh_distance.mjs), in pixels at
//         the point's depth z (distance * focal / z, focal = H / (2
//         tan(fov / 2)), the pixels a displacement across the view ray at
//         that depth covers); the largest over both frames' points
//         (depth_full_to_selection_px, depth_selection_to_full_px). It is
//         the two-sided distance that format 2's error bounds hold
//         (spec/vdpm-format-v2.md section 8), seen where it is seen, so a
//         surface at a grazing angle counts its offset, not the longer
//         depth difference along the ray (offset / cos(angle)), and the
//         screen-space rule's projection of the bound holds it to about P.
//         Also: unprojection_px, the same distance to the point's own mesh
//         (the measure's own error: rasterization and float depth, ~0.04
//         px); depth_worst (where depth_px was found: frame, leaf, pixel,
//         depth); depth_by_leaf (each leaf's largest, both ways, largest
//         first). synthetic_check.mjs verifies the measure on a plane moved
//         along its normal and a sphere against an inscribed polyhedron.
// CAMERA: {"eye": [x,y,z], "target": [x,y,z], "up": [x,y,z], "fov": degrees},
// or {"direction": [x,y,z], "radii": r, "fov": degrees}: the eye r radii
// from the centre of the first mesh's bounding box along the direction (the
// radius: the farthest vertex from that centre), looking at the centre.
//
//   node render.mjs --eye MESH.ply X,Y,Z RADII
//
// prints that eye and the centre as "EX,EY,EZ CX,CY,CZ" (for vdpm plan --eye).
// Exits 1 on a page error or an empty frame.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { triangleTree, nearestFace } from './mesh_distance.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));

// Typed arrays cross into and out of the page as base64 text: playwright's
// serialization of plain arrays of millions of numbers takes minutes.
const toBase64 = (a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength).toString('base64');
const forPage = (m) => ({ positions: toBase64(m.positions), indices: toBase64(m.indices), leaves: toBase64(m.leaves) });
const fromBase64 = (s, Type) => {
  const b = Buffer.from(s, 'base64');
  return new Type(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
};

// Our own PLY output (codec/io/mesh_io.cc): binary little endian, vertices of
// three floats, faces as a uchar count 3, three ints, then an int leaf.
function readPly(file) {
  const buf = fs.readFileSync(file);
  const end = buf.indexOf('end_header\n');
  if (end < 0) throw new Error(`${file}: not a PLY file`);
  const header = buf.subarray(0, end).toString();
  const count = (name) => Number((header.match(new RegExp(`element ${name} (\\d+)`)) || [])[1]);
  const nv = count('vertex'), nf = count('face');
  if (!header.includes('binary_little_endian') || !(nv >= 0) || !(nf >= 0)) throw new Error(`${file}: not vdpm's binary PLY`);
  const hasLeaf = /property int leaf/.test(header);
  let at = end + 'end_header\n'.length;
  const positions = new Float32Array(nv * 3);
  for (let i = 0; i < nv * 3; ++i, at += 4) positions[i] = buf.readFloatLE(at);
  const indices = new Uint32Array(nf * 3), leaves = new Uint32Array(nf);
  for (let f = 0; f < nf; ++f) {
    if (buf[at] !== 3) throw new Error(`${file}: face ${f} is not a triangle`);
    at += 1;
    for (let k = 0; k < 3; ++k, at += 4) indices[3 * f + k] = buf.readUInt32LE(at);
    if (hasLeaf) { leaves[f] = buf.readUInt32LE(at); at += 4; }
  }
  return { positions, indices, leaves };
}

const page_html = `<!doctype html><html><body style="margin:0;background:#fff">
<script type="module">
import * as THREE from '/three.module.js';
window.THREE = THREE;
window.ready = true;
</script></body></html>`;

// In the page: builds a three.js mesh (non-indexed, so faces take flat colours).
function pageCode() {
  const THREE = window.THREE;
  const palette = (leaf) => {
    // Distinct, stable colours per leaf: golden-angle hues.
    const c = new THREE.Color();
    c.setHSL((leaf * 0.61803398875) % 1, 0.55, 0.6);
    return c;
  };
  const fromBase64 = (text, Type) => {
    const bin = atob(text), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  };
  window.toBase64 = (a) => {
    const bytes = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
    let bin = '';
    for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    return btoa(bin);
  };
  window.fromPage = (m) => ({ positions: fromBase64(m.positions, Float32Array), indices: fromBase64(m.indices, Uint32Array),
                              leaves: fromBase64(m.leaves, Uint32Array) });
  window.buildMesh = (m, mode) => {
    const nf = m.indices.length / 3;
    const pos = new Float32Array(nf * 9), col = new Float32Array(nf * 9);
    for (let f = 0; f < nf; ++f) {
      const c = mode === 'mask' ? new THREE.Color(1, 1, 1) : palette(m.leaves[f]);
      for (let k = 0; k < 3; ++k) {
        const v = m.indices[3 * f + k];
        for (let j = 0; j < 3; ++j) pos[9 * f + 3 * k + j] = m.positions[3 * v + j];
        col[9 * f + 3 * k] = c.r; col[9 * f + 3 * k + 1] = c.g; col[9 * f + 3 * k + 2] = c.b;
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    if (mode === 'mask') {
      const leaf = new Float32Array(nf * 3);
      for (let f = 0; f < nf; ++f) leaf[3 * f] = leaf[3 * f + 1] = leaf[3 * f + 2] = m.leaves[f];
      g.setAttribute('leaf', new THREE.BufferAttribute(leaf, 1));
    }
    g.computeVertexNormals();
    const material = mode === 'mask' ? new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.FrontSide })
                                     : new THREE.MeshLambertMaterial({ vertexColors: true, flatShading: true });
    return new THREE.Mesh(g, material);
  };
  window.makeCamera = (cam, aspect) => {
    const c = new THREE.PerspectiveCamera(cam.fov, aspect, 1e-3, 1e3);
    c.position.set(...cam.eye);
    c.up.set(...(cam.up || [0, 1, 0]));
    c.lookAt(new THREE.Vector3(...cam.target));
    const d = c.position.distanceTo(new THREE.Vector3(...cam.target));
    c.near = d / 100; c.far = d * 100;
    c.updateProjectionMatrix();
    return c;
  };
  window.picture = (meshText, cam, w, h) => {
    const meshes = meshText.map(window.fromPage);
    const canvas = document.createElement('canvas');
    document.body.appendChild(canvas);
    const r = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    r.setSize(w * meshes.length, h, false);
    r.setScissorTest(true);
    r.setClearColor(0xffffff, 1);
    meshes.forEach((m, i) => {
      const scene = new THREE.Scene();
      scene.add(new THREE.AmbientLight(0xffffff, 0.55));
      const camera = window.makeCamera(cam, w / h);
      const light = new THREE.DirectionalLight(0xffffff, 1.6);
      light.position.copy(camera.position);
      scene.add(light);
      scene.add(window.buildMesh(m, 'leaf'));
      r.setViewport(i * w, 0, w, h);
      r.setScissor(i * w, 0, w, h);
      r.render(scene, camera);
    });
    return canvas.toDataURL('image/png');
  };
  // Coverage, depth and leaf of one mesh: view-space depth per pixel
  // (Infinity where empty) and the leaf of the face seen there.
  const depthOf = (m, cam, w, h) => {
    const r = new THREE.WebGLRenderer({ antialias: false });
    r.setSize(w, h, false);
    const target = new THREE.WebGLRenderTarget(w, h, { type: THREE.FloatType });
    const scene = new THREE.Scene();
    const camera = window.makeCamera(cam, w / h);
    const mesh = window.buildMesh(m, 'mask');
    // Eye depth as the colour: view-space depth, exact enough in floats.
    mesh.material = new THREE.ShaderMaterial({
      vertexShader: 'attribute float leaf; varying float vDepth; varying float vLeaf; void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vDepth = -p.z; vLeaf = leaf; gl_Position = projectionMatrix * p; }',
      fragmentShader: 'varying float vDepth; varying float vLeaf; void main() { gl_FragColor = vec4(vDepth, 1.0, vLeaf, 1.0); }',
      side: THREE.FrontSide,
    });
    scene.add(mesh);
    r.setRenderTarget(target);
    r.setClearColor(0x000000, 0);
    r.clear();
    r.render(scene, camera);
    const px = new Float32Array(w * h * 4);
    r.readRenderTargetPixels(target, 0, 0, w, h, px);
    const depth = new Float32Array(w * h), leaf = new Float32Array(w * h);
    for (let i = 0; i < w * h; ++i) {
      depth[i] = px[4 * i + 1] > 0.5 ? px[4 * i] : Infinity;
      leaf[i] = Math.round(px[4 * i + 2]);
    }
    r.dispose();
    return { depth, leaf, camera };
  };
  // Distance in pixels from every pixel to the nearest covered pixel of `d`
  // (two-pass chamfer, 3-4 weights / 3: within 8% of Euclidean).
  const distanceTo = (d, w, h) => {
    const dist = new Float32Array(w * h);
    for (let i = 0; i < w * h; ++i) dist[i] = Number.isFinite(d[i]) ? 0 : 1e9;
    const a = 1, b = 4 / 3;
    for (let y = 0; y < h; ++y) for (let x = 0; x < w; ++x) {
      const i = y * w + x;
      if (x > 0) dist[i] = Math.min(dist[i], dist[i - 1] + a);
      if (y > 0) {
        dist[i] = Math.min(dist[i], dist[i - w] + a);
        if (x > 0) dist[i] = Math.min(dist[i], dist[i - w - 1] + b);
        if (x + 1 < w) dist[i] = Math.min(dist[i], dist[i - w + 1] + b);
      }
    }
    for (let y = h - 1; y >= 0; --y) for (let x = w - 1; x >= 0; --x) {
      const i = y * w + x;
      if (x + 1 < w) dist[i] = Math.min(dist[i], dist[i + 1] + a);
      if (y + 1 < h) {
        dist[i] = Math.min(dist[i], dist[i + w] + a);
        if (x + 1 < w) dist[i] = Math.min(dist[i], dist[i + w + 1] + b);
        if (x > 0) dist[i] = Math.min(dist[i], dist[i + w - 1] + b);
      }
    }
    return dist;
  };
  // Both frames' coverage, the silhouette's displacement, and for each
  // pixel covered in both the surface point each frame shows there
  // (unprojected from its depth through the pixel's centre, model units),
  // its depth and its leaf; render.mjs measures those points' distances to
  // the other mesh outside the page.
  window.compare = (fullText, selText, cam, w, h) => {
    const full = window.fromPage(fullText), sel = window.fromPage(selText);
    const A = depthOf(full, cam, w, h), B = depthOf(sel, cam, w, h);
    const a = A.depth, b = B.depth;
    const toA = distanceTo(a, w, h), toB = distanceTo(b, w, h);
    let covered = 0, only = 0, silhouette = 0;
    const tanHalf = Math.tan((cam.fov * Math.PI) / 360), aspect = w / h;
    const world = A.camera.matrixWorld, p = new THREE.Vector3();
    let both = 0;
    for (let i = 0; i < w * h; ++i) both += Number.isFinite(a[i]) && Number.isFinite(b[i]);
    const frame = () => ({ points: new Float64Array(3 * both), depths: new Float32Array(both), leaves: new Uint32Array(both) });
    const frames = [frame(), frame()], pixels = new Uint32Array(both);
    let n = 0;
    for (let i = 0; i < w * h; ++i) {
      const inA = Number.isFinite(a[i]), inB = Number.isFinite(b[i]);
      covered += inA;
      if (inA !== inB) {
        ++only;
        silhouette = Math.max(silhouette, inA ? toB[i] : toA[i]);
        continue;
      }
      if (!inA) continue;
      // Render-target rows run bottom up, as normalized device y does.
      const x = i % w, y = (i - x) / w;
      const nx = ((x + 0.5) / w) * 2 - 1, ny = ((y + 0.5) / h) * 2 - 1;
      pixels[n] = i;
      [[a, A], [b, B]].forEach(([d, F], k) => {
        p.set(nx * tanHalf * aspect * d[i], ny * tanHalf * d[i], -d[i]).applyMatrix4(world);
        frames[k].points.set([p.x, p.y, p.z], 3 * n);
        frames[k].depths[n] = d[i];
        frames[k].leaves[n] = F.leaf[i];
      });
      ++n;
    }
    const text = (f) => ({ points: window.toBase64(f.points), depths: window.toBase64(f.depths), leaves: window.toBase64(f.leaves) });
    return { covered_full: covered, pixels_differing: only, silhouette_px: silhouette,
             focal: h / (2 * tanHalf), pixels: window.toBase64(pixels), full_frame: text(frames[0]), selection_frame: text(frames[1]) };
  };
}

// The depth criterion (see the header): for each pixel covered in both
// frames, the distance from the surface point one frame shows there to the
// other frame's whole mesh, in pixels at that point's depth, both ways.
// Also the distance to the point's own mesh (the unprojection's error, a
// check of this measure, near 0) and the leaves that moved most.
function depthDisplacement(full, sel, fullFrame, selFrame, pixels, focal, width) {
  const trees = [triangleTree(full.positions, full.indices), triangleTree(sel.positions, sel.indices)];
  const frames = [fullFrame, selFrame];
  const out = { depth_px: 0, depth_full_to_selection_px: 0, depth_selection_to_full_px: 0, unprojection_px: 0 };
  const byLeaf = new Map();  // leaf -> [full to selection, selection to full] in pixels
  let worst = null;
  for (let k = 0; k < 2; ++k) {
    const { points, depths, leaves } = frames[k];
    const other = trees[1 - k], own = trees[k];
    const key = k === 0 ? 'depth_full_to_selection_px' : 'depth_selection_to_full_px';
    for (let i = 0; i < depths.length; ++i) {
      const x = points[3 * i], y = points[3 * i + 1], z = points[3 * i + 2];
      const scale = focal / depths[i];
      const moved = nearestFace(other, x, y, z).distance * scale;
      out.unprojection_px = Math.max(out.unprojection_px, nearestFace(own, x, y, z).distance * scale);
      if (moved > out[key]) out[key] = moved;
      if (!worst || moved > worst.px)
        worst = { px: moved, from: k === 0 ? 'full' : 'selection', leaf: leaves[i],
                  pixel: [pixels[i] % width, Math.floor(pixels[i] / width)], depth: depths[i] };
      const entry = byLeaf.get(leaves[i]) || [0, 0];
      entry[k] = Math.max(entry[k], moved);
      byLeaf.set(leaves[i], entry);
    }
  }
  out.depth_px = Math.max(out.depth_full_to_selection_px, out.depth_selection_to_full_px);
  out.depth_worst = worst;
  out.depth_by_leaf = [...byLeaf.entries()].sort((p, q) => Math.max(...q[1]) - Math.max(...p[1]))
      .map(([leaf, [f, s]]) => ({ leaf, full_to_selection_px: +f.toFixed(3), selection_to_full_px: +s.toFixed(3) }));
  return out;
}

// The bounding sphere the "direction" cameras aim at.
function sphereOf(m) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < m.positions.length; i += 3)
    for (let k = 0; k < 3; ++k) lo[k] = Math.min(lo[k], m.positions[i + k]), hi[k] = Math.max(hi[k], m.positions[i + k]);
  const c = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
  let r2 = 0;
  for (let i = 0; i < m.positions.length; i += 3)
    r2 = Math.max(r2, (m.positions[i] - c[0]) ** 2 + (m.positions[i + 1] - c[1]) ** 2 + (m.positions[i + 2] - c[2]) ** 2);
  return { centre: c, radius: Math.sqrt(r2) };
}
function resolveCamera(cam, mesh) {
  if (!cam.direction) return cam;
  const { centre, radius } = sphereOf(mesh);
  const d = cam.direction, len = Math.hypot(...d);
  const eye = [0, 1, 2].map((k) => centre[k] + (d[k] / len) * radius * cam.radii);
  // Up: +y unless the view is along it.
  const up = Math.abs(d[1] / len) > 0.99 ? [0, 0, -1] : [0, 1, 0];
  return { eye, target: centre, up, fov: cam.fov };
}

async function main() {
  if (process.argv[2] === '--eye') {
    const d = process.argv[4].split(',').map(Number);
    const c = resolveCamera({ direction: d, radii: Number(process.argv[5]), fov: 60 }, readPly(process.argv[3]));
    console.log(`${c.eye.join(',')} ${c.target.join(',')}`);
    return;
  }
  const jobs = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  let failed = false;
  try {
    const page = await browser.newPage();
    page.on('pageerror', (e) => { console.error(`page error: ${e.message}`); failed = true; });
    await page.route('http://vdpm.render/**', (route) => {
      const url = new URL(route.request().url());
      if (url.pathname === '/three.module.js' || url.pathname === '/three.core.js')
        return route.fulfill({ contentType: 'text/javascript', body: fs.readFileSync(path.join(here, 'node_modules/three/build', url.pathname.slice(1))) });
      return route.fulfill({ contentType: 'text/html', body: page_html });
    });
    await page.goto('http://vdpm.render/index.html');
    await page.waitForFunction(() => window.ready === true);
    await page.evaluate(pageCode);
    for (const job of jobs) {
      const w = job.width || 512, h = job.height || 384;
      if (job.throw_in_page) {
        // The harness's own check (synthetic_check.mjs): an exception thrown
        // in the page must fail the run.
        await page.evaluate((m) => new Promise((done) => { setTimeout(() => { throw new Error(m); }, 0); setTimeout(done, 50); }),
                            job.throw_in_page);
        continue;
      }
      if (job.picture) {
        const meshes = job.meshes.map(readPly);
        const cam = resolveCamera(job.camera, meshes[0]);
        const url = await page.evaluate(([m, c, w, h]) => window.picture(m, c, w, h), [meshes.map(forPage), cam, w, h]);
        fs.writeFileSync(job.picture, Buffer.from(url.split(',')[1], 'base64'));
      } else {
        const [full, sel] = job.compare.map(readPly);
        const cam = resolveCamera(job.camera, full);
        const { pixels, full_frame, selection_frame, focal, ...r } =
            await page.evaluate(([a, b, c, w, h]) => window.compare(a, b, c, w, h), [forPage(full), forPage(sel), cam, w, h]);
        if (r.covered_full === 0) { console.error(`${job.compare[0]}: empty frame`); failed = true; }
        const frame = (f) => ({ points: fromBase64(f.points, Float64Array), depths: fromBase64(f.depths, Float32Array),
                                leaves: fromBase64(f.leaves, Uint32Array) });
        const depth = depthDisplacement(full, sel, frame(full_frame), frame(selection_frame), fromBase64(pixels, Uint32Array), focal, w);
        console.log(JSON.stringify({ full: job.compare[0], selection: job.compare[1], ...r, ...depth }));
      }
    }
  } finally {
    await browser.close();
  }
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e.message); process.exit(1); });
