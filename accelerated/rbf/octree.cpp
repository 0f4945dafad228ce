#include "accelerated/rbf/octree.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fcv::rbf {

namespace {

double squared_distance_to_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).squaredNorm();
}

Eigen::Vector3d corner(const OctreeCell& c, int index) {
  return {(index & 1) ? c.hi.x() : c.lo.x(), (index & 2) ? c.hi.y() : c.lo.y(), (index & 4) ? c.hi.z() : c.lo.z()};
}

// Smallest program size that holds `n` RBFs (the largest when none does).
std::uint32_t program_size(const std::vector<int>& programs, std::uint32_t n) {
  for (int p : programs)
    if (std::uint32_t(p) >= n) return std::uint32_t(p);
  return std::uint32_t(programs.back());
}

}  // namespace

Octree::Octree(const Model& model, const OctreeSettings& settings) : model_(&model), settings_(settings) {
  if (model.basis != Basis::Gaussian)
    throw InputError("octree: the accelerated rbf variants evaluate Gaussian models only (the model's basis is " +
                     std::string(to_string(model.basis)) + ")");
  const double range = model.input.range[1] - model.input.range[0];
  epsilon_ = settings.epsilon * (range > 0 ? range : 1.0);
  radius_.resize(model.size());
  std::vector<std::uint32_t> all;
  for (std::size_t i = 0; i < model.size(); ++i) {
    radius_[i] = influence_radius(model.basis, model.weights[i], model.widths[i], epsilon_);
    if (radius_[i] > 0) all.push_back(std::uint32_t(i));
  }
  OctreeCell root;
  root.lo = model.input.bounds[0];
  root.hi = model.input.bounds[1];
  if (!((root.hi - root.lo).minCoeff() > 0)) {  // hand-written model without input bounds: the centres' box
    root.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    root.hi = -root.lo;
    for (std::size_t i = 0; i < model.size(); ++i) {
      root.lo = root.lo.cwiseMin(model.centers[i] - Eigen::Vector3d::Constant(2 * model.widths[i]));
      root.hi = root.hi.cwiseMax(model.centers[i] + Eigen::Vector3d::Constant(2 * model.widths[i]));
    }
    if (model.size() == 0) root.lo = -(root.hi = Eigen::Vector3d::Ones());
  }
  cells_.push_back(root);
  std::vector<std::uint32_t> listed;
  for (std::uint32_t i : all)
    if (reaches(i, root.lo, root.hi)) listed.push_back(i);
  build(0, std::move(listed), all);
}

bool Octree::reaches(std::uint32_t rbf, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  return squared_distance_to_box(model_->centers[rbf], lo, hi) < radius_[rbf] * radius_[rbf];
}

void Octree::build(int cell, std::vector<std::uint32_t> listed, const std::vector<std::uint32_t>& centres_inside) {
  const OctreeCell parent = cells_[std::size_t(cell)];
  if (listed.size() < std::size_t(settings_.max_rbfs_per_cell) || parent.depth >= settings_.max_depth) {
    make_leaf(cell, std::move(listed));
    return;
  }
  // Split at the median of the centres inside, kept off the faces (10% of the cell) so cells stay fat.
  Eigen::Vector3d split = 0.5 * (parent.lo + parent.hi);
  if (!centres_inside.empty()) {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> coords;
      coords.reserve(centres_inside.size());
      for (std::uint32_t i : centres_inside) coords.push_back(model_->centers[i][a]);
      const auto upper = coords.begin() + std::ptrdiff_t(coords.size() / 2);
      std::nth_element(coords.begin(), upper, coords.end());
      double median = *upper;
      if (coords.size() % 2 == 0) median = 0.5 * (median + *std::max_element(coords.begin(), upper));
      const double margin = 0.1 * (parent.hi[a] - parent.lo[a]);
      split[a] = std::clamp(median, parent.lo[a] + margin, parent.hi[a] - margin);
    }
  }
  std::array<OctreeCell, 8> children;
  std::array<std::vector<std::uint32_t>, 8> child_lists, child_centres;
  std::size_t fullest = 0;
  for (int c = 0; c < 8; ++c) {
    OctreeCell& child = children[std::size_t(c)];
    for (int a = 0; a < 3; ++a) {
      const bool high = (c >> a) & 1;
      child.lo[a] = high ? split[a] : parent.lo[a];
      child.hi[a] = high ? parent.hi[a] : split[a];
    }
    child.depth = parent.depth + 1;
    for (std::uint32_t i : listed)
      if (reaches(i, child.lo, child.hi)) child_lists[std::size_t(c)].push_back(i);
    fullest = std::max(fullest, child_lists[std::size_t(c)].size());
  }
  // §5: stop "when further subdivision does not significantly reduce the number of basis functions".
  if (double(fullest) > (1.0 - settings_.min_reduction) * double(listed.size())) {
    make_leaf(cell, std::move(listed));
    return;
  }
  for (std::uint32_t i : centres_inside) {
    const Eigen::Vector3d& m = model_->centers[i];
    const int c = (m.x() >= split.x() ? 1 : 0) | (m.y() >= split.y() ? 2 : 0) | (m.z() >= split.z() ? 4 : 0);
    child_centres[std::size_t(c)].push_back(i);
  }
  const int first = int(cells_.size());
  cells_[std::size_t(cell)].first_child = first;
  cells_[std::size_t(cell)].split = split;
  for (const OctreeCell& child : children) cells_.push_back(child);
  for (int c = 0; c < 8; ++c) build(first + c, std::move(child_lists[std::size_t(c)]), child_centres[std::size_t(c)]);
}

