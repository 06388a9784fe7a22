// Exact distance from points to a triangle mesh, for the rendered check's
// depth criterion (render.mjs): a bounding volume hierarchy over the faces
// (median split on the longest axis of the centroids' box) searched nearest
// box first, with the closest point on a triangle by Voronoi regions
// (Ericson, Real-Time Collision Detection, 5.1.5).
//
//   const tree = triangleTree(positions, indices);   // flat x,y,z / i,j,k arrays
//   const { distance, face } = nearestFace(tree, x, y, z);
//
// nearestFace returns the Euclidean distance to the nearest point of any
// face and that face's index (-1 and Infinity for a mesh without faces).

const LEAF_SIZE = 4;

// Reorders order[lo, hi) so that order[mid] has the key it would have sorted,
// with no larger key before it and no smaller one after (Hoare's selection).
function selectMedian(order, lo, hi, mid, key) {
  let l = lo, r = hi - 1;
  while (l < r) {
    const pivot = key(order[(l + r) >> 1]);
    let i = l, j = r;
    while (i <= j) {
      while (key(order[i]) < pivot) ++i;
      while (key(order[j]) > pivot) --j;
      if (i <= j) {
        const t = order[i]; order[i] = order[j]; order[j] = t;
        ++i; --j;
      }
    }
    if (mid <= j) r = j;
    else if (mid >= i) l = i;
    else return;
  }
}

export function triangleTree(positions, indices) {
  const nf = Math.floor(indices.length / 3);
  const tri = new Float64Array(nf * 9);
  const centroid = new Float64Array(nf * 3);
  for (let f = 0; f < nf; ++f)
    for (let k = 0; k < 3; ++k) {
      const v = indices[3 * f + k];
      for (let j = 0; j < 3; ++j) {
        tri[9 * f + 3 * k + j] = positions[3 * v + j];
        centroid[3 * f + j] += positions[3 * v + j] / 3;
      }
    }
  const order = new Uint32Array(nf);
  for (let f = 0; f < nf; ++f) order[f] = f;
  // Nodes: box (6 floats), then first/count for a leaf or the right child's
  // index (the left child follows its parent) with count 0.
  const boxes = [], first = [], count = [], right = [];
  const build = (lo, hi) => {
    const node = boxes.length / 6;
    const b = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
    const c = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
    for (let i = lo; i < hi; ++i) {
      const f = order[i];
      for (let k = 0; k < 9; ++k) {
        const j = k % 3, x = tri[9 * f + k];
        if (x < b[j]) b[j] = x;
        if (x > b[3 + j]) b[3 + j] = x;
      }
      for (let j = 0; j < 3; ++j) {
        const x = centroid[3 * f + j];
        if (x < c[j]) c[j] = x;
        if (x > c[3 + j]) c[3 + j] = x;
      }
    }
    boxes.push(...b);
    first.push(lo); count.push(hi - lo); right.push(0);
    if (hi - lo <= LEAF_SIZE) return node;
    let axis = 0;
    for (let j = 1; j < 3; ++j) if (c[3 + j] - c[j] > c[3 + axis] - c[axis]) axis = j;
    if (!(c[3 + axis] > c[axis])) return node;  // all centroids coincide: one leaf
    const mid = (lo + hi) >> 1;
    selectMedian(order, lo, hi, mid, (f) => centroid[3 * f + axis]);
    count[node] = 0;
    build(lo, mid);
    right[node] = build(mid, hi);
    return node;
  };
  if (nf > 0) build(0, nf);
  return {
    tri, order,
    boxes: Float64Array.from(boxes), first: Uint32Array.from(first),
    count: Uint32Array.from(count), right: Uint32Array.from(right),
  };
}

function boxDistance2(boxes, n, x, y, z) {
  const o = 6 * n;
  const dx = Math.max(boxes[o] - x, 0, x - boxes[o + 3]);
  const dy = Math.max(boxes[o + 1] - y, 0, y - boxes[o + 4]);
  const dz = Math.max(boxes[o + 2] - z, 0, z - boxes[o + 5]);
  return dx * dx + dy * dy + dz * dz;
}

