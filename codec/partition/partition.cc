#include "codec/partition/partition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace vdpm {
namespace {

constexpr uint32_t kNone = UINT32_MAX;
constexpr int kMaxLloydIterations = 50;

double Dist2(const Vec3& a, const Vec3& b) {
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// K-means (thesis eq. 3.1-3.3) with a deterministic farthest-point start:
// the first centre is the vertex nearest the centroid, each next one the
// vertex farthest from the centres so far. Returns one seed vertex per
// centre (the node's vertex nearest it), distinct where possible.
std::vector<uint32_t> KMeansSeeds(const Mesh& mesh, const std::vector<uint32_t>& verts, uint32_t k) {
  Vec3 mean{0, 0, 0};
  for (uint32_t v : verts)
    for (int c = 0; c < 3; ++c) mean[c] += mesh.positions[v][c] / verts.size();
  std::vector<Vec3> centres;
  std::vector<double> best(verts.size(), std::numeric_limits<double>::max());
  auto nearest_to = [&](const Vec3& p) {
    size_t arg = 0;
    for (size_t i = 1; i < verts.size(); ++i)
      if (Dist2(mesh.positions[verts[i]], p) < Dist2(mesh.positions[verts[arg]], p)) arg = i;
    return arg;
  };
  centres.push_back(mesh.positions[verts[nearest_to(mean)]]);
  while (centres.size() < k) {
    size_t far = 0;
    for (size_t i = 0; i < verts.size(); ++i) {
      best[i] = std::min(best[i], Dist2(mesh.positions[verts[i]], centres.back()));
      if (best[i] > best[far]) far = i;
    }
    centres.push_back(mesh.positions[verts[far]]);
  }
  std::vector<uint32_t> assign(verts.size(), 0);
  for (int iter = 0; iter < kMaxLloydIterations; ++iter) {
    bool changed = iter == 0;
    for (size_t i = 0; i < verts.size(); ++i) {
      uint32_t arg = 0;
      for (uint32_t c = 1; c < k; ++c)
        if (Dist2(mesh.positions[verts[i]], centres[c]) < Dist2(mesh.positions[verts[i]], centres[arg])) arg = c;
      if (arg != assign[i]) changed = true;
      assign[i] = arg;
    }
    if (!changed) break;
    std::vector<Vec3> sum(k, Vec3{0, 0, 0});
    std::vector<size_t> count(k, 0);
    for (size_t i = 0; i < verts.size(); ++i) {
      for (int c = 0; c < 3; ++c) sum[assign[i]][c] += mesh.positions[verts[i]][c];
      ++count[assign[i]];
    }
    for (uint32_t c = 0; c < k; ++c)
      if (count[c])
        for (int d = 0; d < 3; ++d) centres[c][d] = sum[c][d] / count[c];
  }
  std::vector<uint32_t> seeds;
  std::vector<bool> used(verts.size(), false);
  for (const Vec3& centre : centres) {
    size_t arg = kNone;
    for (size_t i = 0; i < verts.size(); ++i)
      if (!used[i] && (arg == kNone || Dist2(mesh.positions[verts[i]], centre) < Dist2(mesh.positions[verts[arg]], centre)))
        arg = i;
    if (arg == kNone) break;
    used[arg] = true;
    seeds.push_back(verts[arg]);
  }
  return seeds;
}

}  // namespace

std::vector<std::array<uint32_t, 3>> FaceNeighbors(const Mesh& mesh) {
  // Directed edges (a, b) -> face, sorted; a repeated directed edge (only in
  // input that was not repaired) names its last face.
  std::vector<std::pair<uint64_t, uint32_t>> half;
  half.reserve(mesh.triangles.size() * 3);
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) half.push_back({(uint64_t(mesh.triangles[f][k]) << 32) | mesh.triangles[f][(k + 1) % 3], f});
  std::sort(half.begin(), half.end());
  std::vector<std::array<uint32_t, 3>> nb(mesh.triangles.size(), {kNone, kNone, kNone});
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t reverse = (uint64_t(mesh.triangles[f][(k + 1) % 3]) << 32) | mesh.triangles[f][k];
      auto it = std::upper_bound(half.begin(), half.end(), std::make_pair(reverse, UINT32_MAX));
      if (it != half.begin() && (--it)->first == reverse) nb[f][k] = it->second;
    }
  return nb;
}

