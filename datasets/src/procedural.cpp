// Procedural data sets with known answers (datasets/procedural.h): the registry entries and
// the voxelization of the analytic definitions in datasets/phantoms.h. Every voxel holds the
// exact function value at its centre (point sampling); phantom-spheres and phantom-labels
// optionally supersample (aa=N: N^3 samples per voxel, mean density / majority label).
#include "datasets/procedural.h"
#include "datasets/procedural_meshes.h"

#include "datasets/param_reader.h"

#include "core/error.h"
#include "core/parallel.h"
#include "datasets/phantoms.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace fcv {

namespace {

struct Generator {
  const char* name;
  const char* kind;
  const char* description;
};

// Order = order in `fcv list datasets`.
const Generator kGenerators[] = {
    {"phantom-spheres", "volume",
     "ellipsoid phantom, constant density per object (exact chords, surface distances, normals); "
     "size=N, preset=three|nested|thin|shell, aa=N supersampling, thickness=T voxels (thin: 1.2, shell: 1)"},
    {"phantom-labels", "labels",
     "labels of phantom-spheres (same parameters; label = object, 0 = background; aa=N: majority label)"},
    {"gaussian-blob", "volume", "amplitude*exp(-|x-c|^2/(2 sigma^2)); size, sigma, amplitude, cx, cy, cz (world units)"},
    {"ramp", "volume", "linear ramp a*x+b*y+c*z+d in the centred world frame (exact gradient); size, a, b, c, d"},
    {"marschner-lobb", "volume", "Marschner-Lobb test signal (1994) on [-1,1]^3; size, fm, alpha"},
    {"basins", "volume",
     "basins of attraction of a 3D Newton map (thesis 2.4.2): 1 - iterations/limit, 1 at the attractors; "
     "size, range, damping, iterations, tolerance, ball"},
    {"basins-labels", "labels",
     "labels of basins: 1..5 basin of attractor i, 6..10 a small ball around attractor i, 0 no convergence"},
    {"table", "table",
     "table of chained correlations (parallel coordinates, angular brushes with analytic answers): x0 = u0, "
     "x[k+1] = (1-mix) x[k] + mix u[k+1] for even k, 1 - that for odd k, u i.i.d. uniform [0,1); "
     "rows, dims, mix, seed, nan (fraction of NaN cells), text=1 adds a text column 'id'; for stability cases: "
     "distinct=N (row i repeats row i mod N, plus jitter times a uniform in [-1/2, 1/2)), constant=K (the last K "
     "columns are 0.5: zero range)"},
    {"flow", "mesh",
     "jittered tetrahedral mesh of a box with an analytic velocity and scalars (datasets/flow_fields.h): "
     "see `fcv list datasets` parameters"},
    {"plant", "mesh", "wire-frame model of a process plant whose named parts anchor process instruments"},
};

const Generator* find_generator(const std::string& name) {
  for (const auto& g : kGenerators)
    if (name == g.name) return &g;
  return nullptr;
}

// Calls f(i, j, k, index) for every voxel, slices in parallel (results do not depend on threads).
template <class F>
void for_each_voxel(const Grid& g, F f) {
  parallel_for(0, std::size_t(g.dims[2]), 0, [&](std::size_t k) {
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) f(i, j, int(k), g.index(i, j, int(k)));
  });
}

Eigen::Vector3d centre_of(const Grid& g, int i, int j, int k) { return g.index_to_centred(Eigen::Vector3d(i, j, k)); }

// Sub-sample offsets (voxel units) of an n^3 supersampling pattern: cell centres of the voxel's cube.
std::vector<double> sub_offsets(int n) {
  std::vector<double> o(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) o[std::size_t(s)] = (s + 0.5) / n - 0.5;
  return o;
}

Volume phantom_volume(const Phantom& ph, const std::string& name) {
  Volume v;
  v.name = name;
  v.grid = ph.grid;
  v.values.resize(v.grid.voxel_count());
  const auto off = sub_offsets(ph.supersampling);
  const double samples = double(off.size() * off.size() * off.size());
  for_each_voxel(v.grid, [&](int i, int j, int k, std::size_t idx) {
    if (ph.supersampling == 1) {
      v.values[idx] = float(ph.density_at(centre_of(v.grid, i, j, k)));
      return;
    }
    double sum = 0;
    for (double dz : off)
      for (double dy : off)
        for (double dx : off) sum += ph.density_at(v.grid.index_to_centred(Eigen::Vector3d(i + dx, j + dy, k + dz)));
    v.values[idx] = float(sum / samples);
  });
  v.update_range();
  return v;
}

