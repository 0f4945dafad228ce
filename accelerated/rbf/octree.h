// The adaptive octree of the seed paper (§5) over an RBF model, with per-cell RBF lists.
//
// An RBF reaches a cell when its radius of influence r_i = σ_i sqrt(2 ln(|w_i|/ε))
// (rbf_model.h influence_radius) reaches the cell's box; beyond r_i its contribution is below ε,
// so at any point the octree's sum differs from the full sum by at most (RBFs not listed) · ε.
// With the "total" bound (OctreeSettings::total_bound) a leaf lists more RBFs, nearest first,
// until the ones left out add up to less than ε anywhere in it, so the difference is below ε.
// Cells are split at the median of the centres inside them ("non-uniform spatial subdivision
// based on basis function centre locations"); splitting stops when a cell holds fewer than h RBFs,
// at the maximum depth, or when the fullest of the eight children would not hold significantly
// fewer RBFs than the parent (§5).
//
// Optionally only the n most significant RBFs of a cell are evaluated; the omitted part is
// computed at the cell's eight corners and interpolated (trilinearly) inside the cell (§5: "we
// store the error at each cell corner point ... interpolated by the graphics processor").
//
// Leaves' lists are stored contiguously as structure-of-arrays floats (the paper's two textures,
// Fig. 2 and §6.2: centre, weight and a = log2(e)/(2σ²), so that a term is w · 2^(−a‖x−μ‖²)),
// centres relative to the leaf's centre.
// With fixed fragment-program sizes (§6.2, e.g. 20/40/60/80/100) a cell's list is cut into passes
// of at most the largest size, the last pass padded with zero-weight RBFs up to the next size.
#pragma once
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace fcv::rbf {

struct OctreeCell {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d split = Eigen::Vector3d::Zero();  // inner cells: the children's common corner
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // leaves: the box centre, origin of the float SoA centres
  int first_child = -1;            // inner cells: 8 consecutive cells, child index = x + 2y + 4z (bit set: high side)
  int depth = 0;
  // Leaves:
  std::uint32_t offset = 0;        // first RBF in the structure-of-arrays storage
  std::uint32_t count = 0;         // RBFs evaluated (after n-truncation), before padding
  std::uint32_t padded = 0;        // stored entries incl. zero-weight padding (= count without programs)
  std::uint32_t listed = 0;        // RBFs whose radius reaches the cell (before n-truncation)
  std::uint32_t passes = 1;        // fragment-program passes for this cell
  std::array<double, 8> corner_error{};  // omitted part at the corners (corner index as child index)
  bool has_corner_error = false;
  bool leaf() const { return first_child < 0; }
};

// Structure-of-arrays RBF storage, leaves' lists one after another. Centres (cx, cy, cz) are
// relative to their leaf's origin (an RBF listed in several leaves has one entry in each).
struct RbfArrays {
  std::vector<float> cx, cy, cz, a, w;
  std::vector<std::uint32_t> index;  // model index (padding: UINT32_MAX)
  std::size_t size() const { return w.size(); }
};

class Octree {
 public:
  Octree(const Model& model, const OctreeSettings& settings);

  const std::vector<OctreeCell>& cells() const { return cells_; }
  const RbfArrays& rbfs() const { return rbfs_; }
  const Model& model() const { return *model_; }
  double epsilon() const { return epsilon_; }  // absolute ε (settings' ε times the input range)
  int leaf_count() const { return leaves_; }
  std::uint32_t max_rbfs_per_cell() const { return max_per_cell_; }
  // RBFs one fragment pass evaluates at most: the largest program, or unlimited without programs.
  std::uint32_t pass_size() const {
    return settings_.programs.empty() ? std::numeric_limits<std::uint32_t>::max() : std::uint32_t(settings_.programs.back());
  }

  // The leaf containing x (points outside the root go to the nearest leaf on their side).
  int leaf_of(const Eigen::Vector3d& x) const;
  // Octree sum in double precision: bias + the leaf's RBFs + the interpolated corner error.
  double evaluate(const Eigen::Vector3d& x) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& x) const;
  // Interpolated omitted part of the leaf at x.
  double corner_error(int leaf, const Eigen::Vector3d& x) const;

  // Leaves in front-to-back order for a viewer at `eye` (perspective) or looking along
  // `view_dir` (orthographic): the recursive child sort of §6.1, for each inner cell the
  // children nearest the viewer first.
  std::vector<int> leaves_front_to_back(const Eigen::Vector3d& view_dir, const Eigen::Vector3d* eye) const;

  // Bytes of the representation: float SoA lists plus 8 float corner errors and a few words per cell.
  std::size_t bytes() const;

 private:
  const Model* model_;
  OctreeSettings settings_;
  double epsilon_;
  std::vector<double> radius_;
  std::vector<OctreeCell> cells_;
  RbfArrays rbfs_;
  int leaves_ = 0;
  std::uint32_t max_per_cell_ = 0;

  void build(int cell, std::vector<std::uint32_t> listed, const std::vector<std::uint32_t>& centres_inside);
  void make_leaf(int cell, std::vector<std::uint32_t> listed);
  bool reaches(std::uint32_t rbf, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  double bound_in_box(std::uint32_t rbf, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
};

}  // namespace fcv::rbf
