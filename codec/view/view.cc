#include "codec/view/view.h"

#include <algorithm>
#include <cmath>

namespace vdpm {
namespace {

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }
Vec3 Unit(const Vec3& a) {
  double n = Norm(a);
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}

// Unit vector from `p` toward the viewer.
Vec3 ViewVector(const View& view, const Vec3& p) {
  return view.eye ? Unit(Sub(*view.eye, p)) : Unit(*view.direction);
}

uint32_t ResolutionFromCos(double c, uint32_t rmax) {
  if (c <= 0) return 0;
  return std::min<uint32_t>(rmax, static_cast<uint32_t>(std::lround(rmax * c)));
}

// R = round(Rmax cos theta) (thesis eq. 3.10), in layers or, with
// view.resolution_in_splits, in vertex splits (then the layers sent are the
// fewest that hold them).
void SetResolution(const Hierarchy& h, uint32_t leaf, const View& view, double c, LeafDecision* d) {
  const uint32_t rmax_layers = h.layer_count(leaf);
  if (!view.resolution_in_splits) {
    d->layers = ResolutionFromCos(c, rmax_layers);
    d->splits = SplitsInLayers(h, leaf, d->layers);
    return;
  }
  d->splits = ResolutionFromCos(c, SplitsInLayers(h, leaf, rmax_layers));
  d->layers = 0;
  while (d->layers < rmax_layers && SplitsInLayers(h, leaf, d->layers) < d->splits) ++d->layers;
}

// Screen-space refinement: the fewest layers whose geometric error, seen from
// the eye at the node's nearest distance, is within view.pixel_error. False
// when the node's bounding sphere is outside the view frustum.
bool ScreenSpaceLayers(const Hierarchy& h, uint32_t leaf, const View& view, uint32_t* layers) {
  const NodeInfo& node = h.nodes[h.tree.LeafNode(leaf)];
  const NodeInfo& root = h.nodes[0];
  const Vec3 centre = SphereCenter(h.grid, node);
  const Vec3 target = view.target ? *view.target : SphereCenter(h.grid, root);
  const double radius = SphereRadius(h.grid, node);
  const Vec3 to_node = Sub(centre, *view.eye), look = Unit(Sub(target, *view.eye));
  const double d = Norm(to_node);
  const double half_fov = *view.fov_degrees * M_PI / 360.0;
  // The frustum as a cone around the view axis that covers its corners.
  const double cone = std::atan(std::tan(half_fov) * std::sqrt(1 + view.viewport_aspect * view.viewport_aspect));
  if (d > radius) {
    const double angle = std::acos(std::clamp(Dot(Unit(to_node), look), -1.0, 1.0));
    if (angle - std::asin(std::min(1.0, radius / d)) > cone) return false;
  }
  const double distance = std::max(d - radius, 1e-9);
  const double pixels_per_unit = view.viewport_height / (2 * std::tan(half_fov) * distance);
  const auto& L = h.leaf_layers[leaf];
  *layers = h.layer_count(leaf);
  for (uint32_t l = 0; l < L.size(); ++l)
    if (GeometricError(h.grid, L[l]) * pixels_per_unit <= view.pixel_error) {
      *layers = l;
      break;
    }
  return true;
}

void ApplyScreenSpace(const Hierarchy& h, const View& view, std::vector<LeafDecision>* out) {
  if (view.visible_full)
    for (uint32_t leaf = 0; leaf < out->size(); ++leaf)
      if ((*out)[leaf].visible) (*out)[leaf].layers = h.layer_count(leaf);
  if (view.eye && view.fov_degrees) {
    for (uint32_t leaf = 0; leaf < out->size(); ++leaf) {
      LeafDecision& d = (*out)[leaf];
      if (!d.visible) continue;
      uint32_t layers;
      if (!ScreenSpaceLayers(h, leaf, view, &layers)) {
        d.visible = false;
        d.layers = 0;
      } else {
        d.layers = layers;
      }
    }
  }
  // Where these rules chose the layers, the view asks for all their splits.
  if (view.visible_full || (view.eye && view.fov_degrees))
    for (uint32_t leaf = 0; leaf < out->size(); ++leaf) (*out)[leaf].splits = SplitsInLayers(h, leaf, (*out)[leaf].layers);
}

}  // namespace

uint32_t SplitsInLayers(const Hierarchy& h, uint32_t leaf, uint32_t layers) {
  const auto& L = h.leaf_layers[leaf];
  return L[std::min<size_t>(layers, L.size() - 1)].vertex_count - L[0].vertex_count;
}