LabelVolume phantom_labels(const Phantom& ph, const std::string& name) {
  LabelVolume l;
  l.name = name;
  l.grid = ph.grid;
  l.source_type = ValueType::UInt16;
  l.labels.resize(l.grid.voxel_count());
  const auto off = sub_offsets(ph.supersampling);
  for_each_voxel(l.grid, [&](int i, int j, int k, std::size_t idx) {
    if (ph.supersampling == 1) {
      l.labels[idx] = ph.label_at(centre_of(l.grid, i, j, k));
      return;
    }
    std::map<std::uint16_t, int> votes;  // majority label; ties go to the smaller label
    for (double dz : off)
      for (double dy : off)
        for (double dx : off) ++votes[ph.label_at(l.grid.index_to_centred(Eigen::Vector3d(i + dx, j + dy, k + dz)))];
    auto best = votes.begin();
    for (auto it = votes.begin(); it != votes.end(); ++it)
      if (it->second > best->second) best = it;
    l.labels[idx] = best->first;
  });
  return l;
}

template <class Field>
Volume sample_field(const Grid& grid, const std::string& name, const Field& f) {
  Volume v;
  v.name = name;
  v.grid = grid;
  v.values.resize(grid.voxel_count());
  for_each_voxel(grid, [&](int i, int j, int k, std::size_t idx) { v.values[idx] = float(f(centre_of(grid, i, j, k))); });
  v.update_range();
  return v;
}

// "k=v,k=v" -> params (a name passed with its parameters); duplicates are errors.
void parse_inline(const std::string& text, ProceduralParams& params, const std::string& prefix) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      fail_input(prefix, "expected key=value, got '" + item + "'");
    const std::string key = item.substr(0, eq);
    if (!params.emplace(key, item.substr(eq + 1)).second) fail_input(prefix, key + ": given twice");
    pos = comma + 1;
  }
}


// ---- "table": procedural table with chained correlations (datasets/procedural.h ProceduralTable)

// A uniform number in [0, 1) for (seed, stream, column, row): splitmix64 of the packed key, so
// any cell is computed on its own (parallel generation, results independent of threads).
double table_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t column, std::uint64_t row) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull ^ (stream << 62) ^ (column << 40) ^ row;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53;
}


}  // namespace

double procedural_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t column, std::uint64_t row) {
  return table_uniform(seed, stream, column, row);
}

ProceduralTable procedural_table_from_params(const ProceduralParams& params, const std::string& where) {
  ParamReader r(params, "table", where);
  ProceduralTable t;
  t.rows = std::size_t(r.integer("rows", 10000, 1, 100000000));
  t.dims = int(r.integer("dims", 8, 2, 1000));
  t.mix = r.number("mix", 0.5, 0, 1);
  t.seed = std::uint64_t(r.integer("seed", 1, 0, 1000000000));
  t.nan_fraction = r.number("nan", 0, 0, 0.999);
  t.text = r.integer("text", 0, 0, 1) != 0;
  t.distinct = std::size_t(r.integer("distinct", 0, 0, 100000000));
  t.jitter = r.number("jitter", 0, 0, 1);
  t.constant = int(r.integer("constant", 0, 0, t.dims));
  t.parameters = r.finish();
  return t;
}

Table ProceduralTable::generate(const std::string& name) const {
  Table table;
  table.name = name;
  table.columns.resize(std::size_t(dims) + (text ? 1 : 0));
  for (int k = 0; k < dims; ++k) {
    table.columns[std::size_t(k)].name = "x" + std::to_string(k);
    table.columns[std::size_t(k)].values.resize(rows);
  }
  constexpr std::size_t kBlock = 1 << 14;
  parallel_for(0, (rows + kBlock - 1) / kBlock, 0, [&](std::size_t b) {
    for (std::size_t i = b * kBlock; i < std::min(rows, (b + 1) * kBlock); ++i) {
      const std::size_t source = distinct > 0 ? i % distinct : i;  // the row whose chain row i repeats
      double x = value_chain_start(source);
      for (int k = 0; k < dims; ++k) {
        if (k > 0) x = value_chain_next(x, k - 1, source);
        const bool missing = nan_fraction > 0 && table_uniform(seed, 1, std::uint64_t(k), i) < nan_fraction;
        double v = k >= dims - constant ? kConstantValue : x;
        if (source != i && k < dims - constant) v += jitter * (table_uniform(seed, 2, std::uint64_t(k), i) - 0.5);
        table.columns[std::size_t(k)].values[i] = missing ? std::numeric_limits<double>::quiet_NaN() : v;
      }
    }
  });
  if (text) {
    Column& id = table.columns.back();
    id.name = "id";
    id.numeric = false;
    id.text.resize(rows);
    for (std::size_t i = 0; i < rows; ++i) id.text[i] = "row" + std::to_string(i);
  }
  return table;
}

double ProceduralTable::uniform(int column, std::size_t row) const { return table_uniform(seed, 0, std::uint64_t(column), row); }
double ProceduralTable::value_chain_start(std::size_t row) const { return uniform(0, row); }
double ProceduralTable::value_chain_next(double x, int k, std::size_t row) const {
  const double y = (1 - mix) * x + mix * uniform(k + 1, row);
  return k % 2 == 0 ? y : 1 - y;
}