// Shortens the joint boundaries the traversal leaves jagged: a face with at
// most one edge-neighbour in its own child and at least two in another moves
// there (a tooth of the boundary), in passes until none moves. A moved face
// hung on its child by one edge and joins the other by two, so every child
// stays as connected as it was; a child's last face never moves.
template <class InNode>
void SmoothBoundaries(const std::vector<std::array<uint32_t, 3>>& neighbors, const std::vector<uint32_t>& faces,
                      InNode&& in_node, uint32_t k, std::vector<uint32_t>* claim) {
  std::vector<size_t> size(k, 0);
  for (uint32_t f : faces) ++size[(*claim)[f]];
  for (int pass = 0; pass < 16; ++pass) {
    bool moved = false;
    for (uint32_t f : faces) {
      const uint32_t own = (*claim)[f];
      uint32_t in_own = 0, other = kNone, in_other = 0;
      for (uint32_t g : neighbors[f]) {
        if (!in_node(g)) continue;
        const uint32_t c = (*claim)[g];
        if (c == own) {
          ++in_own;
        } else if (c == other) {
          ++in_other;
        } else if (in_other < 2) {
          other = c, in_other = 1;
        }
      }
      if (in_own <= 1 && in_other >= 2 && size[own] > 1) {
        (*claim)[f] = other;
        --size[own], ++size[other];
        moved = true;
      }
    }
    if (!moved) break;
  }
}

// How far (in faces) a growing child may run ahead of twice the smallest.
constexpr size_t kSizeSlack = 16;