// Squared distance from p to triangle f of `tri`.
export function triangleDistance2(tri, f, px, py, pz) {
  const o = 9 * f;
  const ax = tri[o], ay = tri[o + 1], az = tri[o + 2];
  const abx = tri[o + 3] - ax, aby = tri[o + 4] - ay, abz = tri[o + 5] - az;
  const acx = tri[o + 6] - ax, acy = tri[o + 7] - ay, acz = tri[o + 8] - az;
  const apx = px - ax, apy = py - ay, apz = pz - az;
  const d2 = (x, y, z) => x * x + y * y + z * z;
  const d1 = abx * apx + aby * apy + abz * apz, e1 = acx * apx + acy * apy + acz * apz;
  if (d1 <= 0 && e1 <= 0) return d2(apx, apy, apz);  // vertex a
  const bpx = px - tri[o + 3], bpy = py - tri[o + 4], bpz = pz - tri[o + 5];
  const d3 = abx * bpx + aby * bpy + abz * bpz, d4 = acx * bpx + acy * bpy + acz * bpz;
  if (d3 >= 0 && d4 <= d3) return d2(bpx, bpy, bpz);  // vertex b
  const vc = d1 * d4 - d3 * e1;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {  // edge ab
    const t = d1 - d3 > 0 ? d1 / (d1 - d3) : 0;
    return d2(apx - t * abx, apy - t * aby, apz - t * abz);
  }
  const cpx = px - tri[o + 6], cpy = py - tri[o + 7], cpz = pz - tri[o + 8];
  const d5 = abx * cpx + aby * cpy + abz * cpz, d6 = acx * cpx + acy * cpy + acz * cpz;
  if (d6 >= 0 && d5 <= d6) return d2(cpx, cpy, cpz);  // vertex c
  const vb = d5 * e1 - d1 * d6;
  if (vb <= 0 && e1 >= 0 && d6 <= 0) {  // edge ac
    const t = e1 - d6 > 0 ? e1 / (e1 - d6) : 0;
    return d2(apx - t * acx, apy - t * acy, apz - t * acz);
  }
  const va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {  // edge bc
    const t = d4 - d3 + (d5 - d6) > 0 ? (d4 - d3) / (d4 - d3 + (d5 - d6)) : 0;
    const bcx = tri[o + 6] - tri[o + 3], bcy = tri[o + 7] - tri[o + 4], bcz = tri[o + 8] - tri[o + 5];
    return d2(bpx - t * bcx, bpy - t * bcy, bpz - t * bcz);
  }
  if (!(va + vb + vc > 0)) {  // a degenerate triangle: the nearest of its sides
    const segment = (qx, qy, qz, ux, uy, uz) => {
      const uu = ux * ux + uy * uy + uz * uz;
      const t = uu > 0 ? Math.min(1, Math.max(0, (qx * ux + qy * uy + qz * uz) / uu)) : 0;
      return d2(qx - t * ux, qy - t * uy, qz - t * uz);
    };
    return Math.min(segment(apx, apy, apz, abx, aby, abz), segment(apx, apy, apz, acx, acy, acz),
                    segment(bpx, bpy, bpz, acx - abx, acy - aby, acz - abz));
  }
  const denom = 1 / (va + vb + vc), v = vb * denom, w = vc * denom;  // interior
  return d2(apx - v * abx - w * acx, apy - v * aby - w * acy, apz - v * abz - w * acz);
}

export function nearestFace(tree, x, y, z) {
  let best2 = Infinity, best = -1;
  if (tree.count.length === 0) return { distance: Infinity, face: -1 };
  const stack = [0];
  while (stack.length) {
    const n = stack.pop();
    if (boxDistance2(tree.boxes, n, x, y, z) >= best2) continue;
    if (tree.count[n] > 0) {
      for (let i = tree.first[n], end = i + tree.count[n]; i < end; ++i) {
        const f = tree.order[i];
        const d = triangleDistance2(tree.tri, f, x, y, z);
        if (d < best2) best2 = d, best = f;
      }
      continue;
    }
    const l = n + 1, r = tree.right[n];
    const dl = boxDistance2(tree.boxes, l, x, y, z), dr = boxDistance2(tree.boxes, r, x, y, z);
    // The nearer child last, so it is searched first.
    if (dl < dr) stack.push(r, l);
    else stack.push(l, r);
  }
  return { distance: Math.sqrt(best2), face: best };
}
