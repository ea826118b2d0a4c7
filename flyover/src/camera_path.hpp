#pragma once
// A parsed spec resolved against a terrain: keyframes in cells, times, the position path, the
// ground envelope and the angle rules. camera_at(t) gives the full camera at any time.
#include <memory>
#include <optional>
#include <vector>

#include "ground_envelope.hpp"
#include "spec.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/flyover_path.hpp"
#include "voxel/ingest/georef.hpp"

namespace voxel::flyover {

class CameraPath {
 public:
  // Throws Error naming the JSON pointer (keyframe off the map, geographic without georef, ...).
  CameraPath(const Spec& spec, const Terrain& terrain, const GeoRef* georef);

  const std::vector<double>& keyframe_times() const { return times_; }
  double duration() const { return times_.back(); }
  // Everything of the frame but index and hash.
  FlyoverFrame camera_at(double t) const;

 private:
  struct Base {
    double x, y, h;  // cells; h before agl/clearance
    std::optional<double> lat, lon;
  };
  Base base_at(double t) const;
  Vec3 position_at(double t) const;  // final x, y, z in cells
  Vec3 direction_of_travel(double t) const;
  void resolve_keyframes();
  void compute_times();
  void build_envelope();
  void build_orbit();
  double heading_at(double t, const Base& b, const Vec3& p) const;
  double pitch_at(double t, const Vec3& p) const;

  const Spec& spec_;
  const Terrain& terrain_;
  const GeoRef* georef_;
  TerrainInfo info_;
  double exaggeration_;
  std::vector<Vec3> cells_;  // keyframes: x, y, h (cells)
  std::vector<Vec3> geo_;    // keyframes: lat, lon, h (cells) for geodesic
  std::vector<double> times_;
  std::unique_ptr<LinearPath> linear_;
  std::unique_ptr<CatmullRomPath> spline_;
  std::unique_ptr<GeodesicPath> geodesic_;
  std::unique_ptr<OrbitPath> orbit_;
  std::unique_ptr<ScalarPath> agl_weight_, heading_, pitch_;
  std::optional<GroundEnvelope> envelope_;
  double clearance_cells_ = 0;
  std::optional<Vec3> target_;  // cells: x, y, z
};

}  // namespace voxel::flyover