std::vector<LeafVertices> LeafVertexNormals(const DecodedMesh& mesh, uint32_t leaf_count) {
  const size_t nv = mesh.vertex_count();
  std::vector<Vec3> sum(nv, Vec3{0, 0, 0});
  std::vector<Vec3> face_normal(mesh.face_count()), face_corner(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) {
      const float* q = &mesh.positions[3 * mesh.indices[3 * f + k]];
      p[k] = {q[0], q[1], q[2]};
    }
    const Vec3 a = Sub(p[1], p[0]), b = Sub(p[2], p[0]);
    const Vec3 n = Unit({a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]});
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * f + k];
      for (int c = 0; c < 3; ++c) sum[v][c] += n[c];  // eq. 3.7: the mean's direction
    }
    face_normal[f] = n;
    face_corner[f] = p[0];
  }
  std::vector<std::vector<uint32_t>> used(leaf_count);
  for (size_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) used[mesh.face_leaf[f]].push_back(mesh.indices[3 * f + k]);
  std::vector<LeafVertices> leaves(leaf_count);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    leaves[mesh.face_leaf[f]].face_corners.push_back(face_corner[f]);
    leaves[mesh.face_leaf[f]].face_normals.push_back(face_normal[f]);
  }
  for (uint32_t leaf = 0; leaf < leaf_count; ++leaf) {
    std::vector<uint32_t>& u = used[leaf];
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    for (uint32_t v : u) {
      const float* q = &mesh.positions[3 * v];
      leaves[leaf].positions.push_back({q[0], q[1], q[2]});
      leaves[leaf].normals.push_back(Unit(sum[v]));
    }
  }
  return leaves;
}

std::vector<LeafDecision> DecideFromVertices(const std::vector<LeafVertices>& leaves, const Hierarchy& h,
                                             const View& view, ViewingMode mode) {
  std::vector<LeafDecision> out(h.tree.leaf_count());
  for (uint32_t leaf = 0; leaf < out.size() && leaf < leaves.size(); ++leaf) {
    const LeafVertices& lv = leaves[leaf];
    if (lv.positions.empty()) continue;
    double angle_sum = 0, visible_angle_sum = 0, min_angle = M_PI;
    size_t visible_count = 0;
    for (size_t i = 0; i < lv.positions.size(); ++i) {
      const double c = std::clamp(Dot(lv.normals[i], ViewVector(view, lv.positions[i])), -1.0, 1.0);
      const double theta = std::acos(c);
      angle_sum += theta;
      if (c > 0) visible_angle_sum += theta, ++visible_count;
      min_angle = std::min(min_angle, theta);
    }
    double theta_a = angle_sum / lv.positions.size();
    if (mode == ViewingMode::kDynamic) theta_a = min_angle;
    else if (view.theta_over_visible && visible_count > 0) theta_a = visible_angle_sum / visible_count;
    LeafDecision& d = out[leaf];
    d.cos_theta = std::cos(theta_a);
    d.visible = d.cos_theta > 0;
    if (view.eye && view.fov_degrees) {
      // Screen space: any face not back-facing may show, the silhouette too.
      d.visible = false;
      for (size_t f = 0; f < lv.face_normals.size() && !d.visible; ++f)
        d.visible = Dot(lv.face_normals[f], Sub(*view.eye, lv.face_corners[f])) > 0;
    }
    SetResolution(h, leaf, view, d.visible ? std::max(d.cos_theta, 0.0) : 0.0, &d);
  }
  ApplyScreenSpace(h, view, &out);
  return out;
}

std::vector<LeafDecision> DecideFromHierarchy(const Hierarchy& h, const View& view, ViewingMode mode) {
  std::vector<LeafDecision> out(h.tree.leaf_count());
  for (uint32_t leaf = 0; leaf < out.size(); ++leaf) {
    const NodeInfo& node = h.nodes[h.tree.LeafNode(leaf)];
    if (h.leaf_layers[leaf].back().face_count == 0) continue;
    const Vec3 axis = ConeAxis(node), centre = SphereCenter(h.grid, node);
    const double radius = SphereRadius(h.grid, node);
    const Vec3 v = ViewVector(view, centre);
    // Perspective: the view vector varies over the sphere by up to this angle.
    double spread = 0;
    if (view.eye) {
      const double d = Norm(Sub(*view.eye, centre));
      spread = d > radius ? std::asin(radius / d) : M_PI;
    }
    const double half = node.cone_cos_q <= -127 ? M_PI : std::acos(ConeCos(node));
    const double axis_angle = std::acos(std::clamp(Dot(axis, v), -1.0, 1.0));
    // The smallest angle any normal in the cone makes with any view vector.
    const double nearest = std::max(0.0, axis_angle - half - spread);
    LeafDecision& d = out[leaf];
    if (h.visibility_resolution && !node.visibility.empty()) {
      // The leaf's normal distribution stands for its vertices (node_visibility.h).
      const NodeVisibility& vis = node.visibility;
      const uint32_t n = h.visibility_resolution;
      d.cos_theta = mode == ViewingMode::kDynamic
                        ? EstimatedLargestCos(vis, n, v)
                        : std::cos(EstimatedMeanAngle(vis, n, v, view.theta_over_visible));
      d.visible = d.cos_theta > 0;
      // Screen space: the face cells and the cone both bound the face
      // normals, so a leaf with a face facing the eye passes both tests.
      if (view.eye && view.fov_degrees) d.visible = MayFaceEye(vis, n, centre, radius, *view.eye) && std::cos(nearest) > 0;
      SetResolution(h, leaf, view, d.visible ? std::max(d.cos_theta, 0.0) : 0.0, &d);
      continue;
    }
    // Static: the axis stands for the mean normal; dynamic: the nearest normal.
    d.cos_theta = mode == ViewingMode::kStatic ? std::cos(axis_angle) : std::cos(nearest);
    d.visible = std::cos(nearest) > 0;
    SetResolution(h, leaf, view, d.visible ? std::max(d.cos_theta, 0.0) : 0.0, &d);
  }
  ApplyScreenSpace(h, view, &out);
  return out;
}

}  // namespace vdpm