Partition PartitionMesh(const Mesh& mesh, const Tree& tree) {
  Partition result;
  result.tree = tree;
  const auto neighbors = FaceNeighbors(mesh);
  const uint32_t nf = static_cast<uint32_t>(mesh.triangles.size());
  // Face centroids, for the traversal's path lengths.
  std::vector<Vec3> centroids(nf, Vec3{0, 0, 0});
  for (uint32_t f = 0; f < nf; ++f)
    for (uint32_t v : mesh.triangles[f])
      for (int k = 0; k < 3; ++k) centroids[f][k] += mesh.positions[v][k] / 3;
  // node_of[f]: the node face f belongs to at the level being split.
  std::vector<uint32_t> node_of(nf, 0);
  std::vector<std::vector<uint32_t>> node_faces(1);
  node_faces[0].resize(nf);
  for (uint32_t f = 0; f < nf; ++f) node_faces[0][f] = f;
  std::vector<uint32_t> vertex_mark(mesh.positions.size(), kNone);
  std::vector<uint32_t> claim(nf, kNone);  // the node being split: face -> child

  for (uint32_t level = 0; level < tree.levels; ++level) {
    std::vector<std::vector<uint32_t>> next(node_faces.size() * tree.k);
    for (uint32_t local = 0; local < node_faces.size(); ++local) {
      const uint32_t node = static_cast<uint32_t>(tree.FirstNodeOfLevel(level)) + local;
      const std::vector<uint32_t>& faces = node_faces[local];
      std::vector<std::vector<uint32_t>*> child(tree.k);
      for (uint32_t c = 0; c < tree.k; ++c) child[c] = &next[local * tree.k + c];
      if (faces.empty()) continue;
      if (tree.k == 1) {
        *child[0] = faces;
        continue;
      }
      std::vector<uint32_t> verts;
      for (uint32_t f : faces)
        for (uint32_t v : mesh.triangles[f])
          if (vertex_mark[v] != node) {
            vertex_mark[v] = node;
            verts.push_back(v);
          }
      std::sort(verts.begin(), verts.end());
      std::vector<uint32_t> seeds = KMeansSeeds(mesh, verts, tree.k);

      // Multi-seed traversal over the node's faces (thesis 3.1), nearest
      // first: each turn, the child whose nearest unclaimed face (by path
      // length between face centroids) is nearest of all claims it, so the
      // children grow as geodesic regions; but a child more than twice the
      // smallest still-growing child (plus kSizeSlack faces) waits, so sizes
      // stay within a few times of each other. The thesis's lockstep
      // breadth-first growth follows the triangulation's grain instead, and
      // its regions meet along jagged joint boundaries, whose every vertex
      // is locked in every base: against it, files are 4.8% (cow), 2.4%
      // (bunny) and 2.4% (dragon) smaller. claim[f] = child index, kNone
      // while unclaimed (reset for the node's faces when it is done).
      size_t claimed = 0;
      auto is_claimed = [&](uint32_t f) { return claim[f] != kNone; };
      auto in_node = [&](uint32_t f) { return f != kNone && node_of[f] == node; };
      using Reach = std::pair<double, uint32_t>;  // path length, face
      std::vector<std::priority_queue<Reach, std::vector<Reach>, std::greater<Reach>>> frontier(tree.k);
      std::vector<size_t> sizes(tree.k, 0);
      auto take = [&](uint32_t f, uint32_t c, double length) {
        claim[f] = c;
        ++claimed;
        ++sizes[c];
        const Vec3& from = centroids[f];
        for (uint32_t g : neighbors[f]) {
          if (!in_node(g) || is_claimed(g)) continue;
          const Vec3& to = centroids[g];
          const double dx = to[0] - from[0], dy = to[1] - from[1], dz = to[2] - from[2];
          frontier[c].push({length + std::sqrt(dx * dx + dy * dy + dz * dz), g});
        }
      };
      for (uint32_t c = 0; c < seeds.size(); ++c) {
        // Seed face: the lowest-numbered unclaimed face of the node at the seed vertex.
        uint32_t seed_face = kNone;
        for (uint32_t f : faces)
          if (!is_claimed(f) && (mesh.triangles[f][0] == seeds[c] || mesh.triangles[f][1] == seeds[c] ||
                                  mesh.triangles[f][2] == seeds[c])) {
            seed_face = f;
            break;
          }
        if (seed_face == kNone)
          for (uint32_t f : faces)
            if (!is_claimed(f)) {
              seed_face = f;
              break;
            }
        if (seed_face == kNone) break;
        take(seed_face, c, 0);
      }
      uint32_t next_unclaimed = 0;  // scan position for faces no seed reaches
      while (claimed < faces.size()) {
        // The smallest child that can still grow, and the one that can grow
        // nearest (the first on ties).
        uint32_t smallest = kNone, nearest = kNone;
        for (uint32_t c = 0; c < tree.k; ++c) {
          while (!frontier[c].empty() && is_claimed(frontier[c].top().second)) frontier[c].pop();
          if (frontier[c].empty()) continue;
          if (smallest == kNone || sizes[c] < sizes[smallest]) smallest = c;
          if (nearest == kNone || frontier[c].top().first < frontier[nearest].top().first) nearest = c;
        }
        uint32_t turn = smallest;
        if (turn != kNone && sizes[nearest] <= 2 * sizes[smallest] + kSizeSlack) turn = nearest;
        if (turn == kNone) {
          // The node is disconnected: a component no seed reached goes to the
          // child that currently holds the fewest faces, grown from there.
          while (is_claimed(faces[next_unclaimed])) ++next_unclaimed;
          uint32_t fewest = 0;
          for (uint32_t c = 1; c < tree.k; ++c)
            if (sizes[c] < sizes[fewest]) fewest = c;
          take(faces[next_unclaimed], fewest, 0);
          continue;
        }
        const Reach next = frontier[turn].top();
        frontier[turn].pop();
        take(next.second, turn, next.first);
      }
      SmoothBoundaries(neighbors, faces, in_node, tree.k, &claim);
      for (uint32_t f : faces) {
        child[claim[f]]->push_back(f);
        claim[f] = kNone;  // ready for the next node
      }
    }
    node_faces.swap(next);
    for (uint32_t local = 0; local < node_faces.size(); ++local) {
      std::sort(node_faces[local].begin(), node_faces[local].end());
      for (uint32_t f : node_faces[local]) node_of[f] = static_cast<uint32_t>(tree.FirstNodeOfLevel(level + 1)) + local;
    }
  }
  result.face_leaf.assign(nf, 0);
  for (uint32_t leaf = 0; leaf < node_faces.size(); ++leaf) {
    if (node_faces[leaf].empty()) ++result.empty_leaves;
    for (uint32_t f : node_faces[leaf]) result.face_leaf[f] = leaf;
  }
  return result;
}

}  // namespace vdpm