namespace {
}  // namespace

namespace {
// The canonical parameters of a procedural mesh's defaults (generated once: the defaults are
// small); empty while its generator is missing.
std::string procedural_mesh_defaults(const std::string& name) {
  std::string canonical;
  try {
    if (name == "flow") make_procedural_flow({}, name, &canonical);
    else make_procedural_plant({}, name, &canonical);
  } catch (const InputError&) {
  }
  return canonical;
}
}  // namespace

std::vector<DatasetEntry> procedural_entries() {
  std::vector<DatasetEntry> out;
  for (const auto& g : kGenerators) {
    DatasetEntry e;
    e.name = g.name;
    e.kind = g.kind;
    e.format = "procedural";
    e.description = g.description;
    // The defaults, as the canonical parameter string of a parameterless generation.
    const std::string n = g.name;
    if (n == "phantom-spheres" || n == "phantom-labels") e.parameters = phantom_from_params({}, n).parameters;
    else if (n == "gaussian-blob") e.parameters = gaussian_blob_from_params({}).parameters;
    else if (n == "ramp") e.parameters = ramp_from_params({}).parameters;
    else if (n == "marschner-lobb") e.parameters = marschner_lobb_from_params({}).parameters;
    else if (n == "table") e.parameters = procedural_table_from_params({}).parameters;
    else if (n == "flow" || n == "plant") e.parameters = procedural_mesh_defaults(n);
    else e.parameters = basins_from_params({}, n).parameters;
    out.push_back(std::move(e));
  }
  return out;
}

bool is_procedural(const std::string& name) { return find_generator(name.substr(0, name.find(':'))) != nullptr; }

Dataset make_procedural(const std::string& name_in, const ProceduralParams& params_in, const std::string& where) {
  const std::size_t colon = name_in.find(':');
  const std::string name = name_in.substr(0, colon);
  const std::string prefix = procedural_error_prefix(where, name);
  if (!find_generator(name)) {
    std::string known;
    for (const auto& g : kGenerators) known += (known.empty() ? "" : ", ") + std::string(g.name);
    fail_input(where.empty() ? name : where, "unknown procedural data set '" + name + "' (known: " + known + ")");
  }
  ProceduralParams params = params_in;
  if (colon != std::string::npos) parse_inline(name_in.substr(colon + 1), params, prefix);

  Dataset ds;
  ds.format = "procedural";
  auto finish = [&](const std::string& parameters) {
    ds.source = parameters;
    ds.name = name + ":" + parameters;
  };
  if (name == "phantom-spheres" || name == "phantom-labels") {
    const Phantom ph = phantom_from_params(params, name, where);
    finish(ph.parameters);
    if (name == "phantom-spheres") ds.data = phantom_volume(ph, ds.name);
    else ds.data = phantom_labels(ph, ds.name);
  } else if (name == "gaussian-blob") {
    const GaussianBlob b = gaussian_blob_from_params(params, where);
    finish(b.parameters);
    ds.data = sample_field(b.grid, ds.name, [&](const Eigen::Vector3d& p) { return b.value(p); });
  } else if (name == "ramp") {
    const Ramp r = ramp_from_params(params, where);
    finish(r.parameters);
    ds.data = sample_field(r.grid, ds.name, [&](const Eigen::Vector3d& p) { return r.value(p); });
  } else if (name == "marschner-lobb") {
    const MarschnerLobb ml = marschner_lobb_from_params(params, where);
    finish(ml.parameters);
    ds.data = sample_field(ml.grid, ds.name, [&](const Eigen::Vector3d& p) { return ml.value(p); });
  } else if (name == "table") {
    const ProceduralTable t = procedural_table_from_params(params, where);
    finish(t.parameters);
    ds.data = t.generate(ds.name);
  } else if (name == "flow" || name == "plant") {
    std::string canonical;
    Mesh mesh = name == "flow" ? make_procedural_flow(params, where, &canonical) : make_procedural_plant(params, where, &canonical);
    finish(canonical);
    mesh.name = ds.name;
    ds.data = std::move(mesh);
  } else {  // basins, basins-labels
    const Basins b = basins_from_params(params, name, where);
    finish(b.parameters);
    if (name == "basins") {
      ds.data = sample_field(b.grid, ds.name, [&](const Eigen::Vector3d& p) { return b.value_at(p); });
    } else {
      LabelVolume l;
      l.name = ds.name;
      l.grid = b.grid;
      l.source_type = ValueType::UInt8;
      l.labels.resize(l.grid.voxel_count());
      for_each_voxel(l.grid, [&](int i, int j, int k, std::size_t idx) { l.labels[idx] = b.label_at(centre_of(l.grid, i, j, k)); });
      ds.data = std::move(l);
    }
  }
  return ds;
}

}  // namespace fcv