// The largest |w φ| of RBF i anywhere in the box: at the box point nearest its centre.
double Octree::bound_in_box(std::uint32_t i, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  const double t = squared_distance_to_box(model_->centers[i], lo, hi) / (model_->widths[i] * model_->widths[i]);
  return std::abs(model_->weights[i]) * radial_basis(model_->basis, t).value;
}

void Octree::make_leaf(int cell, std::vector<std::uint32_t> listed) {
  OctreeCell& leaf = cells_[std::size_t(cell)];
  if (settings_.total_bound) {
    // Every RBF not listed, by its bound in the cell; the smallest are left out while their sum
    // stays below ε, the rest are listed too (those reaching the cell have a bound > ε already).
    std::vector<char> in(model_->size(), 0);
    for (std::uint32_t i : listed) in[i] = 1;
    std::vector<std::pair<double, std::uint32_t>> rest;
    for (std::uint32_t i = 0; i < model_->size(); ++i)
      if (!in[i]) rest.push_back({bound_in_box(i, leaf.lo, leaf.hi), i});
    std::sort(rest.begin(), rest.end());
    double left_out = 0;
    for (const auto& [bound, i] : rest) {
      if (left_out + bound < epsilon_) {
        left_out += bound;
      } else {
        listed.push_back(i);
      }
    }
    std::sort(listed.begin(), listed.end());
  }
  leaf.listed = std::uint32_t(listed.size());
  const std::size_t n = std::size_t(settings_.most_significant);
  if (n > 0 && listed.size() > n) {
    // Significance: the largest |w φ| anywhere in the cell (at the box point nearest the centre).
    std::vector<std::pair<double, std::uint32_t>> ranked;
    for (std::uint32_t i : listed) ranked.push_back({-bound_in_box(i, leaf.lo, leaf.hi), i});
    std::sort(ranked.begin(), ranked.end());
    listed.clear();
    for (std::size_t r = 0; r < ranked.size(); ++r) {
      const std::uint32_t i = ranked[r].second;
      if (r < n) {
        listed.push_back(i);
      } else if (settings_.corner_correction) {
        for (int c = 0; c < 8; ++c) {
          const double t = (corner(leaf, c) - model_->centers[i]).squaredNorm() / (model_->widths[i] * model_->widths[i]);
          leaf.corner_error[std::size_t(c)] += model_->weights[i] * radial_basis(model_->basis, t).value;
        }
      }
    }
    std::sort(listed.begin(), listed.end());
  }
  for (double e : leaf.corner_error) leaf.has_corner_error = leaf.has_corner_error || e != 0;
  leaf.offset = std::uint32_t(rbfs_.size());
  leaf.count = std::uint32_t(listed.size());
  leaf.padded = leaf.count;
  leaf.passes = 1;
  if (!settings_.programs.empty() && leaf.count > 0) {
    const std::uint32_t largest = std::uint32_t(settings_.programs.back());
    leaf.passes = (leaf.count + largest - 1) / largest;
    const std::uint32_t last = leaf.count - (leaf.passes - 1) * largest;
    leaf.padded = (leaf.passes - 1) * largest + program_size(settings_.programs, last);
  }
  const double a_scale = std::numbers::log2e / 2.0;  // e^(−d²/2σ²) = 2^(−a d²), a = log2(e)/(2σ²)
  leaf.origin = 0.5 * (leaf.lo + leaf.hi);
  for (std::uint32_t j = 0; j < leaf.padded; ++j) {
    const bool real = j < leaf.count;
    const std::uint32_t i = real ? listed[j] : 0;
    const Eigen::Vector3d m = real ? Eigen::Vector3d(model_->centers[i] - leaf.origin) : Eigen::Vector3d::Zero();
    rbfs_.cx.push_back(float(m.x()));
    rbfs_.cy.push_back(float(m.y()));
    rbfs_.cz.push_back(float(m.z()));
    rbfs_.a.push_back(real ? float(a_scale / (model_->widths[i] * model_->widths[i])) : 0.0f);
    rbfs_.w.push_back(real ? float(model_->weights[i]) : 0.0f);
    rbfs_.index.push_back(real ? i : std::numeric_limits<std::uint32_t>::max());
  }
  ++leaves_;
  max_per_cell_ = std::max(max_per_cell_, leaf.count);
}

