// Renders meshes that `vdpm decode` wrote (binary PLY with a per-face leaf)
// in headless Chromium with three.js (software WebGL through SwiftShader).
//
//   node render.mjs JOBS.json
//
// JOBS.json is a list of jobs, each one of:
//   {"picture": OUT.png, "meshes": [PLY, ...], "camera": CAMERA, "width": W, "height": H}
//       the meshes side by side (one panel each), faces coloured by leaf;
//   {"compare": [FULL.ply, SELECTION.ply], "camera": CAMERA, "width": W, "height": H}
//       prints one JSON line: pixels covered by one and not the other, the
//       largest distance in pixels from such a pixel to the other's silhouette
//       (the silhouette's displacement), and inside both silhouettes the
//       depth buffer's displacement: for each pixel whose depths differ by
//       more than a pixel's worth (a pixel's width at that depth), the
//       smaller of that difference in pixels' worth and how far away the
//       nearest pixel with a matching depth lies (at most 16, else 17).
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

const here = path.dirname(fileURLToPath(import.meta.url));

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
  return { positions: Array.from(positions), indices: Array.from(indices), leaves: Array.from(leaves) };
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
  window.picture = (meshes, cam, w, h) => {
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
  // Coverage and depth of one mesh: a float per pixel, Infinity where empty.
  const depthOf = (m, cam, w, h) => {
    const r = new THREE.WebGLRenderer({ antialias: false });
    r.setSize(w, h, false);
    const target = new THREE.WebGLRenderTarget(w, h, { type: THREE.FloatType });
    const scene = new THREE.Scene();
    const camera = window.makeCamera(cam, w / h);
    const mesh = window.buildMesh(m, 'mask');
    // Eye distance as the colour: view-space depth, exact enough in floats.
    mesh.material = new THREE.ShaderMaterial({
      vertexShader: 'varying float vDepth; void main() { vec4 p = modelViewMatrix * vec4(position, 1.0); vDepth = -p.z; gl_Position = projectionMatrix * p; }',
      fragmentShader: 'varying float vDepth; void main() { gl_FragColor = vec4(vDepth, 1.0, 0.0, 1.0); }',
      side: THREE.FrontSide,
    });
    scene.add(mesh);
    r.setRenderTarget(target);
    r.setClearColor(0x000000, 0);
    r.clear();
    r.render(scene, camera);
    const px = new Float32Array(w * h * 4);
    r.readRenderTargetPixels(target, 0, 0, w, h, px);
    const depth = new Float32Array(w * h);
    for (let i = 0; i < w * h; ++i) depth[i] = px[4 * i + 1] > 0.5 ? px[4 * i] : Infinity;
    r.dispose();
    return depth;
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
  window.compare = (full, sel, cam, w, h) => {
    const a = depthOf(full, cam, w, h), b = depthOf(sel, cam, w, h);
    const toA = distanceTo(a, w, h), toB = distanceTo(b, w, h);
    let covered = 0, only = 0, silhouette = 0, depth_px = 0;
    const focal = h / (2 * Math.tan((cam.fov * Math.PI) / 360));  // pixels per unit at unit depth
    const reach = 16;  // search radius for the depth match, in pixels
    for (let i = 0; i < w * h; ++i) {
      const inA = Number.isFinite(a[i]), inB = Number.isFinite(b[i]);
      covered += inA;
      if (inA !== inB) {
        ++only;
        silhouette = Math.max(silhouette, inA ? toB[i] : toA[i]);
        continue;
      }
      if (!inA || Math.abs(a[i] - b[i]) * focal <= a[i]) continue;  // within a pixel's depth
      // The depth buffer's displacement: how far in the other frame the
      // nearest pixel is whose depth matches this one's to within a pixel
      // (seen at that depth), searched in growing squares.
      const x = i % w, y = (i - x) / w, tol = a[i] / focal;
      let found = reach + 1;
      for (let r = 1; r <= reach && found > reach; ++r)
        for (let dy = -r; dy <= r && found > reach; ++dy)
          for (let dx = -r; dx <= r; ++dx) {
            if (Math.max(Math.abs(dx), Math.abs(dy)) !== r) continue;
            const xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
            const j = yy * w + xx;
            if (Math.abs(b[j] - a[i]) <= tol || Math.abs(a[j] - b[i]) <= tol) { found = r; break; }
          }
      // A surface moved along the view ray shows as a depth change, one moved
      // sideways (an inner contour) as a nearby match: the smaller counts.
      depth_px = Math.max(depth_px, Math.min(found, (Math.abs(a[i] - b[i]) * focal) / a[i]));
    }
    return { covered_full: covered, pixels_differing: only, silhouette_px: silhouette, depth_px };
  };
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
      if (job.picture) {
        const meshes = job.meshes.map(readPly);
        const cam = resolveCamera(job.camera, meshes[0]);
        const url = await page.evaluate(([m, c, w, h]) => window.picture(m, c, w, h), [meshes, cam, w, h]);
        fs.writeFileSync(job.picture, Buffer.from(url.split(',')[1], 'base64'));
      } else {
        const [full, sel] = job.compare.map(readPly);
        const cam = resolveCamera(job.camera, full);
        const r = await page.evaluate(([a, b, c, w, h]) => window.compare(a, b, c, w, h), [full, sel, cam, w, h]);
        if (r.covered_full === 0) { console.error(`${job.compare[0]}: empty frame`); failed = true; }
        console.log(JSON.stringify({ full: job.compare[0], selection: job.compare[1], ...r }));
      }
    }
  } finally {
    await browser.close();
  }
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e.message); process.exit(1); });