int Octree::leaf_of(const Eigen::Vector3d& x) const {
  int c = 0;
  while (!cells_[std::size_t(c)].leaf()) {
    const Eigen::Vector3d& s = cells_[std::size_t(c)].split;
    c = cells_[std::size_t(c)].first_child + (x.x() >= s.x() ? 1 : 0) + (x.y() >= s.y() ? 2 : 0) + (x.z() >= s.z() ? 4 : 0);
  }
  return c;
}

double Octree::corner_error(int leaf, const Eigen::Vector3d& x) const {
  const OctreeCell& c = cells_[std::size_t(leaf)];
  if (!c.has_corner_error) return 0;
  const Eigen::Vector3d u = (x - c.lo).cwiseQuotient(c.hi - c.lo).cwiseMax(0.0).cwiseMin(1.0);
  double e = 0;
  for (int k = 0; k < 8; ++k) {
    const double wx = (k & 1) ? u.x() : 1 - u.x(), wy = (k & 2) ? u.y() : 1 - u.y(), wz = (k & 4) ? u.z() : 1 - u.z();
    e += wx * wy * wz * c.corner_error[std::size_t(k)];
  }
  return e;
}

double Octree::evaluate(const Eigen::Vector3d& x) const {
  const int leaf = leaf_of(x);
  const OctreeCell& c = cells_[std::size_t(leaf)];
  double f = model_->bias + corner_error(leaf, x);
  for (std::uint32_t j = c.offset; j < c.offset + c.count; ++j) {
    const std::uint32_t i = rbfs_.index[j];
    const double t = (x - model_->centers[i]).squaredNorm() / (model_->widths[i] * model_->widths[i]);
    f += model_->weights[i] * radial_basis(model_->basis, t).value;
  }
  return f;
}

Eigen::Vector3d Octree::gradient(const Eigen::Vector3d& x) const {
  const OctreeCell& c = cells_[std::size_t(leaf_of(x))];
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (std::uint32_t j = c.offset; j < c.offset + c.count; ++j) {
    const std::uint32_t i = rbfs_.index[j];
    const double s2 = model_->widths[i] * model_->widths[i];
    const Eigen::Vector3d d = x - model_->centers[i];
    g -= (model_->weights[i] / s2) * radial_basis(model_->basis, d.squaredNorm() / s2).slope * d;
  }
  return g;
}

std::vector<int> Octree::leaves_front_to_back(const Eigen::Vector3d& view_dir, const Eigen::Vector3d* eye) const {
  std::vector<int> order;
  order.reserve(std::size_t(leaves_));
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const OctreeCell& cell = cells_[std::size_t(c)];
    if (cell.leaf()) {
      order.push_back(c);
      continue;
    }
    // The child on the viewer's side of each split plane comes first: for a viewer at `eye` the side
    // holding the eye, for a direction v the low side when v points up the axis. Flipping the bits
    // of the near octant orders the children front to back (octants differing in more bits later).
    int near = 0;
    for (int a = 0; a < 3; ++a) {
      const bool high_is_near = eye ? (*eye)[a] >= cell.split[a] : view_dir[a] < 0;
      if (high_is_near) near |= 1 << a;
    }
    static constexpr int kOrder[8] = {0, 1, 2, 4, 3, 5, 6, 7};  // by number of flipped bits
    for (int r = 7; r >= 0; --r) stack.push_back(cell.first_child + (near ^ kOrder[r]));  // popped in kOrder order
  }
  return order;
}

std::size_t Octree::bytes() const {
  return sizeof(float) * 5 * rbfs_.size() + cells_.size() * (8 * sizeof(float) + 4 * sizeof(std::uint32_t)) +
         sizeof(float);
}

}  // namespace fcv::rbf
